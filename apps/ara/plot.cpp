#include "plot.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ara/core/error.hpp"

namespace ara::app {

void write_plot(const std::string& path, const std::vector<std::vector<Series>>& panels, const std::vector<std::string>& titles,
                const std::vector<bool>& equal_aspect) {
  const cv::Scalar palette[] = {{200, 120, 30}, {30, 30, 220}, {40, 160, 40}, {150, 40, 150}, {0, 140, 220}, {90, 90, 90}};
  const int width = 900, panel_h = 380, pad = 50;
  cv::Mat img(static_cast<int>(panels.size()) * panel_h, width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t k = 0; k < panels.size(); ++k) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& s : panels[k])
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
      }
    if (!(x1 > x0)) x1 = x0 + 1;
    if (!(y1 > y0)) y1 = y0 + 1;
    const int top = static_cast<int>(k) * panel_h;
    const double w = width - 2 * pad, h = panel_h - 2 * pad;
    double sx = w / (x1 - x0), sy = h / (y1 - y0);
    if (k < equal_aspect.size() && equal_aspect[k]) sx = sy = std::min(sx, sy);
    auto to_px = [&](double x, double y) {
      return cv::Point(static_cast<int>(pad + (x - x0) * sx), static_cast<int>(top + panel_h - pad - (y - y0) * sy));
    };
    cv::rectangle(img, cv::Point(pad, top + pad), cv::Point(width - pad, top + panel_h - pad), cv::Scalar(200, 200, 200));
    for (std::size_t j = 0; j < panels[k].size(); ++j) {
      const Series& s = panels[k][j];
      const cv::Scalar c = palette[s.colour % 6];
      for (std::size_t i = 1; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i]) && std::isfinite(s.y[i - 1])) cv::line(img, to_px(s.x[i - 1], s.y[i - 1]), to_px(s.x[i], s.y[i]), c, 1, cv::LINE_AA);
      cv::putText(img, s.label, cv::Point(pad + 10, top + pad + 18 * static_cast<int>(j + 1)), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
    }
    cv::putText(img, k < titles.size() ? titles[k] : "", cv::Point(pad, top + 30), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, fmt::format("x [{:.3g}, {:.3g}]  y [{:.3g}, {:.3g}]", x0, x1, y0, y1), cv::Point(pad, top + panel_h - 15),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(80, 80, 80), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img)) throw core::InputError(fmt::format("{}: cannot write the plot", path));
}

}  // namespace ara::app
