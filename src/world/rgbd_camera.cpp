#include "ara/world/rgbd_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
#include "ara/core/random.hpp"
#include "ara/core/validate.hpp"
#include "ara/world/corrosion.hpp"
#include "ara/world/marker.hpp"

namespace ara::world {
namespace {

constexpr int kPacket = 8;  // rays per rtcIntersect8 call: 8 neighbouring pixels of one row

enum class Face : std::uint8_t { top, bottom, side };

struct Decal {
  Eigen::Vector2d centre;
  Eigen::Matrix2d face_to_decal;  // rotation by -yaw
  double half_marker = 0;         // m, half side of the black square
  double half_decal = 0;          // m, with the white quiet zone
  double cell = 0;                // m
  MarkerPattern pattern;
};

struct MemberScene {
  Eigen::Isometry3d T_member_world;
  Eigen::Vector3d normal_world;  // top face's outward normal
  double thickness = 0;
  std::vector<Face> faces;       // per Embree primitive
  core::RegionRaster raster;     // exact inside test for the face rectangles' filter
  FaceTexture texture;
  std::vector<Decal> decals;
};

using core::mix64;
using core::unit_interval;

// Inverse normal CDF (Acklam's rational approximation, relative error < 1.2e-9).
double inverse_normal_cdf(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549671010243838e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - 0.02425) return -inverse_normal_cdf(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

// A standard normal draw from 64 random bits: 4096 equal-probability bins of the inverse CDF,
// interpolated linearly (tails truncated at the outermost bin centres, +-3.7 sigma). About 20x
// cheaper than Box-Muller, which would cost ~12 ms of a 640 x 480 frame.
double standard_normal(std::uint64_t bits) {
  constexpr int kBins = 4096;
  static const std::vector<double> table = [] {
    std::vector<double> t(kBins + 1);
    for (int i = 0; i <= kBins; ++i) t[i] = inverse_normal_cdf((i + 0.5) / (kBins + 1));
    return t;
  }();
  const std::size_t i = bits >> 52;                                        // 12 bits: bin
  const double f = static_cast<double>((bits >> 20) & 0xFFFFFFFFull) * (1.0 / 4294967296.0);  // 32 bits: position
  return table[i] + f * (table[i + 1] - table[i]);
}

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0)); }

}  // namespace

void CameraModel::validate() const {
  intrinsics.validate();
  core::require_ordered("min_range", min_range, "max_range", max_range);
  core::require_positive("min_range", min_range);
  core::require_in_range("dropout", dropout, 0.0, 0.999);
  core::require_non_negative("noise.base", noise.base);
  core::require_non_negative("noise.quadratic", noise.quadratic);
  core::require_finite("noise.reference", noise.reference);
  core::require_in_range("projector_baseline", projector_baseline, -1.0, 1.0);
  if ((disparity.enabled || shadows) && std::abs(projector_baseline) < 1e-3)
    throw core::ParameterError(fmt::format("projector_baseline = {}: disparity quantisation and shadows need a baseline of at least 1 mm", projector_baseline));
  core::require_in_range("disparity.step_px", disparity.step_px, 1e-3, 4.0);
  core::require_non_negative("returns.weak_signal", returns.weak_signal);
  core::require_ordered("returns.weak_signal", returns.weak_signal, "returns.full_signal", returns.full_signal);
  core::require_in_range("flying_pixels.probability", flying_pixels.probability, 0.0, 1.0);
  core::require_positive("flying_pixels.min_jump", flying_pixels.min_jump);
  core::require_in_range("mount_error.translation", mount_error.translation, 0.0, 0.1);
  core::require_in_range("mount_error.rotation_deg", mount_error.rotation_deg, 0.0, 10.0);
}

double ReturnModel::return_probability(double signal) const {
  if (!enabled) return 1.0;
  if (full_signal <= weak_signal) return signal >= full_signal ? 1.0 : 0.0;
  return std::clamp((signal - weak_signal) / (full_signal - weak_signal), 0.0, 1.0);
}

CameraModel CameraModel::ideal() { return CameraModel{}.without_sensor_effects(); }

