#pragma once
#include <string>

#include <Eigen/Geometry>

#include "ara/perception/switching.hpp"

namespace ara::app {
/// Draws the paper's Fig. 11 and 12 for the last decision of `perception` as a PNG: a top view (base
/// frame) of the surfaces' points, Algorithm 1's boundary set, Algorithm 2's rectangles (the accepted
/// one green, the others red), our target (blue, with its x and y axes) and candidate footprints
/// (cyan); beside it a side view (x, z) with the base height and each surface's height.
void draw_decision(const std::string& path, const perception::SwitchingPerception& perception,
                   const Eigen::Isometry3d& T_base_camera);
}  // namespace ara::app
