#include "perception_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <set>

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "ara/world/rgbd_camera.hpp"
#include "ara/world/scenes.hpp"
#include "render_bench.hpp"

namespace ara::bench {
namespace {
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? -1 : v[v.size() / 2];
}

struct PclResult {
  double pass_ms = 0, voxel_ms = 0, sac_ms = 0;
  int planes = 0;
  std::size_t downsampled = 0;
  Eigen::Vector3d first_normal = Eigen::Vector3d::Zero();
};

// The PCL-standard pipeline, configured with the same parameters as ours.
PclResult run_pcl(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& input, const perception::SwitchingParams& p) {
  PclResult r;
  pcl::PointCloud<pcl::PointXYZ>::Ptr passed(new pcl::PointCloud<pcl::PointXYZ>), down(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PassThrough<pcl::PointXYZ> pass;
  pass.setInputCloud(input);
  pass.setFilterFieldName(p.preprocess.pass_axis == 0 ? "x" : p.preprocess.pass_axis == 1 ? "y" : "z");
  pass.setFilterLimits(static_cast<float>(p.preprocess.pass_min), static_cast<float>(p.preprocess.pass_max));
  const auto t0 = Clock::now();
  pass.filter(*passed);  // also drops NaN points
  const auto t1 = Clock::now();
  pcl::VoxelGrid<pcl::PointXYZ> voxel;
  voxel.setInputCloud(passed);
  const float leaf = static_cast<float>(p.preprocess.voxel_leaf);
  voxel.setLeafSize(leaf, leaf, leaf);
  voxel.filter(*down);
  const auto t2 = Clock::now();
  r.downsampled = down->size();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(p.planes.distance_threshold);
  seg.setMaxIterations(p.planes.max_iterations);
  seg.setProbability(p.planes.confidence);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>(*down)), next(new pcl::PointCloud<pcl::PointXYZ>);
  for (int k = 0; k < p.planes.max_planes && static_cast<int>(rest->size()) >= p.planes.min_plane_points; ++k) {
    pcl::ModelCoefficients coefficients;
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    seg.setInputCloud(rest);
    seg.segment(*inliers, coefficients);
    if (static_cast<int>(inliers->indices.size()) < p.planes.min_plane_points) break;
    if (k == 0) r.first_normal = Eigen::Vector3d(coefficients.values[0], coefficients.values[1], coefficients.values[2]).normalized();
    ++r.planes;
    extract.setInputCloud(rest);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*next);
    rest.swap(next);
  }
  r.pass_ms = ms(t0, t1), r.voxel_ms = ms(t1, t2), r.sac_ms = ms(t2, Clock::now());
  return r;
}
}  // namespace

nlohmann::json bench_perception(const PerceptionBenchOptions& o) {
  const Eigen::Isometry3d T_base_camera = world::load_camera_mount(o.robot_yaml);
  const auto scenes = world::perception_scenes(o.seed);
  std::vector<core::Cloud> frames;
  for (std::size_t i = 0; i < scenes.size() && static_cast<int>(frames.size()) < o.frames; i += std::max<std::size_t>(1, scenes.size() / o.frames)) {
    const world::RgbdCamera camera(scenes[i].world, world::CameraModel{});
    frames.push_back(camera.render(scenes[i].T_world_base * T_base_camera, o.seed + i).cloud);
  }
  std::vector<double> pcl_ms, ours_ms, total_ms, pre_ms, planes_ms, footing_ms, paper_ms, pcl_pass, pcl_voxel, pcl_sac;
  int pcl_planes = 0, our_planes = 0;
  std::vector<double> normal_diff_deg;
  perception::SwitchingPerception ours(o.params);
  perception::VoxelGrid grid;
  perception::PlaneDetector planes;
  perception::Points voxels;
  std::vector<perception::Surface> surfaces;
  for (const core::Cloud& f : frames) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
    pc->width = f.width, pc->height = f.height, pc->is_dense = false;
    pc->points.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) pc->points[i] = pcl::PointXYZ(f.points[i].x(), f.points[i].y(), f.points[i].z());
    for (int r = 0; r < o.repeats; ++r) {
      auto t0 = Clock::now();
      const PclResult pr = run_pcl(pc, o.params);
      auto t1 = Clock::now();
      grid.filter(f, o.params.preprocess, voxels);
      planes.detect(voxels, o.params.planes, surfaces);
      auto t2 = Clock::now();
      const perception::Decision& d = ours.perceive(f, T_base_camera);
      auto t3 = Clock::now();
      pcl_ms.push_back(ms(t0, t1));
      pcl_pass.push_back(pr.pass_ms), pcl_voxel.push_back(pr.voxel_ms), pcl_sac.push_back(pr.sac_ms);
      ours_ms.push_back(ms(t1, t2));
      total_ms.push_back(ms(t2, t3));
      pre_ms.push_back(d.timing.preprocess_ms);
      planes_ms.push_back(d.timing.planes_ms);
      footing_ms.push_back(d.timing.footing_ms);
      paper_ms.push_back(d.timing.paper_ms);
      if (r == 0) {
        pcl_planes += pr.planes;
        std::set<int> distinct;
        for (const auto& s : surfaces) distinct.insert(s.plane);
        our_planes += static_cast<int>(distinct.size());
        if (!surfaces.empty() && pr.planes > 0)
          normal_diff_deg.push_back(std::acos(std::min(1.0, std::abs(pr.first_normal.dot(surfaces.front().normal)))) * 180 / std::numbers::pi);
      }
    }
  }
  const double pcl = median(pcl_ms), mine = median(ours_ms);
  return {{"ours_ms", mine},
          {"pcl_ms", pcl},
          {"ratio", pcl / mine},
          {"ours_total_ms", median(total_ms)},
          {"pcl_stages_ms", {{"passthrough", median(pcl_pass)}, {"voxelgrid", median(pcl_voxel)}, {"sac_planes", median(pcl_sac)}}},
          {"ours_stages_ms",
           {{"preprocess", median(pre_ms)}, {"planes", median(planes_ms)}, {"footing", median(footing_ms)}, {"paper", median(paper_ms)}}},
          {"frames", frames.size()},
          {"runs_per_frame", o.repeats},
          {"planes_pcl", pcl_planes},
          {"planes_ours", our_planes},
          {"largest_plane_normal_difference_deg", median(normal_diff_deg)},
          {"threads", 1},
          {"cpu", cpu_model()},
          {"seed", o.seed}};
}

}  // namespace ara::bench