CameraModel CameraModel::without_sensor_effects() const {
  CameraModel m = *this;
  m.disparity.enabled = false;
  m.returns.enabled = false;
  m.shadows = false;
  m.flying_pixels.probability = 0;
  m.dropout = 0;
  m.mount_error.translation = 0;
  m.mount_error.rotation_deg = 0;
  return m;
}

Eigen::Isometry3d CameraModel::mount_error_of(std::uint64_t run_seed) const {
  core::SplitMix64 rng{mix64(run_seed ^ 0x6d6f756e74ull)};
  auto direction = [&] {
    for (;;) {  // uniform on the sphere: rejection from the cube
      const Eigen::Vector3d d(2 * rng.uniform() - 1, 2 * rng.uniform() - 1, 2 * rng.uniform() - 1);
      const double n = d.norm();
      if (n > 1e-3 && n <= 1) return Eigen::Vector3d(d / n);
    }
  };
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.translation() = mount_error.translation * direction();
  e.linear() = Eigen::AngleAxisd(mount_error.rotation_deg * std::numbers::pi / 180.0, direction()).toRotationMatrix();
  return e;
}

CameraModel CameraModel::from_yaml(const core::YamlMap& map) {
  CameraModel m;
  core::read_params(map, m);
  m.validate();
  return m;
}

CameraModel CameraModel::parse(const std::string& yaml, const std::string& source) {
  const core::YamlMap root = core::YamlMap::parse(yaml, source);
  const core::YamlMap camera = root.map("camera");
  root.finish();
  try {
    return from_yaml(camera);
  } catch (const core::ParameterError& e) {
    throw core::InputError(fmt::format("{}: camera.{}", source, e.what()));
  }
}

CameraModel CameraModel::load(const std::string& path) { return parse(core::read_text_file(path), path); }

core::Mono16Image RgbdFrame::labels() const {
  core::Mono16Image img(rgb.width, rgb.height);
  img.data = label;
  return img;
}

struct RgbdCamera::Impl {
  World world;
  CameraModel model;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::unique_ptr<MemberScene>> members;
  std::size_t triangles = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void apply_depth_effects(std::uint64_t frame_seed, RgbdFrame& out, std::vector<std::uint8_t>& lost) const;

