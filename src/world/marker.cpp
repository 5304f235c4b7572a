#include "ara/world/marker.hpp"

#include <map>

#include <fmt/format.h>
#include <opencv2/aruco.hpp>

#include "ara/core/error.hpp"

namespace ara::world {
namespace {
const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME>& dictionaries() {
  using namespace cv::aruco;
  static const std::map<std::string, PREDEFINED_DICTIONARY_NAME> names = {
      {"DICT_4X4_50", DICT_4X4_50},       {"DICT_4X4_100", DICT_4X4_100},   {"DICT_4X4_250", DICT_4X4_250},
      {"DICT_4X4_1000", DICT_4X4_1000},   {"DICT_5X5_50", DICT_5X5_50},     {"DICT_5X5_100", DICT_5X5_100},
      {"DICT_5X5_250", DICT_5X5_250},     {"DICT_5X5_1000", DICT_5X5_1000}, {"DICT_6X6_50", DICT_6X6_50},
      {"DICT_6X6_100", DICT_6X6_100},     {"DICT_6X6_250", DICT_6X6_250},   {"DICT_6X6_1000", DICT_6X6_1000},
      {"DICT_7X7_50", DICT_7X7_50},       {"DICT_7X7_100", DICT_7X7_100},   {"DICT_7X7_250", DICT_7X7_250},
      {"DICT_7X7_1000", DICT_7X7_1000},   {"DICT_ARUCO_ORIGINAL", DICT_ARUCO_ORIGINAL},
      {"DICT_APRILTAG_16h5", DICT_APRILTAG_16h5}, {"DICT_APRILTAG_25h9", DICT_APRILTAG_25h9},
      {"DICT_APRILTAG_36h10", DICT_APRILTAG_36h10}, {"DICT_APRILTAG_36h11", DICT_APRILTAG_36h11}};
  return names;
}
}  // namespace

std::optional<int> dictionary_size(const std::string& dictionary) {
  const auto it = dictionaries().find(dictionary);
  if (it == dictionaries().end()) return std::nullopt;
  return cv::aruco::getPredefinedDictionary(it->second)->bytesList.rows;
}

MarkerPattern marker_pattern(const std::string& dictionary, int id) {
  const auto it = dictionaries().find(dictionary);
  if (it == dictionaries().end()) throw core::InputError(fmt::format("unknown ArUco dictionary '{}'", dictionary));
  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(it->second);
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
