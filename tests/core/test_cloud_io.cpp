#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "ara/core/cloud_io.hpp"
#include "ara/core/error.hpp"
#include "ara/core/image.hpp"

using namespace ara::core;

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ara_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

Cloud random_organised(int w, int h, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  Cloud c;
  c.width = w;
  c.height = h;
  for (int i = 0; i < w * h; ++i) {
    if (i % 7 == 3)
      c.points.emplace_back(Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    else
      c.points.emplace_back(u(rng), u(rng), u(rng));
  }
  return c;
}

void expect_same(const Cloud& a, const Cloud& b, float tol) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a.points[i].allFinite()) {
      EXPECT_FALSE(b.points[i].allFinite()) << i;
      continue;
    }
    EXPECT_LE((a.points[i] - b.points[i]).norm(), tol) << i;
  }
}
}  // namespace

TEST(CloudIo, OrganisedRoundTripsInEveryEncoding) {
  SCOPED_TRACE("seed 3");
  const Cloud c = random_organised(32, 24, 3);
  for (const auto& [format, tol] : {std::pair{PcdFormat::binary, 0.0f}, std::pair{PcdFormat::binary_compressed, 0.0f},
                                   std::pair{PcdFormat::ascii, 1e-5f}}) {
    const std::string path = temp_path("org.pcd");
    write_pcd(path, c, format);
    const Cloud back = read_pcd(path);
    EXPECT_TRUE(back.organised());
    expect_same(c, back, tol);
    std::filesystem::remove(path);
  }
}

TEST(CloudIo, UnorganisedRoundTrips) {
  Cloud c = random_organised(100, 1, 5);
  const std::string path = temp_path("flat.pcd");
  write_pcd(path, c, PcdFormat::binary);
  const Cloud back = read_pcd(path);
  EXPECT_FALSE(back.organised());
  expect_same(c, back, 0.0f);
  std::filesystem::remove(path);
}