  void add_member(const Member& m, std::size_t index) {
    auto ms = std::make_unique<MemberScene>();
    ms->T_member_world = m.pose.inverse();
    ms->normal_world = m.pose.linear().col(2);
    ms->thickness = m.thickness;
    ms->raster = core::RegionRaster(m.face, kFaceTexel);
    ms->texture = FaceTexture(ms->raster, m.corrosion, m.corrosion ? mix64(m.corrosion->seed) : mix64(index + 0x51A7));
    for (const Marker& mk : world.markers) {
      if (mk.member != m.name) continue;
      Decal d;
      d.pattern = marker_pattern(mk.dictionary, mk.id);
      d.centre = mk.xy;
      d.face_to_decal = Eigen::Rotation2Dd(-mk.yaw).toRotationMatrix();
      d.half_marker = mk.size / 2;
      d.cell = mk.size / d.pattern.side;
      d.half_decal = d.half_marker + d.cell;
      ms->decals.push_back(std::move(d));
    }

    // Top and bottom faces are each one rectangle over the outline's bounding box; the intersection
    // filter keeps only hits inside the region (holes and concave parts are cut there, exactly).
    // Side walls are two triangles per boundary edge. This keeps the BVH small: triangulating a plate
    // with bolt holes gives long slivers whose boxes overlap everywhere.
    std::vector<Eigen::Vector2d> ring;  // outline then holes
    std::vector<std::pair<std::size_t, std::size_t>> ring_edges;
    auto add_ring = [&](const core::Polygon2& poly) {
      const std::size_t start = ring.size();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        ring.push_back(poly[i]);
        ring_edges.emplace_back(start + i, start + (i + 1) % poly.size());
      }
    };
    add_ring(m.face.outline);
    for (const auto& h : m.face.holes) add_ring(h);
    const Eigen::Vector2d lo = ms->raster.origin();
    const Eigen::Vector2d hi = lo + ms->raster.resolution() * Eigen::Vector2d(ms->raster.cols(), ms->raster.rows());
    const std::vector<Eigen::Vector2d> quad = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};

    const std::size_t nv = 2 * (quad.size() + ring.size());
    const std::size_t nt = 4 + 2 * ring_edges.size();
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    std::size_t v = 0;
    auto put_vertex = [&](const Eigen::Vector2d& xy, double z) {
      const Eigen::Vector3d p = m.pose * Eigen::Vector3d(xy.x(), xy.y(), z);
      vb[3 * v] = static_cast<float>(p.x());
      vb[3 * v + 1] = static_cast<float>(p.y());
      vb[3 * v + 2] = static_cast<float>(p.z());
      return static_cast<unsigned>(v++);
    };
    std::size_t k = 0;
    auto put_triangle = [&](unsigned a, unsigned b, unsigned c, Face face) {
      ib[3 * k] = a, ib[3 * k + 1] = b, ib[3 * k + 2] = c;
      ms->faces.push_back(face);
      ++k;
    };
    unsigned top[4], bottom[4];
    for (int i = 0; i < 4; ++i) top[i] = put_vertex(quad[i], 0.0);
    for (int i = 0; i < 4; ++i) bottom[i] = put_vertex(quad[i], -m.thickness);
    put_triangle(top[0], top[1], top[2], Face::top);
    put_triangle(top[0], top[2], top[3], Face::top);
    put_triangle(bottom[0], bottom[2], bottom[1], Face::bottom);
    put_triangle(bottom[0], bottom[3], bottom[2], Face::bottom);
    const unsigned ring_top = static_cast<unsigned>(v);
    for (const auto& p : ring) put_vertex(p, 0.0);
    const unsigned ring_bottom = static_cast<unsigned>(v);
    for (const auto& p : ring) put_vertex(p, -m.thickness);
    for (const auto& [a, b] : ring_edges) {
      put_triangle(ring_top + a, ring_top + b, ring_bottom + b, Face::side);
      put_triangle(ring_top + a, ring_bottom + b, ring_bottom + a, Face::side);
    }
    rtcSetGeometryUserData(geom, ms.get());
    rtcSetGeometryIntersectFilterFunction(geom, &face_filter);
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    if (id != index) throw std::logic_error("embree geometry ids are not sequential");
    triangles += k;
    members.push_back(std::move(ms));
  }

  // Embree intersection filter: a hit on a face rectangle counts only inside the member's region.
  static void face_filter(const RTCFilterFunctionNArguments* args) {
    const auto* ms = static_cast<const MemberScene*>(args->geometryUserPtr);
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
      if (args->valid[i] != -1) continue;
      if (ms->faces[RTCHitN_primID(args->hit, n, i)] == Face::side) continue;
      const Eigen::Vector3d o(RTCRayN_org_x(args->ray, n, i), RTCRayN_org_y(args->ray, n, i), RTCRayN_org_z(args->ray, n, i));
      const Eigen::Vector3d d(RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i), RTCRayN_dir_z(args->ray, n, i));
      const Eigen::Vector3d p = ms->T_member_world * (o + static_cast<double>(RTCRayN_tfar(args->ray, n, i)) * d);
      if (!ms->raster.contains(p.head<2>())) args->valid[i] = 0;
    }
  }

  // True on a decal or within 4 mm of it (more than a pixel at the ranges the camera sees it).
  static bool near_decal(const MemberScene& ms, const Eigen::Vector2d& xy) {
    for (const Decal& d : ms.decals) {
      const Eigen::Vector2d q = d.face_to_decal * (xy - d.centre);
      if (std::abs(q.x()) < d.half_decal + 0.004 && std::abs(q.y()) < d.half_decal + 0.004) return true;
    }
    return false;
  }

  // Colour and defect flag of a point on a member's top face (face coordinates).
  void top_face_albedo(const MemberScene& ms, const Eigen::Vector2d& xy, Eigen::Vector3d& albedo, bool& defect) const {
    for (const Decal& d : ms.decals) {
      const Eigen::Vector2d q = d.face_to_decal * (xy - d.centre);
      if (std::abs(q.x()) >= d.half_decal || std::abs(q.y()) >= d.half_decal) continue;
      defect = false;
      if (std::abs(q.x()) >= d.half_marker || std::abs(q.y()) >= d.half_marker) {
        albedo = {235, 235, 235};  // quiet zone
        return;
      }
      const int col = std::clamp(static_cast<int>((q.x() + d.half_marker) / d.cell), 0, d.pattern.side - 1);
      const int row = std::clamp(static_cast<int>((d.half_marker - q.y()) / d.cell), 0, d.pattern.side - 1);
      albedo = d.pattern.cells[row * d.pattern.side + col] ? Eigen::Vector3d(235, 235, 235) : Eigen::Vector3d(20, 20, 20);
      return;
    }
    const std::uint8_t texel = ms.texture.texel(xy);
    const double tone = FaceTexture::tone_of(texel);
    defect = FaceTexture::is_defect(texel);
    if (defect)
      albedo = Eigen::Vector3d(kRustAlbedo[0], kRustAlbedo[1], kRustAlbedo[2]) * (0.65 + 0.7 * tone);  // rust: red-brown, strongly mottled
    else
      albedo = Eigen::Vector3d(kPaintAlbedo[0], kPaintAlbedo[1], kPaintAlbedo[2]) * (0.9 + 0.2 * tone);  // grey paint, faintly mottled
  }
};

