#pragma once
// Plain image value types (OpenCV stays out of public headers) and PNG io.
#include <cstdint>
#include <string>
#include <vector>

namespace ara::core {

/// 8-bit interleaved RGB image, row-major.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  // width * height * 3, R G B

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* px(int u, int v) { return &data[(static_cast<std::size_t>(v) * width + u) * 3]; }
  const std::uint8_t* px(int u, int v) const { return &data[(static_cast<std::size_t>(v) * width + u) * 3]; }
};

/// 16-bit single-channel image, row-major.
struct Mono16Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> data;

  Mono16Image() = default;
  Mono16Image(int w, int h) : width(w), height(h), data(static_cast<std::size_t>(w) * h, 0) {}
  std::uint16_t& at(int u, int v) { return data[static_cast<std::size_t>(v) * width + u]; }
  std::uint16_t at(int u, int v) const { return data[static_cast<std::size_t>(v) * width + u]; }
};

/// Writes a PNG; throws InputError when it cannot be written.
void write_png(const std::string& path, const RgbImage& image);
void write_png(const std::string& path, const Mono16Image& image);
/// Reads a colour PNG/JPEG as RGB; throws InputError when missing or unreadable.
RgbImage read_rgb(const std::string& path);
/// Reads a 16-bit (or 8-bit, widened) single-channel PNG; throws InputError when missing or unreadable.
Mono16Image read_mono16(const std::string& path);

}  // namespace ara::core
