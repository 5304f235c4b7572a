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
