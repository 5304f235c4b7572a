#include "ara/core/cloud_io.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "ara/core/error.hpp"

namespace ara::core {

std::size_t Cloud::finite_count() const {
  std::size_t n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

void write_pcd(const std::string& path, const Cloud& cloud, PcdFormat format) {
  if (static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size())
    throw InputError(fmt::format("write_pcd {}: width {} x height {} does not match {} points", path, cloud.width,
                                 cloud.height, cloud.points.size()));
  pcl::PointCloud<pcl::PointXYZ> pc;
  pc.width = static_cast<std::uint32_t>(cloud.width);
  pc.height = static_cast<std::uint32_t>(cloud.height);
  pc.is_dense = cloud.finite_count() == cloud.size();
  pc.points.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    pc.points[i] = pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z());
  pcl::PCDWriter writer;
  int rc = 0;
  try {
    switch (format) {
      case PcdFormat::ascii: rc = writer.writeASCII(path, pc); break;
      case PcdFormat::binary: rc = writer.writeBinary(path, pc); break;
      case PcdFormat::binary_compressed: rc = writer.writeBinaryCompressed(path, pc); break;
    }
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: cannot write PCD file: {}", path, e.what()));
  }
  if (rc != 0) throw InputError(fmt::format("{}: cannot write PCD file", path));
}

namespace {

// PCL's readHeader allocates POINTS x point_step bytes at each POINTS line, before anything is
// checked (a 185-byte file asked for 8.6 GB). So the promise is checked against the file's size
// first, reading the header as PCL does: lines by their first letters, up to the first line that is
// none of its keywords. A value takes at least 2 characters in ascii, and LZF expands at most 88-fold
// (264 bytes from a 3-byte back reference).
void check_header_promise(const std::string& path) {
  static const std::vector<std::string> other_keys = {"VERSION", "FIELDS", "COLUMNS", "TYPE", "WIDTH", "HEIGHT", "VIEWPOINT", "DATA"};
  static const std::vector<std::string> count_keys = {"SIZE", "COUNT", "POINTS"};  // the allocation's factors
  std::ifstream in(path, std::ios::binary);
  std::vector<double> sizes, counts;
  std::size_t fields = 0;
  double promised = 0, expansion = 4;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key.starts_with("#")) continue;
    auto is = [&](const std::string& k) { return key.starts_with(k); };
    const auto counted = std::find_if(count_keys.begin(), count_keys.end(), is);
    if (counted == count_keys.end()) {
      if (std::none_of(other_keys.begin(), other_keys.end(), is)) break;
      std::string word;
      if (is("FIELDS") || is("COLUMNS"))
        for (fields = 0; words >> word;) ++fields;
      if (is("DATA") && words >> word && word.starts_with("binary")) expansion = word.starts_with("binary_compressed") ? 88 : 1;
      continue;
    }
    std::vector<double> values;
    for (std::string w; words >> w;) {
      std::uint32_t v = 0;
      const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
      if (ec != std::errc() || end != w.data() + w.size() || v > std::numeric_limits<std::int32_t>::max())
        throw InputError(fmt::format("{}: malformed PCD header: {} value '{}' is not a count", path, key, w));
      values.push_back(v);
    }
    if (*counted == "SIZE") sizes = values;
    if (*counted == "COUNT") counts = values;
    if (*counted == "POINTS" && !values.empty()) {
      double point_bytes = 0;  // a field without a SIZE counts as the largest, 8 bytes
      for (std::size_t i = 0; i < std::max(fields, sizes.size()); ++i)
        point_bytes += (i < sizes.size() ? sizes[i] : 8) * (i < counts.size() ? counts[i] : 1);
      promised = std::max(promised, values[0] * point_bytes);
    }
  }
  const auto file_size = static_cast<double>(std::filesystem::file_size(path));
  if (promised > expansion * file_size)
    throw InputError(fmt::format("{}: truncated PCD file: the header promises {:.0f} bytes of points, more than its {:.0f} bytes can hold", path,
                                 promised, file_size));
}

