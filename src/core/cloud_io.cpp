#include "ara/core/cloud_io.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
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
  if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_index) < 0 || blob.fields.empty())
    throw InputError(fmt::format("{}: not a PCD file (no valid header with FIELDS)", path));
  for (const char* name : {"x", "y", "z"}) {
    bool found = false;
    for (const auto& f : blob.fields) found = found || (f.name == name && f.datatype == pcl::PCLPointField::FLOAT32);
    if (!found) throw InputError(fmt::format("{}: PCD file has no float field '{}'", path, name));
  }
  const std::size_t expected = static_cast<std::size_t>(blob.width) * blob.height;
  if (expected == 0) return Cloud{};
  if (data_type == 1 && data_index + expected * blob.point_step > std::filesystem::file_size(path))
    throw InputError(fmt::format("{}: truncated PCD file: {} bytes, the header promises {} points of {} bytes after "
                                 "byte {}",
                                 path, std::filesystem::file_size(path), expected, blob.point_step, data_index));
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
  pcl::PointCloud<pcl::PointXYZ> pc;
  pcl::fromPCLPointCloud2(blob, pc);
  Cloud cloud;
  cloud.width = static_cast<int>(pc.width);
  cloud.height = static_cast<int>(pc.height);
  cloud.points.resize(pc.size());
  for (std::size_t i = 0; i < pc.size(); ++i) cloud.points[i] = {pc.points[i].x, pc.points[i].y, pc.points[i].z};
  return cloud;
}

}  // namespace ara::core