TEST(CloudIo, BadFilesAreClearErrors) {
  auto message = [](const std::string& path) {
    try {
      read_pcd(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("/nonexistent.pcd").find("no such file"), std::string::npos);

  // Truncated binary file: header promises more points than there are bytes.
  const Cloud c = random_organised(64, 48, 9);
  const std::string path = temp_path("trunc.pcd");
  write_pcd(path, c, PcdFormat::binary);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  EXPECT_NE(message(path), "no error");

  // A PCD without x/y/z fields.
  {
    std::ofstream out(path);
    out << "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\nWIDTH 2\nHEIGHT 1\n"
           "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1\n2\n";
  }
  EXPECT_NE(message(path).find("no float field 'x'"), std::string::npos) << message(path);

  // Garbage.
  {
    std::ofstream out(path);
    out << "this is not a point cloud\n";
  }
  EXPECT_NE(message(path), "no error");
  std::filesystem::remove(path);
}

// Found by fuzz/fuzz_pcd (docs/fuzzing.md): headers on which PCL's reader or conversion read past a buffer.
TEST(CloudIo, HeadersThatDisagreeWithTheDataAreErrors) {
  const std::string path = temp_path("fuzz.pcd");
  auto message = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
    try {
      read_pcd(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // COUNT 2 for x: 4 points of 16 bytes, but the compressed body holds 48 bytes (12 per point).
  const std::string data(48, '\0');
  const std::string lzf = '\x1f' + data.substr(0, 32) + '\x0f' + data.substr(32);  // two literal runs
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), 48};
  const std::string compressed = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 1\nWIDTH 2\nHEIGHT 2\n"
                                 "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA binary_compressed\n" +
                                 std::string(reinterpret_cast<const char*>(sizes), sizeof sizes) + lzf;
  EXPECT_NE(message(compressed).find("48 bytes uncompressed, the header promises 4 points of 16 bytes"), std::string::npos)
      << message(compressed);
  // No SIZE line: field y starts inside x and ends past the point's bytes.
  const char no_size_bytes[] = "# 0.7\nFIELDS x y z\nSIZECOUNT 2 1 1\nWIDTH  0\nPOINTS 4\n\xcc\x4c\x3e\xcd\xcc\x3e\x00\xb8\x1e\x05\x3f";
  const std::string no_size(no_size_bytes, sizeof no_size_bytes - 1);
  EXPECT_NE(message(no_size).find("field 'y' at byte 2 lies outside the point's 4 bytes"), std::string::npos) << message(no_size);
  // Headers promising more than the file holds: PCL's readHeader allocated it all (8.6 GB) first.
  const std::string header = "VERSION 0.7\nFIELDS x y z\nTYPE F F F\nCOUNT 1 1 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n";
  EXPECT_NE(message(header + "SIZE 4 4 42147483648\nWIDTH 2\nPOINTS 2\nDATA ascii\n").find("SIZE value '42147483648' is not a count"),
            std::string::npos);
  EXPECT_NE(message(header + "SIZE 4 4 4\nWIDTH 100000000\nPOINTS 100000000\nDATA binary\n").find("promises 1200000000 bytes"),
            std::string::npos);
  EXPECT_NE(message(header + "SIZE 4 4 4\nWIDTH 2\nPOINTS 2\nDATA binary\nPOINTS 100000000\n").find("promises 1200000000 bytes"),
            std::string::npos);  // PCL reads on after DATA
  // A FIELDS line after WIDTH: PCL's row_step stays at the 6 fields' 48 bytes per row of 2 points, and
  // pcl::fromPCLPointCloud2 read row 1 past the 48 bytes of data. The file itself is sound: 4 points of x y z.
  std::ofstream(path, std::ios::binary) << "FIELDS x y z a b c\nWIDTH 2\nFIELDS x y z\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
                                           "1 2 3\n4 5 6\n7 8 9\n10 11 12\n";
  const Cloud stale = read_pcd(path);
  ASSERT_EQ(stale.width, 2);
  ASSERT_EQ(stale.height, 2);
  ASSERT_EQ(stale.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(stale.points[static_cast<std::size_t>(i)], Eigen::Vector3f(3 * i + 1, 3 * i + 2, 3 * i + 3)) << i;
  // COUNT after POINTS: PCL allocated 4 points of 12 bytes and its ascii reader wrote 4 points of 16.
  const std::string late_count = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nCOUNT 2 1 1\nDATA ascii\n"
                                 "1 2 3 4\n1 2 3 4\n1 2 3 4\n1 2 3 4\n";
  EXPECT_NE(message(late_count).find("POINTS comes before the fields' final layout (48 bytes allocated for 4 points of 16 bytes)"),
            std::string::npos)
      << message(late_count);
  // A DATA line without its type: PCL's header parser threw std::out_of_range.
  EXPECT_NE(message("VERSION 0.7\nFIELDS x y z\nDATAascii\n").find("malformed PCD header"), std::string::npos)
      << message("VERSION 0.7\nFIELDS x y z\nDATAascii\n");
  std::filesystem::remove(path);
}

TEST(CloudIo, MismatchedSizeIsRejectedOnWrite) {
  Cloud c = random_organised(4, 4, 1);
  c.width = 5;
  EXPECT_THROW(write_pcd(temp_path("x.pcd"), c), InputError);
}

TEST(ImageIo, PngRoundTrip) {
  RgbImage img(7, 5);
  for (int v = 0; v < 5; ++v)
    for (int u = 0; u < 7; ++u) {
      img.px(u, v)[0] = static_cast<std::uint8_t>(u * 30);
      img.px(u, v)[1] = static_cast<std::uint8_t>(v * 40);
      img.px(u, v)[2] = 7;
    }
  const std::string path = temp_path("img.png");
  write_png(path, img);
  const RgbImage back = read_rgb(path);
  EXPECT_EQ(back.data, img.data);
  Mono16Image m(3, 2);
  m.at(2, 1) = 0x8003;
  write_png(path, m);
  EXPECT_EQ(read_mono16(path).data, m.data);
  std::filesystem::remove(path);
  EXPECT_THROW(read_rgb("/nonexistent.png"), InputError);
}
