#pragma once
// ArUco marker patterns for decals (OpenCV's predefined dictionaries).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ara::world {

/// Number of markers in a predefined dictionary such as "DICT_4X4_50", or nullopt for an unknown name.
std::optional<int> dictionary_size(const std::string& dictionary);

/// A marker's cells, black border included: side x side values, 0 black, 1 white, row-major with
/// row 0 at the marker's top (+y in the marker frame).
struct MarkerPattern {
  int side = 0;
  std::vector<std::uint8_t> cells;
};
/// Throws InputError for an unknown dictionary or an id outside it.
MarkerPattern marker_pattern(const std::string& dictionary, int id);

}  // namespace ara::world
