#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/error.hpp"
#include "ara/core/image.hpp"

namespace ara::core {
namespace {
void write_mat(const std::string& path, const cv::Mat& mat) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{}: cannot write image: {}", path, e.what()));
  }
  if (!ok) throw InputError(fmt::format("{}: cannot write image", path));
}
}  // namespace

void write_png(const std::string& path, const RgbImage& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write_mat(path, bgr);
}

void write_png(const std::string& path, const Mono16Image& image) {
  write_mat(path, cv::Mat(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.data.data())));
}

RgbImage read_rgb(const std::string& path) {
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw InputError(fmt::format("{}: missing or unreadable image", path));
  RgbImage out(bgr.cols, bgr.rows);
  cv::Mat rgb(out.height, out.width, CV_8UC3, out.data.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return out;
}

Mono16Image read_mono16(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw InputError(fmt::format("{}: missing or unreadable image", path));
  Mono16Image out(m.cols, m.rows);
  cv::Mat dst(out.height, out.width, CV_16UC1, out.data.data());
  m.convertTo(dst, CV_16UC1);
  return out;
}

}  // namespace ara::core