RgbdCamera::RgbdCamera(World world, CameraModel model) : impl_(std::make_unique<Impl>()) {
  model.validate();
  validate(world);
  impl_->world = std::move(world);
  impl_->model = model;
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error(fmt::format("embree: cannot create device (error {})", static_cast<int>(rtcGetDeviceError(nullptr))));
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  for (std::size_t i = 0; i < impl_->world.members.size(); ++i) impl_->add_member(impl_->world.members[i], i);
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) throw std::runtime_error("embree: scene build failed");
}

RgbdCamera::~RgbdCamera() = default;

const World& RgbdCamera::world() const { return impl_->world; }
const CameraModel& RgbdCamera::model() const { return impl_->model; }
std::size_t RgbdCamera::triangle_count() const { return impl_->triangles; }

RgbdFrame RgbdCamera::render(const Eigen::Isometry3d& T_world_camera, std::uint64_t seed) const {
  RgbdFrame frame;
  render(T_world_camera, seed, frame);
  return frame;
}

void RgbdCamera::render(const Eigen::Isometry3d& T_world_camera, std::uint64_t seed, RgbdFrame& out) const {
  if (!T_world_camera.matrix().allFinite()) throw core::InputError("render: camera pose is not finite");
  const Impl& im = *impl_;
  const core::CameraIntrinsics& K = im.model.intrinsics;
  const int W = K.width, H = K.height;
  const std::size_t n = static_cast<std::size_t>(W) * H;
  out.cloud.width = W;
  out.cloud.height = H;
  out.cloud.points.resize(n);
  if (out.rgb.width != W || out.rgb.height != H) out.rgb = core::RgbImage(W, H);
  out.label.assign(n, 0);
  out.true_depth.assign(n, std::numeric_limits<float>::quiet_NaN());
  thread_local std::vector<std::uint8_t> lost;
  lost.assign(n, 0);

  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const std::uint64_t frame_seed = mix64(seed);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(32) int valid[kPacket];
  alignas(32) RTCRayHit8 packet;

  const double inv_fx = 1.0 / K.fx;
  for (int v = 0; v < H; ++v) {
    const double ray_y = (v - K.cy) / K.fy;
    for (int u0 = 0; u0 < W; u0 += kPacket) {
      for (int j = 0; j < kPacket; ++j) {
        const int u = u0 + j;
        valid[j] = u < W ? -1 : 0;
        const Eigen::Vector3d d = R * Eigen::Vector3d((std::min(u, W - 1) - K.cx) * inv_fx, ray_y, 1.0);
        packet.ray.org_x[j] = static_cast<float>(origin.x());
        packet.ray.org_y[j] = static_cast<float>(origin.y());
        packet.ray.org_z[j] = static_cast<float>(origin.z());
        packet.ray.dir_x[j] = static_cast<float>(d.x());
        packet.ray.dir_y[j] = static_cast<float>(d.y());
        packet.ray.dir_z[j] = static_cast<float>(d.z());
        packet.ray.tnear[j] = 0.0f;
        packet.ray.tfar[j] = std::numeric_limits<float>::infinity();
        packet.ray.time[j] = 0.0f;
        packet.ray.mask[j] = 0xFFFFFFFFu;
        packet.ray.id[j] = 0;
        packet.ray.flags[j] = 0;
        packet.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect8(valid, im.scene, &context, &packet);
      for (int j = 0; j < kPacket && u0 + j < W; ++j) {
        const int u = u0 + j;
        const std::size_t idx = static_cast<std::size_t>(v) * W + u;
        std::uint8_t* px = out.rgb.px(u, v);
        const unsigned geom = packet.hit.geomID[j];
        if (geom == RTC_INVALID_GEOMETRY_ID) {
          px[0] = 25, px[1] = 28, px[2] = 32;  // background
          continue;
        }
        const MemberScene& ms = *im.members[geom];
        const Face face = ms.faces[packet.hit.primID[j]];
        const Eigen::Vector3d ray_cam((u - K.cx) * inv_fx, ray_y, 1.0);
        const Eigen::Vector3d d = R * ray_cam;  // double precision, for the exact face intersection
        double depth = packet.ray.tfar[j];  // ray z is 1, so t is the optical depth
        Eigen::Vector3d normal;
        Eigen::Vector3d albedo(95, 98, 102);  // bare steel on edges and undersides
        bool defect = false;
        if (face == Face::side) {
          normal = Eigen::Vector3d(packet.hit.Ng_x[j], packet.hit.Ng_y[j], packet.hit.Ng_z[j]).normalized();
        } else {
          // Exact intersection with the face plane in double precision.
          const Eigen::Vector3d o_m = ms.T_member_world * origin;
          const Eigen::Vector3d d_m = ms.T_member_world.linear() * d;
          const double plane_z = face == Face::top ? 0.0 : -ms.thickness;
          depth = (plane_z - o_m.z()) / d_m.z();
          normal = face == Face::top ? ms.normal_world : -ms.normal_world;
          if (face == Face::top) {
            const Eigen::Vector2d xy = (o_m + depth * d_m).head<2>();
            im.top_face_albedo(ms, xy, albedo, defect);
            if (im.near_decal(ms, xy)) {
              // Decal edges are sharp: average 4 x 4 samples over the pixel's area, as a sensor
              // integrates it (nearest sampling would quantise the corners that localization measures).
              Eigen::Vector3d sum = Eigen::Vector3d::Zero();
              bool unused = false;
              for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) {
                  const Eigen::Vector3d ds = ms.T_member_world.linear() * (R * Eigen::Vector3d((u - 0.375 + 0.25 * a - K.cx) * inv_fx,
                                                                                                (v - 0.375 + 0.25 * b - K.cy) / K.fy, 1.0));
                  Eigen::Vector3d sample;
                  im.top_face_albedo(ms, (o_m + (-o_m.z() / ds.z()) * ds).head<2>(), sample, unused);
                  sum += sample;
                }
              albedo = sum / 16.0;
            }
          }
        }
        out.label[idx] = static_cast<std::uint16_t>((geom + 1) | (defect ? kDefectBit : 0));

        const std::uint64_t h2 = mix64(mix64(frame_seed ^ (idx * 0xD1B54A32D192ED03ull)));
        const std::uint64_t h3 = mix64(h2);
        const double cos_incidence = std::abs(normal.dot(d)) / ray_cam.norm();
        const double shade = 0.3 + 0.7 * cos_incidence;
        const double grain = (unit_interval(h3) - 0.5) * 6.0;  // +-3 levels of sensor noise
        px[0] = to_byte(albedo.x() * shade + grain);
        px[1] = to_byte(albedo.y() * shade + grain);
        px[2] = to_byte(albedo.z() * shade + grain);

        out.true_depth[idx] = static_cast<float>(depth);
        const double reflectance = (0.299 * albedo.x() + 0.587 * albedo.y() + 0.114 * albedo.z()) / 255.0;
        const std::uint64_t h4 = mix64(h3);
        const bool returned = unit_interval(h4) < im.model.returns.return_probability(reflectance * cos_incidence);
        const bool dropped = im.model.dropout > 0 && unit_interval(h2) < im.model.dropout;
        lost[idx] = !returned || dropped;
      }
    }
  }
  im.apply_depth_effects(frame_seed, out, lost);
}

