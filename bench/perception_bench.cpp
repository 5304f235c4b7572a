#include "perception_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <set>

#include <omp.h>
#include <opencv2/core/utility.hpp>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "ara/core/robot_facts.hpp"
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

// The PCL-standard pipeline, configured once with the same parameters as ours; its clouds are
// reused from frame to frame, as ours are.
class PclPipeline {
 public:
  explicit PclPipeline(const perception::SwitchingParams& p) : p_(p.planes) {
    pass_.setFilterFieldName(p.preprocess.pass_axis == 0 ? "x" : p.preprocess.pass_axis == 1 ? "y" : "z");
    pass_.setFilterLimits(static_cast<float>(p.preprocess.pass_min), static_cast<float>(p.preprocess.pass_max));
    const float leaf = static_cast<float>(p.preprocess.voxel_leaf);
    voxel_.setLeafSize(leaf, leaf, leaf);
    seg_.setOptimizeCoefficients(true);
    seg_.setModelType(pcl::SACMODEL_PLANE);
    seg_.setMethodType(pcl::SAC_RANSAC);
    seg_.setDistanceThreshold(p.planes.distance_threshold);
    seg_.setMaxIterations(p.planes.max_iterations);
    seg_.setProbability(p.planes.confidence);
    extract_.setNegative(true);
  }

  PclResult run(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& input) {
    PclResult r;
    const auto t0 = Clock::now();
    pass_.setInputCloud(input);
    pass_.filter(*passed_);  // also drops NaN points
    const auto t1 = Clock::now();
    voxel_.setInputCloud(passed_);
    voxel_.filter(*down_);
    const auto t2 = Clock::now();
    r.downsampled = down_->size();
    *rest_ = *down_;
    for (int k = 0; k < p_.max_planes && static_cast<int>(rest_->size()) >= p_.min_plane_points; ++k) {
      seg_.setInputCloud(rest_);
      seg_.segment(*inliers_, coefficients_);
      if (static_cast<int>(inliers_->indices.size()) < p_.min_plane_points) break;
      if (k == 0) r.first_normal = Eigen::Vector3d(coefficients_.values[0], coefficients_.values[1], coefficients_.values[2]).normalized();
      ++r.planes;
      extract_.setInputCloud(rest_);
      extract_.setIndices(inliers_);
      extract_.filter(*next_);
      rest_.swap(next_);
    }
    r.pass_ms = ms(t0, t1), r.voxel_ms = ms(t1, t2), r.sac_ms = ms(t2, Clock::now());
    return r;
  }

 private:
  using CloudPtr = pcl::PointCloud<pcl::PointXYZ>::Ptr;
  perception::PlaneParams p_;
  pcl::PassThrough<pcl::PointXYZ> pass_;
  pcl::VoxelGrid<pcl::PointXYZ> voxel_;
  pcl::SACSegmentation<pcl::PointXYZ> seg_;
  pcl::ExtractIndices<pcl::PointXYZ> extract_;
  pcl::ModelCoefficients coefficients_;
  pcl::PointIndices::Ptr inliers_{new pcl::PointIndices};
  CloudPtr passed_{new pcl::PointCloud<pcl::PointXYZ>}, down_{new pcl::PointCloud<pcl::PointXYZ>}, rest_{new pcl::PointCloud<pcl::PointXYZ>},
      next_{new pcl::PointCloud<pcl::PointXYZ>};
};

// The pixels our pre-processing reads at `stride` (every stride-th pixel of every stride-th row),
// as an organised PCL cloud: PCL gets exactly the points ours looks at.
pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud(const core::Cloud& f, int stride) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->width = (f.width + stride - 1) / stride, pc->height = (f.height + stride - 1) / stride, pc->is_dense = false;
  pc->points.reserve(static_cast<std::size_t>(pc->width) * pc->height);
  for (int row = 0; row < f.height; row += stride)
    for (int col = 0; col < f.width; col += stride) {
      const Eigen::Vector3f& q = f.points[static_cast<std::size_t>(row) * f.width + col];
      pc->points.emplace_back(q.x(), q.y(), q.z());
    }
  return pc;
}

