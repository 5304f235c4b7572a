#include "ara/world/rgbd_camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include "ara/core/config.hpp"
#include "ara/core/error.hpp"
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
  CorrosionMap corrosion;
  std::uint64_t texture_seed = 0;
  std::vector<Decal> decals;
};

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unit(std::uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }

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
}

CameraModel CameraModel::from_yaml(const core::YamlMap& map) {
  CameraModel m;
  if (map.has("intrinsics")) {
    const core::YamlMap k = map.map("intrinsics");
    m.intrinsics.width = k.get_or<int>("width", m.intrinsics.width);
    m.intrinsics.height = k.get_or<int>("height", m.intrinsics.height);
    m.intrinsics.fx = k.get_or<double>("fx", m.intrinsics.fx);
    m.intrinsics.fy = k.get_or<double>("fy", m.intrinsics.fy);
    m.intrinsics.cx = k.get_or<double>("cx", m.intrinsics.cx);
    m.intrinsics.cy = k.get_or<double>("cy", m.intrinsics.cy);
    k.finish();
  }
  if (map.has("noise")) {
    const core::YamlMap n = map.map("noise");
    m.noise.enabled = n.get_or<bool>("enabled", m.noise.enabled);
    m.noise.base = n.get_or<double>("base", m.noise.base);
    m.noise.quadratic = n.get_or<double>("quadratic", m.noise.quadratic);
    m.noise.reference = n.get_or<double>("reference", m.noise.reference);
    n.finish();
  }
  m.min_range = map.get_or<double>("min_range", m.min_range);
  m.max_range = map.get_or<double>("max_range", m.max_range);
  m.dropout = map.get_or<double>("dropout", m.dropout);
  map.finish();
  m.validate();
  return m;
}

