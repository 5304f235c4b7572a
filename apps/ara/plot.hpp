#pragma once
// Small PNG plots for the control verbs (OpenCV drawing; no plotting library needed).
#include <string>
#include <vector>

namespace ara::app {

struct Series {
  std::string label;
  std::vector<double> x, y;
  int colour = 0;  // index into a fixed palette
};

/// One panel per entry of `panels`, stacked vertically; each panel autoscales to its series and
/// draws them as lines with a legend and axis ranges. `equal_aspect[i]` keeps x and y to scale.
void write_plot(const std::string& path, const std::vector<std::vector<Series>>& panels, const std::vector<std::string>& titles,
                const std::vector<bool>& equal_aspect);

}  // namespace ara::app