// Both pipelines on the same pixels of the same frames at one pixel stride.
nlohmann::json compare_at_stride(const std::vector<core::Cloud>& frames, const Eigen::Isometry3d& T_base_camera,
                                 const PerceptionBenchOptions& o, int stride) {
  perception::SwitchingParams params = o.params;
  params.preprocess.pixel_stride = stride;
  std::vector<double> pcl_ms, ours_ms, total_ms, pre_ms, planes_ms, footing_ms, paper_ms, pcl_pass, pcl_voxel, pcl_sac;
  int pcl_planes = 0, our_planes = 0;
  std::size_t pcl_points = 0;
  std::vector<double> normal_diff_deg;
  PclPipeline pcl(params);
  perception::SwitchingPerception ours(params);
  perception::VoxelGrid grid;
  perception::PlaneDetector planes;
  perception::Points voxels;
  std::vector<perception::Surface> surfaces;
  for (const core::Cloud& f : frames) {
    const pcl::PointCloud<pcl::PointXYZ>::Ptr pc = pcl_cloud(f, stride);
    pcl_points += pc->size();
    for (int r = 0; r < o.repeats; ++r) {
      auto t0 = Clock::now();
      const PclResult pr = pcl.run(pc);
      auto t1 = Clock::now();
      grid.filter(f, params.preprocess, voxels);
      planes.detect(voxels, params.planes, surfaces);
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
  const double pcl_median = median(pcl_ms), mine = median(ours_ms);
  return {{"pixel_stride", stride},
          {"pixels_per_frame", frames.empty() ? 0 : pcl_points / frames.size()},
          {"ours_ms", mine},
          {"pcl_ms", pcl_median},
          {"ratio", pcl_median / mine},
          {"ours_total_ms", median(total_ms)},
          {"pcl_stages_ms", {{"passthrough", median(pcl_pass)}, {"voxelgrid", median(pcl_voxel)}, {"sac_planes", median(pcl_sac)}}},
          {"ours_stages_ms",
           {{"preprocess", median(pre_ms)}, {"planes", median(planes_ms)}, {"footing", median(footing_ms)}, {"paper", median(paper_ms)}}},
          {"planes_pcl", pcl_planes},
          {"planes_ours", our_planes},
          {"largest_plane_normal_difference_deg", median(normal_diff_deg)}};
}

// One thread for every library either pipeline may use, for the bench's duration.
class SingleThreaded {
 public:
  SingleThreaded() : cv_(cv::getNumThreads()), omp_(omp_get_max_threads()) {
    cv::setNumThreads(1);
    omp_set_num_threads(1);
  }
  ~SingleThreaded() {
    cv::setNumThreads(cv_);
    omp_set_num_threads(omp_);
  }
  SingleThreaded(const SingleThreaded&) = delete;
  SingleThreaded& operator=(const SingleThreaded&) = delete;

 private:
  int cv_, omp_;
};
}  // namespace

nlohmann::json bench_perception(const PerceptionBenchOptions& options) {
  const core::RobotFacts facts = core::load_robot_facts(options.robot_yaml);
  PerceptionBenchOptions o = options;
  o.params.set_footprint(facts.footprint_length, facts.footprint_width);
  const Eigen::Isometry3d T_base_camera = facts.T_base_camera;
  const auto scenes = world::perception_scenes(o.seed);
  std::vector<core::Cloud> frames;
  for (std::size_t i = 0; i < scenes.size() && static_cast<int>(frames.size()) < o.frames; i += std::max<std::size_t>(1, scenes.size() / o.frames)) {
    const world::RgbdCamera camera(scenes[i].world, world::CameraModel{});
    frames.push_back(camera.render(scenes[i].T_world_base * T_base_camera, o.seed + i).cloud);
  }
  const SingleThreaded one_thread;
  nlohmann::json rows = nlohmann::json::array();
  for (const int stride : {1, 2}) rows.push_back(compare_at_stride(frames, T_base_camera, o, stride));
  return {{"rows", rows},
          {"frames", frames.size()},
          {"runs_per_frame", o.repeats},
          {"threads", {{"opencv", cv::getNumThreads()}, {"openmp", omp_get_max_threads()}}},
          {"cpu", cpu_model()},
          {"seed", o.seed}};
}

}  // namespace ara::bench
