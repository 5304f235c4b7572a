#include "ara/world/marker.hpp"


#include <fmt/format.h>
#include <opencv2/aruco.hpp>

#include "ara/core/aruco.hpp"
#include "ara/core/error.hpp"

namespace ara::world {
namespace {
cv::Ptr<cv::aruco::Dictionary> dictionary(const std::string& name) {
  const auto id = core::aruco_dictionary(name);
  if (!id) return nullptr;
  return cv::aruco::getPredefinedDictionary(static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(*id));
}
}  // namespace

std::optional<int> dictionary_size(const std::string& dictionary) {
  const auto dict = world::dictionary(dictionary);
  if (!dict) return std::nullopt;
  return dict->bytesList.rows;
}

MarkerPattern marker_pattern(const std::string& dictionary, int id) {
  const cv::Ptr<cv::aruco::Dictionary> dict = world::dictionary(dictionary);
  if (!dict) throw core::InputError(fmt::format("unknown ArUco dictionary '{}'", dictionary));
  if (id < 0 || id >= dict->bytesList.rows)
    throw core::InputError(
        fmt::format("marker id {} is outside dictionary {} (ids 0..{})", id, dictionary, dict->bytesList.rows - 1));
  MarkerPattern pattern;
  pattern.side = dict->markerSize + 2;
  cv::Mat img;
  cv::aruco::drawMarker(dict, id, pattern.side, img, 1);  // one pixel per cell
  pattern.cells.resize(static_cast<std::size_t>(pattern.side) * pattern.side);
  for (int r = 0; r < pattern.side; ++r)
    for (int c = 0; c < pattern.side; ++c) pattern.cells[r * pattern.side + c] = img.at<std::uint8_t>(r, c) > 127 ? 1 : 0;
  return pattern;
}

}  // namespace ara::world
