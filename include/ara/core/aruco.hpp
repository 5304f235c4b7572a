#pragma once
// Names of OpenCV's predefined ArUco dictionaries, shared by the world's decals and localization.
#include <optional>
#include <string>

namespace ara::core {

/// OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME for a name such as "DICT_4X4_50", or nullopt.
std::optional<int> aruco_dictionary(const std::string& name);

}  // namespace ara::core