// Projector shadows, flying pixels, noise, quantisation and the range limits, from the exact
// depths of the ray cast; `lost` marks the pixels that already returned nothing.
void RgbdCamera::Impl::apply_depth_effects(std::uint64_t frame_seed, RgbdFrame& out, std::vector<std::uint8_t>& lost) const {
  const core::CameraIntrinsics& K = model.intrinsics;
  const int W = K.width, H = K.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double fb = K.fx * model.projector_baseline;
  const std::vector<float>& z = out.true_depth;
  if (model.shadows) {
    // The projector and the camera are a stereo pair along optical x: the hit seen at column u lies
    // on the projector's column u - fx b / z. Along a row, a hit is lit only if no hit nearer the
    // projector covers its projector column: sweep from the projector's side and keep the extreme
    // projector column seen so far (exact for the rectified pair, to the pixel grid).
    const bool from_right = model.projector_baseline > 0;
    for (int v = 0; v < H; ++v) {
      double extreme = from_right ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
      for (int i = 0; i < W; ++i) {
        const int u = from_right ? W - 1 - i : i;
        const std::size_t idx = static_cast<std::size_t>(v) * W + u;
        if (!(z[idx] > 0)) continue;
        const double up = u - fb / z[idx];
        if (from_right ? up > extreme : up < extreme)
          lost[idx] = 1;
        else
          extreme = up;
      }
    }
  }
  const double fly_p = model.flying_pixels.probability, jump = model.flying_pixels.min_jump;
  const double step = model.disparity.step_px;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t idx = static_cast<std::size_t>(v) * W + u;
      Eigen::Vector3f& point = out.cloud.points[idx];
      double depth = z[idx];
      if (!(depth > 0) || lost[idx]) {
        point.setConstant(nan);
        continue;
      }
      const std::uint64_t h1 = mix64(frame_seed ^ (idx * 0xD1B54A32D192ED03ull) ^ 0xf1e5ull);
      if (fly_p > 0) {
        // The 4-neighbour across the largest jump, if any exceeds min_jump.
        double other = depth;
        auto consider = [&](int uu, int vv) {
          if (uu < 0 || vv < 0 || uu >= W || vv >= H) return;
          const float zn = z[static_cast<std::size_t>(vv) * W + uu];
          if (zn > 0 && std::abs(zn - depth) > jump && std::abs(zn - depth) > std::abs(other - depth)) other = zn;
        };
        consider(u - 1, v), consider(u + 1, v), consider(u, v - 1), consider(u, v + 1);
        if (other != depth && unit_interval(h1) < fly_p) depth += unit_interval(mix64(h1)) * (other - depth);
      }
      if (depth < model.min_range || depth > model.max_range) {
        point.setConstant(nan);
        continue;
      }
      if (model.noise.enabled) depth += model.noise.sigma(depth) * standard_normal(mix64(h1 ^ 0x5eedull));
      if (model.disparity.enabled) {
        const double disparity = std::round(std::abs(fb) / depth / step) * step;  // either side of the camera
        if (!(disparity > 0)) {
          point.setConstant(nan);
          continue;
        }
        depth = std::abs(fb) / disparity;
      }
      point = (depth * K.ray(u, v)).cast<float>();
    }
  }
}

}  // namespace ara::world