// PCL's reader trusts the header: a compressed body whose uncompressed size differs from the
// header's points x point_step is unpacked past the end of its buffer (a heap overflow in
// PCDReader::readBodyBinary). So the body's sizes are checked against the header first.
void check_body(const std::string& path, const pcl::PCLPointCloud2& blob, int data_type, unsigned int data_index) {
  const std::uintmax_t file_size = std::filesystem::file_size(path);
  const std::uint64_t points = std::uint64_t{blob.width} * blob.height;
  const std::uint64_t body = data_index <= file_size ? file_size - data_index : 0;
  if (data_type == 1 && (blob.point_step == 0 || points > body / blob.point_step))
    throw InputError(fmt::format("{}: truncated PCD file: {} bytes, the header promises {} points of {} bytes after "
                                 "byte {}",
                                 path, file_size, points, blob.point_step, data_index));
  if (data_type != 2) return;
  std::uint32_t sizes[2] = {0, 0};  // compressed, uncompressed (bytes)
  std::ifstream in(path, std::ios::binary);
  in.seekg(data_index);
  if (!in.read(reinterpret_cast<char*>(sizes), sizeof sizes))
    throw InputError(fmt::format("{}: truncated PCD file: no compressed data after byte {}", path, data_index));
  if (sizes[1] != points * blob.point_step)
    throw InputError(fmt::format("{}: corrupt compressed PCD file: {} bytes uncompressed, the header promises {} points "
                                 "of {} bytes",
                                 path, sizes[1], points, blob.point_step));
}

// The first float field of that name, as PCL's conversion picks it.
std::vector<pcl::PCLPointField>::const_iterator field_of(const pcl::PCLPointCloud2& blob, char name) {
  return std::find_if(blob.fields.begin(), blob.fields.end(), [&](const pcl::PCLPointField& f) {
    return f.name == std::string(1, name) && f.datatype == pcl::PCLPointField::FLOAT32;
  });
}

}  // namespace

Cloud read_pcd(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(fmt::format("{}: no such file", path));
  // The header is checked here first: PCL's reader dereferences a header without fields (any
  // non-PCD text file) and crashes.
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  check_header_promise(path);
  int header = -1;
  try {
    header = reader.readHeader(path, blob, origin, orientation, version, data_type, data_index);
  } catch (const std::exception& e) {  // PCL's header parser indexes its tokens with at()
    throw InputError(fmt::format("{}: malformed PCD header: {}", path, e.what()));
  }
  if (header < 0 || blob.fields.empty())
    throw InputError(fmt::format("{}: not a PCD file (no valid header with FIELDS)", path));
  std::array<std::uint32_t, 3> offsets{};  // of x, y and z in a point's bytes
  for (std::size_t k = 0; k < 3; ++k) {
    const char name = "xyz"[k];
    const auto f = field_of(blob, name);
    if (f == blob.fields.end()) throw InputError(fmt::format("{}: PCD file has no float field '{}'", path, name));
    // Without a valid SIZE line a field can lie beyond the point's bytes: reading it would read past them.
    if (f->offset + sizeof(float) > blob.point_step)
      throw InputError(fmt::format("{}: PCD field '{}' at byte {} lies outside the point's {} bytes", path, name,
                                   f->offset, blob.point_step));
    offsets[k] = f->offset;
  }
  const std::size_t expected = static_cast<std::size_t>(blob.width) * blob.height;
  // readHeader sizes the points' buffer at the POINTS line, with the fields declared so far, and the
  // body readers fill it with the layout of the whole header: a FIELDS, SIZE or COUNT line after
  // POINTS (PCL reads on past DATA too) made them write past the buffer.
  if (blob.data.size() != expected * blob.point_step)
    throw InputError(fmt::format("{}: malformed PCD header: POINTS comes before the fields' final layout ({} bytes "
                                 "allocated for {} points of {} bytes)",
                                 path, blob.data.size(), expected, blob.point_step));
  if (expected == 0) return Cloud{};
  check_body(path, blob, data_type, data_index);
  int rc = -1;
  try {
    rc = reader.read(path, blob);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: malformed PCD file: {}", path, e.what()));
  }
  if (rc < 0) throw InputError(fmt::format("{}: malformed or truncated PCD file (PCL reader code {})", path, rc));
  if (blob.data.size() < expected * blob.point_step)
    throw InputError(fmt::format("{}: truncated PCD file: {} bytes of data for {} points of {} bytes", path,
                                 blob.data.size(), expected, blob.point_step));
  // The points are read here, not with pcl::fromPCLPointCloud2: that steps rows by the header's
  // row_step, which PCL's readHeader computes at the WIDTH line from the fields declared so far. A
  // FIELDS, SIZE or COUNT line after WIDTH leaves it stale, and the conversion read past the data.
  // A PCD body is its points back to back, point_step bytes each (PCL's own body readers lay it so).
  Cloud cloud;
  cloud.width = static_cast<int>(blob.width);
  cloud.height = static_cast<int>(blob.height);
  cloud.points.resize(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    const std::uint8_t* point = blob.data.data() + i * blob.point_step;
    for (std::size_t k = 0; k < 3; ++k) std::memcpy(&cloud.points[i][static_cast<Eigen::Index>(k)], point + offsets[k], sizeof(float));
  }
  return cloud;
}

}  // namespace ara::core