CameraModel CameraModel::load(const std::string& path) {
  const core::YamlMap root = core::YamlMap::load_file(path);
  const core::YamlMap camera = root.map("camera");
  root.finish();
  try {
    return from_yaml(camera);
  } catch (const core::ParameterError& e) {
    throw core::InputError(fmt::format("{}: camera.{}", path, e.what()));
  }
}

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
  std::vector<MemberScene> members;
  std::size_t triangles = 0;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void add_member(const Member& m, std::size_t index) {
    const core::Triangulation tri = core::triangulate(m.face);
    const std::size_t nv = tri.vertices.size();
    const std::size_t nt = tri.triangles.size();
    std::vector<std::pair<std::size_t, std::size_t>> ring_edges;  // boundary edges of outline and holes
    std::size_t start = 0;
    auto add_ring = [&](std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) ring_edges.emplace_back(start + i, start + (i + 1) % n);
      start += n;
    };
    add_ring(m.face.outline.size());
    for (const auto& h : m.face.holes) add_ring(h.size());

    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 2 * nv));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), 2 * nt + 2 * ring_edges.size()));
    for (std::size_t i = 0; i < nv; ++i) {
      for (int layer = 0; layer < 2; ++layer) {
        const Eigen::Vector3d p = m.pose * Eigen::Vector3d(tri.vertices[i].x(), tri.vertices[i].y(), layer ? -m.thickness : 0.0);
        float* dst = vb + 3 * (layer * nv + i);
        dst[0] = static_cast<float>(p.x());
        dst[1] = static_cast<float>(p.y());
        dst[2] = static_cast<float>(p.z());
      }
    }
    MemberScene ms;
    std::size_t k = 0;
    for (const auto& t : tri.triangles) {  // top face, counter-clockwise seen from +z
      ib[3 * k] = t[0], ib[3 * k + 1] = t[1], ib[3 * k + 2] = t[2];
      ms.faces.push_back(Face::top);
      ++k;
    }
    for (const auto& t : tri.triangles) {  // bottom face, reversed
      ib[3 * k] = t[0] + nv, ib[3 * k + 1] = t[2] + nv, ib[3 * k + 2] = t[1] + nv;
      ms.faces.push_back(Face::bottom);
      ++k;
    }
    for (const auto& [a, b] : ring_edges) {  // side walls, two triangles per boundary edge
      ib[3 * k] = a, ib[3 * k + 1] = b, ib[3 * k + 2] = b + nv;
      ib[3 * k + 3] = a, ib[3 * k + 4] = b + nv, ib[3 * k + 5] = a + nv;
      ms.faces.push_back(Face::side);
      ms.faces.push_back(Face::side);
      k += 2;
    }
    rtcCommitGeometry(geom);
    const unsigned id = rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    if (id != index) throw std::logic_error("embree geometry ids are not sequential");
    triangles += k;

    ms.T_member_world = m.pose.inverse();
    ms.normal_world = m.pose.linear().col(2);
    ms.thickness = m.thickness;
    ms.texture_seed = mix(index + 0x51A7);
    if (m.corrosion) {
      ms.corrosion = CorrosionMap::generate(m.face, *m.corrosion);
      ms.texture_seed = mix(m.corrosion->seed);
    }
    for (const Marker& mk : world.markers) {
      if (mk.member != m.name) continue;
      Decal d;
      d.pattern = marker_pattern(mk.dictionary, mk.id);
      d.centre = mk.xy;
      d.face_to_decal = Eigen::Rotation2Dd(-mk.yaw).toRotationMatrix();
      d.half_marker = mk.size / 2;
      d.cell = mk.size / d.pattern.side;
      d.half_decal = d.half_marker + d.cell;
      ms.decals.push_back(std::move(d));
    }
    members.push_back(std::move(ms));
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
    const double tone = 0.6 * value_noise(xy, 0.012, ms.texture_seed) + 0.4 * value_noise(xy, 0.003, ms.texture_seed + 1);
    defect = !ms.corrosion.empty() && ms.corrosion.defect_at(xy);
    if (defect)
      albedo = Eigen::Vector3d(150, 72, 30) * (0.65 + 0.7 * tone);  // rust: red-brown, strongly mottled
    else
      albedo = Eigen::Vector3d(118, 124, 130) * (0.9 + 0.2 * tone);  // grey paint, faintly mottled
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

  const Eigen::Matrix3d R = T_world_camera.linear();
  const Eigen::Vector3d origin = T_world_camera.translation();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::uint64_t frame_seed = mix(seed);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(32) int valid[kPacket];
  alignas(32) RTCRayHit8 packet;

  for (int v = 0; v < H; ++v) {
    for (int u0 = 0; u0 < W; u0 += kPacket) {
      for (int j = 0; j < kPacket; ++j) {
        const int u = u0 + j;
        valid[j] = u < W ? -1 : 0;
        const Eigen::Vector3d d = R * K.ray(std::min(u, W - 1), v);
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
        Eigen::Vector3f& point = out.cloud.points[idx];
        const unsigned geom = packet.hit.geomID[j];
        if (geom == RTC_INVALID_GEOMETRY_ID) {
          point.setConstant(nan);
          px[0] = 25, px[1] = 28, px[2] = 32;  // background
          continue;
        }
        const MemberScene& ms = im.members[geom];
        const Face face = ms.faces[packet.hit.primID[j]];
        const Eigen::Vector3d ray_cam = K.ray(u, v);
        const Eigen::Vector3d d = R * ray_cam;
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
          if (face == Face::top) im.top_face_albedo(ms, (o_m + depth * d_m).head<2>(), albedo, defect);
        }
        out.label[idx] = static_cast<std::uint16_t>((geom + 1) | (defect ? kDefectBit : 0));

        const std::uint64_t h1 = mix(frame_seed ^ (idx * 0xD1B54A32D192ED03ull));
        const std::uint64_t h2 = mix(h1);
        const std::uint64_t h3 = mix(h2);
        const double shade = 0.3 + 0.7 * std::abs(normal.dot(d.normalized()));
        const double grain = (unit(h3) - 0.5) * 6.0;  // +-3 levels of sensor noise
        px[0] = to_byte(albedo.x() * shade + grain);
        px[1] = to_byte(albedo.y() * shade + grain);
        px[2] = to_byte(albedo.z() * shade + grain);

        const bool in_range = depth >= im.model.min_range && depth <= im.model.max_range;
        const bool dropped = im.model.dropout > 0 && unit(h2) < im.model.dropout;
        if (!in_range || dropped) {
          point.setConstant(nan);
          continue;
        }
        if (im.model.noise.enabled) {
          // Box-Muller: one standard normal from two uniforms.
          const double a = std::max(unit(h1), 1e-300);
          const double gauss = std::sqrt(-2.0 * std::log(a)) * std::cos(6.283185307179586 * unit(h3 ^ 0x5DEECE66Dull));
          depth += im.model.noise.sigma(depth) * gauss;
        }
        point = (depth * ray_cam).cast<float>();
      }
    }
  }
}

}  // namespace ara::world
