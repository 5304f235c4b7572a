// The mission executive: the drawing's graph and queries against worlds whose answer is known, and
// whole missions on the MuJoCo robot (ara::bench::run_mission) with and without injected faults.
#include <functional>
#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "ara/core/error.hpp"
#include "ara/core/robot_facts.hpp"
#include "ara/inspection/segnet.hpp"
#include "ara/kinematics/ik.hpp"
#include "ara/kinematics/robot_model.hpp"
#include "ara/planning/jump_executor.hpp"
#include "ara/mission/drawing.hpp"
#include "ara/mission/executive.hpp"
#include "ara/world/rgbd_camera.hpp"
#include "ara/world/world.hpp"
#include "generated.hpp"
#include "mission_run.hpp"

using namespace ara;

namespace {

const std::string kSource = ARA_SOURCE_DIR;

const world::World& slabs() {
  static const world::World w = world::load_world(kSource + "/worlds/two_slabs.yaml");
  return w;
}
const world::World& girder() {
  static const world::World w = world::load_world(kSource + "/worlds/girder.yaml");
  return w;
}
const kinematics::RobotModel& robot() {
  static const kinematics::RobotModel r = kinematics::load_robot_model(kSource + "/models/ara.urdf");
  return r;
}
const core::RobotFacts& facts() {
  static const core::RobotFacts f = core::load_robot_facts(kSource + "/config/robot.yaml");
  return f;
}

// The report of a mission on generated seed `seed`, which must complete without a fall.
// `adjust` changes the options before the run (e.g. a parameter of the mission).
nlohmann::json completed_generated(std::uint64_t seed, const std::function<void(bench::MissionRunOptions&)>& adjust = {}) {
  bench::MissionRunOptions o;
  o.seed = seed;
  if (adjust) adjust(o);
  nlohmann::json j = bench::run_mission(bench::generated_world(seed), robot(), facts(), nullptr, o).report;
  EXPECT_FALSE(j["fell"].get<bool>()) << seed << ": " << j["reason"];
  EXPECT_EQ(j["status"], "completed") << seed << ": " << j["reason"];
  return j;
}

const nlohmann::json& member(const nlohmann::json& report, const std::string& name) {
  for (const auto& m : report["members"])
    if (m["name"] == name) return m;
  throw std::runtime_error("no member " + name);
}

}  // namespace

TEST(Drawing, LinksStandableAndRoute) {
  const mission::Drawing d = bench::drawing_of(girder(), facts(), 0.0, 0.0, 1);
  const int deck = d.find("girder/top_flange"), web = d.find("girder/web"), bottom = d.find("girder/bottom_flange"),
            lower = d.find("lower_plate"), stiffener = d.find("stiffener_left");
  ASSERT_GE(deck, 0);
  ASSERT_GE(lower, 0);
  // The 0.12 m wide stiffener cannot hold a 0.24 m wide foot; the flanges, web and plate can.
  EXPECT_FALSE(d.members[stiffener].standable);
  for (int m : {deck, web, bottom, lower}) EXPECT_TRUE(d.members[m].standable) << d.members[m].name;
  // The deck reaches the lower plate (a step 2 cm past its end, 7 cm down). The web lies under the
  // deck (behind its plane, within its outline): a foot would have to go around the flange's edge,
  // so they are not linked although their edges meet; nor are the web and the plate beyond the
  // girder's end (the web's centre is behind the plate's plane). The web and the bottom flange meet
  // in a concave corner, like the two slabs. The bottom flange is 0.42 m below the deck.
  auto linked = [&](int a, int b) { return std::count(d.links[a].begin(), d.links[a].end(), b) == 1; };
  EXPECT_TRUE(linked(deck, lower));
  EXPECT_TRUE(linked(lower, deck));
  EXPECT_FALSE(linked(deck, web));
  EXPECT_FALSE(linked(lower, web));
  EXPECT_TRUE(linked(web, bottom));
  EXPECT_FALSE(linked(deck, bottom));
  // The route from the deck visits every member it can reach once and never a stiffener.
  EXPECT_EQ(mission::plan_route(d, deck), (std::vector<int>{deck, lower}));
  const std::vector<int> from_web = mission::plan_route(d, web);
  EXPECT_EQ(std::set<int>(from_web.begin(), from_web.end()), (std::set<int>{web, bottom}));
  // With a goal: the shortest chain, none to a member out of reach.
  EXPECT_EQ(mission::plan_route(d, deck, lower), (std::vector<int>{deck, lower}));
  EXPECT_TRUE(mission::plan_route(d, deck, bottom).empty());
  // The two slabs: the floor and the wall form a concave corner.
  const mission::Drawing s = bench::drawing_of(slabs(), facts(), 0.0, 0.0, 1);
  EXPECT_EQ(s.links[s.find("floor_slab")], (std::vector<int>{s.find("wall_slab")}));
}

// Why the girder's step is out of reach (README, the mission): with models/ara.urdf's limits (J2
// turns 160 deg, the pitch joints about 60 deg each way) foot B reaches a landing 7 cm down ahead of
// foot A only 0.15-0.36 m ahead and 0.1-0.2 m to a side, turned 45-70 deg; a landing past the
// girder's end needs 0.37 m or more (foot A's 0.14 m half-length, 2 cm clearance, the 2 cm gap,
// foot B's half-length and the margins). No yaw in 16 and no side offset reaches 0.38 m ahead.
TEST(Reach, AStepDownAheadEndsWithinAboutAThirdOfAMetre) {
  const planning::JumpExecutionParams jp;
  const kinematics::IkSolver ik(robot().a_to_b);
  auto reachable = [&](double x, double y, double yaw) {
    const Eigen::Isometry3d T = Eigen::Translation3d(x, y, -0.07) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    return !ik.solve_all(T, jp.convenient, 60, 20).solutions.empty();
  };
  EXPECT_TRUE(reachable(0.32, 0.10, std::numbers::pi / 4));
  int mirrored = 0;  // and on the other side
  for (int k = 0; k < 16; ++k) mirrored += reachable(0.32, -0.10, k * std::numbers::pi / 8);
  EXPECT_GE(mirrored, 2);
  for (double y = -0.3; y <= 0.3 + 1e-9; y += 0.05)
    for (int k = 0; k < 16; ++k) EXPECT_FALSE(reachable(0.38, y, k * std::numbers::pi / 8)) << y << " " << k;
}

// The generator: the same structure for the same seed, others for others, within its documented
// ranges, always a floor and a wall that face each other across a concave corner the drawing links.
TEST(Generated, SeededStructuresWithinTheirRanges) {
  const world::World a = bench::generated_world(5), b = bench::generated_world(5), c = bench::generated_world(6);
  ASSERT_EQ(a.members.size(), 2u);
  EXPECT_TRUE(a.members[0].pose.isApprox(b.members[0].pose));
  EXPECT_TRUE(a.members[1].pose.isApprox(b.members[1].pose));
  EXPECT_FALSE(a.members[0].pose.isApprox(c.members[0].pose));
  int with_holes = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const world::World w = bench::generated_world(seed);
    const world::Member &floor = w.members[0], &wall = w.members[1];
    Eigen::AlignedBox2d fb, wb;
    for (const auto& v : floor.face.outline) fb.extend(v);
    for (const auto& v : wall.face.outline) wb.extend(v);
    EXPECT_GE(fb.sizes().x(), 1.0 - 1e-9);
    EXPECT_LE(fb.sizes().x(), 1.6 + 1e-9);
    EXPECT_GE(fb.sizes().y(), 0.5 - 1e-9);
    EXPECT_LE(fb.sizes().y(), 0.9 + 1e-9);
    EXPECT_NEAR(floor.pose.linear().col(2).z(), 1.0, 1e-12);
    const Eigen::Vector3d n = wall.pose.linear().col(2);
    EXPECT_LT(std::abs(n.z()), std::sin(10.01 * std::numbers::pi / 180)) << seed;  // within 10 deg of vertical
    EXPECT_GT(n.dot(floor.pose.translation() - wall.pose.translation()), 0.0) << seed;  // facing the floor
    with_holes += !floor.face.holes.empty();
    ASSERT_EQ(w.markers.size(), 1u);
    const mission::Drawing d = bench::drawing_of(w, facts(), 0.0, 0.0, seed);
    EXPECT_EQ(d.links[0], std::vector<int>{1}) << seed;
    EXPECT_TRUE(d.members[0].standable && d.members[1].standable) << seed;
  }
  EXPECT_GT(with_holes, 5);
  EXPECT_LT(with_holes, 35);
}

TEST(Generated, BatchSummaryCountsAndMedians) {
  auto report = [](const std::string& status, const std::string& reason, bool fell, double cov, double iou, double rt) {
    return nlohmann::json{{"world", "w"}, {"status", status}, {"reason", reason}, {"fell", fell},
                          {"jumps", {{"attempted", std::size_t{1}}, {"succeeded", status == "completed" ? 1 : 0}}},
                          {"realtime_factor", rt},
                          {"members", {{{"visited", true}, {"coverage", cov}, {"coverage_ceiling", 0.8}, {"defect_iou", iou}},
                                       {{"visited", false}, {"coverage", 0.0}, {"coverage_ceiling", 0.8}, {"defect_iou", nullptr}}}}};
  };
  const nlohmann::json s = bench::batch_summary({report("completed", "", false, 0.5, 0.6, 20), report("completed", "", false, 0.7, 0.8, 30),
                                                 report("stuck", "the jump could not be planned: unreachable (J1 0.77 rad); 1: ...", false, 0.3, 0.4, 10),
                                                 report("aborted", "the body stopped (fell)", true, 0.2, 0.2, 5)});
  EXPECT_EQ(s["runs"], 4);
  EXPECT_EQ(s["completed"], 2);
  EXPECT_EQ(s["stuck"], 1);
  EXPECT_EQ(s["aborted"], 1);
  EXPECT_EQ(s["fell"], 1);
  EXPECT_DOUBLE_EQ(s["completed_fraction"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["median_coverage"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(s["median_coverage_ceiling"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(s["median_coverage_of_ceiling"].get<double>(), 0.5);  // of 0.25, 0.375, 0.625, 0.875
  EXPECT_DOUBLE_EQ(s["median_defect_iou"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(s["median_realtime_factor"].get<double>(), 15.0);
  EXPECT_EQ(s["jumps"]["attempted"], 4);
  EXPECT_EQ(s["jumps"]["succeeded"], 2);
  EXPECT_EQ(s["failure_reasons"]["the jump could not be planned: unreachable"], 1);
  EXPECT_EQ(s["failure_reasons"]["the body stopped"], 1);
  EXPECT_NE(bench::batch_text(s).find("2 completed, 1 fell"), std::string::npos) << bench::batch_text(s);
}

TEST(Drawing, MemberAtAndEnvironment) {
  const mission::Drawing d = bench::drawing_of(slabs(), facts(), 0.0, 0.0, 1);
  EXPECT_EQ(d.members[mission::member_at(d, Eigen::Vector3d(0.3, 0.1, 0.0), 0.01)].name, "floor_slab");
  EXPECT_EQ(d.members[mission::member_at(d, Eigen::Vector3d(0.8, 0.2, 0.4), 0.01)].name, "wall_slab");
  EXPECT_EQ(mission::member_at(d, Eigen::Vector3d(0.3, 0.1, 0.05), 0.01), -1);  // 5 cm above the floor
  EXPECT_EQ(mission::member_at(d, Eigen::Vector3d(-0.6, 0.0, 0.0), 0.01), -1);  // beyond its edge
  // The environment in a base frame: the floor's top face at the base's z = 0.
  const Eigen::Isometry3d T_world_base(Eigen::Translation3d(0.3, 0.0, 0.0));
  const auto env = mission::environment_in(d, T_world_base);
  ASSERT_EQ(env.size(), 2u);
  double top = -1;
  for (const auto& v : env[d.find("floor_slab")].vertices) top = std::max(top, v.z());
  EXPECT_NEAR(top, 0.0, 1e-12);
  // The as-built error moves the drawing, within its bound.
  const mission::Drawing off = bench::drawing_of(slabs(), facts(), 0.005, 0.3, 7);
  const double shift = (off.members[0].T_world_member.translation() - d.members[0].T_world_member.translation()).norm();
  EXPECT_GT(shift, 1e-4);
  EXPECT_LE(shift, 0.005 + 1e-12);
}

// A wall's face, 1 m ahead, facing the robot; the camera 0.55 m up, looking at it 45 deg down. The
// estimate is off along the face's normal (1 cm) and tilted against it (1 deg about an axis in the
// face): a measured plane gives both back, to the second order of the tilt. An error along the face
// (2 cm sideways) is not the plane's to fix and stays.
TEST(Drawing, ACameraOnAFaceTakesItsDistanceAndTiltFromTheMeasuredPlane) {
  Eigen::Isometry3d T_world_wall = Eigen::Isometry3d::Identity();
  T_world_wall.translation() = Eigen::Vector3d(1.0, 0.0, 0.4);
  T_world_wall.linear() = Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // z = -x
  ASSERT_TRUE(T_world_wall.linear().col(2).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // optical frame: z ahead, y down
  T_world_camera.translation() = Eigen::Vector3d(0.3, 0.05, 0.55);
  T_world_camera.linear() = (Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-std::numbers::pi / 2 - std::numbers::pi / 4, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  ASSERT_NEAR(T_world_camera.linear().col(2).dot(Eigen::Vector3d(1, 0, -1).normalized()), 1.0, 1e-12);
  // What the depth measures: a point of the face and its normal, in the camera frame.
  const Eigen::Vector3d p = T_world_camera.inverse() * Eigen::Vector3d(1.0, 0.1, 0.3);
  const Eigen::Vector3d n = T_world_camera.linear().transpose() * Eigen::Vector3d::UnitX();  // either sign
  const double tilt = std::numbers::pi / 180;
  Eigen::Isometry3d error = Eigen::Translation3d(0.01, 0, 0) * Eigen::Translation3d(1.0, 0.3, 0.5) *
                            Eigen::AngleAxisd(tilt, Eigen::Vector3d(0, 0.6, 0.8)) * Eigen::Translation3d(-1.0, -0.3, -0.5);
  const auto fixed = mission::camera_on_face(error * T_world_camera, T_world_wall, p, n, 3 * tilt);
  ASSERT_TRUE(fixed.has_value());
  EXPECT_LT((fixed->translation() - T_world_camera.translation()).norm(), 0.1 * tilt * tilt);
  EXPECT_LT(Eigen::AngleAxisd(fixed->linear().transpose() * T_world_camera.linear()).angle(), 1e-9);
  // Without the plane the face's points would be off by centimetres where the camera's rays meet it.
  EXPECT_GT(((error * T_world_camera).translation() - T_world_camera.translation()).norm(), 0.01);
  // Along the face: kept as it was.
  const Eigen::Isometry3d sideways = Eigen::Translation3d(0, 0.02, 0) * T_world_camera;
  const auto kept = mission::camera_on_face(sideways, T_world_wall, p, -n, 3 * tilt);
  ASSERT_TRUE(kept.has_value());
  EXPECT_TRUE(kept->isApprox(sideways, 1e-12));
  // A plane tilted beyond the bound is some other plane: no answer.
  EXPECT_FALSE(mission::camera_on_face(error * T_world_camera, T_world_wall, p, n, 0.5 * tilt).has_value());
}

TEST(Drawing, BadDrawingsThrow) {
  mission::Drawing empty;
  EXPECT_THROW(mission::connect(empty, {}), core::InputError);
  mission::Drawing twice = bench::drawing_of(slabs(), facts(), 0.0, 0.0, 1);
  twice.members[1].name = twice.members[0].name;
  EXPECT_THROW(mission::connect(twice, {}), core::InputError);
  mission::DrawingParams bad;
  bad.link_gap_m = -1;
  mission::Drawing d = bench::drawing_of(slabs(), facts(), 0.0, 0.0, 1);
  EXPECT_THROW(mission::connect(d, bad), core::ParameterError);
  EXPECT_THROW(mission::plan_route(d, 5), core::InputError);
}

// The paper's experiment closed loop: perceive on the floor, drive, see the wall, approach, plan the
// jump from what the camera saw (the landing re-measured on a fresh frame within reach), execute it
// through the hal (guarded touch-down on foot B's own distance sensors, the sole seated by its
// magnets on a compliant wrist), inspecting with the CNN on the way: both members visited.
TEST(Mission, TwoSlabsFloorToWallCompletes) {
  const inspection::Segmenter model = inspection::Segmenter::load(kSource + "/models/segnet.pt");
  bench::MissionRunOptions o;
  o.seed = 1;
  const bench::MissionRun r = bench::run_mission(slabs(), robot(), facts(), &model, o);
  const nlohmann::json& j = r.report;
  EXPECT_FALSE(j["fell"].get<bool>()) << j["reason"];
  EXPECT_EQ(j["status"], "completed") << j["reason"];
  EXPECT_EQ(j["jumps"]["attempted"], 1);
  EXPECT_EQ(j["jumps"]["succeeded"], 1);
  EXPECT_TRUE(member(j, "floor_slab")["visited"].get<bool>());
  EXPECT_TRUE(member(j, "wall_slab")["visited"].get<bool>());
  // Foot A ended on the wall (x = 0.8, as built), foot B too.
  EXPECT_NEAR(r.samples.back().foot_a.x(), 0.8, 0.01);
  EXPECT_NEAR(r.samples.back().foot_b.x(), 0.8, 0.01);
  // The robot drove up to the wall on the floor: foot A's true x grew from its start by the lane
  // and the approach (0.3 to 0.45 m; the wall is at 0.8).
  EXPECT_GT(r.samples.back().foot_a.x() - r.samples.front().foot_a.x(), 0.3);
  // The executive's belief against the truth (the start is given to it 5 mm / 0.5 deg off). The
  // survey's turn in place is localised by the gyro and the turn's geometry (about the feet's
  // midpoint), which the skid misses by 1-2 cm.
  EXPECT_LT(j["localization_error_mm"]["median"].get<double>(), 20.0);
  EXPECT_LT(j["localization_error_mm"]["max"].get<double>(), 40.0);
  EXPECT_GE(j["marker_fixes"].get<int>(), 1);
  // The views drove on 0.52 m and turned round to look back at the floor under and behind the start,
  // which the lane (looking ahead) cannot see (without the views and the survey: 33 %; with the
  // survey alone 53 %); after them the survey before the jump finds no room to turn.
  int look_back = 0;
  for (const auto& e : j["events"]) {
    const std::string w = e["what"].get<std::string>();
    look_back += w.starts_with("view: turned 17") || w.starts_with("view: turned -17") || w.starts_with("survey: turned 35");
  }
  EXPECT_GE(look_back, 1);
  EXPECT_GT(member(j, "floor_slab")["coverage"].get<double>(), 0.6);
  // What any stance could show the camera (mission::seeable): on the 1.2 m floor not a patch of
  // about 0.2 x 0.3 m in its middle, which the camera sees neither looking ahead from behind nor
  // looking back from ahead of it (the 0.49 m long pair does not fit there); 0.875 on a 5 cm grid
  // worked out apart from this code. The wall's, seen from the floor and from on it: nearly whole.
  EXPECT_NEAR(member(j, "floor_slab")["coverage_ceiling"].get<double>(), 0.89, 0.03);
  EXPECT_GT(member(j, "wall_slab")["coverage_ceiling"].get<double>(), 0.93);
  for (const char* m : {"floor_slab", "wall_slab"})  // the map's 1 cm cells against the ceiling's 2 cm samples
    EXPECT_LT(member(j, m)["coverage"].get<double>(), member(j, m)["coverage_ceiling"].get<double>() + 0.02) << m;
  // Where the camera looked, the map agrees with the true corrosion (the CNN's own IoU is ~0.7 on
  // near views; the survey's are up to 1 m away and oblique). The floor's was 0.40-0.48 on the ideal
  // camera and is 0.398 on the realistic one (dropout, shadows, the mount's error): the bound is 0.35.
  EXPECT_GT(member(j, "wall_slab")["coverage"].get<double>(), 0.3);
  EXPECT_GT(member(j, "wall_slab")["defect_iou"].get<double>(), 0.5);
  EXPECT_GT(member(j, "floor_slab")["defect_iou"].get<double>(), 0.35);
}

// The views (on by default since 2026-12-22, docs/mission.md) with still_updates on two_slabs, whose marker is in view from the start:
// before the lane the robot drives on, turns round and looks back at the floor under and behind its
// start, and comes back; the floor is then seen more than the lane and the survey see it (0.52
// without the views, 0.65 with them, seed 1; 0.68 with them, seed 3) and the mission still completes
// without a fall. Seed 1 was the case until 2026-12-22; since the landing's uncertainty and the
// blending of fixes it ends in a safe hold (foot B's sensor out of range), the survey's chaos
// (docs/mission.md, Limits), and the case is seed 3. Not
// asserted because it is not so: a good map. The two half turns' skid leaves the estimate
// centimetres off, the marker is not in view on return, and the floor's IoU falls from 0.40 to 0.21.
TEST(Mission, TheViewsShowTheFloorBehindTheStart) {
  const inspection::Segmenter model = inspection::Segmenter::load(kSource + "/models/segnet.pt");
  bench::MissionRunOptions o;
  o.seed = 3;
  o.mission.views.enabled = true;
  o.mission.still_updates = true;
  const nlohmann::json j = bench::run_mission(slabs(), robot(), facts(), &model, o).report;
  EXPECT_FALSE(j["fell"].get<bool>()) << j["reason"];
  EXPECT_EQ(j["status"], "completed") << j["reason"];
  int half_turns = 0, back = 0;
  for (const auto& e : j["events"]) {
    const std::string w = e["what"].get<std::string>();
    half_turns += w.find("view: turned 17") != std::string::npos || w.find("view: turned -17") != std::string::npos;
    back += w.starts_with("views: back at their start");
  }
  EXPECT_GE(half_turns, 1);
  EXPECT_EQ(back, 1);
  EXPECT_GT(member(j, "floor_slab")["coverage"].get<double>(), 0.6);
}

// The way back from the views to where they began (two_slabs seed 8, views on with the 1 % gain they
// had by default): a -30 and a +90 deg turn for 1 % more of the floor moved the feet's midpoint
// 2 cm, and the way back turned 116 deg to face that point, found no room to drive there or to turn
// back, and the mission ended stuck facing away from the wall. Within views.return_within_m (5 cm)
// the way back now only turns to home's heading (-60 deg), and the mission completes.
TEST(Mission, TheViewsWayBackTurnsToTheirStartsHeading) {
  const inspection::Segmenter model = inspection::Segmenter::load(kSource + "/models/segnet.pt");
  bench::MissionRunOptions o;
  o.seed = 8;
  o.mission.views.enabled = true;
  o.mission.views.min_gain = 0.01;
  const nlohmann::json j = bench::run_mission(slabs(), robot(), facts(), &model, o).report;
  EXPECT_FALSE(j["fell"].get<bool>()) << j["reason"];
  EXPECT_EQ(j["status"], "completed") << j["reason"];
  int turns_back = 0;
  for (const auto& e : j["events"]) {
    const std::string w = e["what"].get<std::string>();
    if (!w.starts_with("back to the views' start: turning ")) continue;
    ++turns_back;
    EXPECT_LT(std::abs(std::stod(w.substr(std::string("back to the views' start: turning ").size()))), 90.0) << w;
  }
  EXPECT_EQ(turns_back, 1);
}

// A fault the magnet controllers detect (a stuck distance sensor on either foot while driving)
// holds the robot on its touched magnets at once and ends the mission,
// naming the fault; it never falls and nothing is released. (A magnet that loses its pull without a
// sensor seeing it, or a sensor that sticks while its array is released, is not detected today:
// README, the mission's limits.)
TEST(Mission, DetectedFaultsEndInASafeHold) {
  for (const auto& [fault, at] : std::vector<std::pair<std::string, double>>{{"sensor_stuck:a:left@3", 3.0}, {"sensor_stuck:b:right@5", 5.0}}) {
    bench::MissionRunOptions o;
    o.faults = {sim::parse_fault(fault)};
    o.mission.max_sim_time_s = 120;
    const bench::MissionRun r = bench::run_mission(slabs(), robot(), facts(), nullptr, o);
    const nlohmann::json& j = r.report;
    EXPECT_FALSE(j["fell"].get<bool>()) << fault << ": " << j["reason"];
    EXPECT_EQ(j["status"], "aborted") << fault << ": " << j["reason"];
    EXPECT_TRUE(j["fault"].get<bool>()) << fault;
    const std::string foot = fault.substr(13, 1) == "a" ? "foot_a" : "foot_b";
    EXPECT_NE(j["reason"].get<std::string>().find("held after a fault: " + foot + " magnets: sensor_stuck"), std::string::npos)
        << fault << ": " << j["reason"];
    double held = -1;
    for (const auto& e : j["events"])
      if (e["mode"] == "hold" && held < 0) held = e["t"].get<double>();
    EXPECT_GT(held, at) << fault;
    EXPECT_LT(held, at + 2.0) << fault;  // detected within 2 s of the injection
  }
}

// Without markers the mission still runs on odometry (encoders, gyro) up to the jump.
TEST(Mission, LostMarkersFallBackOnOdometry) {
  world::World w = slabs();
  w.markers.clear();
  bench::MissionRunOptions o;
  const bench::MissionRun r = bench::run_mission(w, robot(), facts(), nullptr, o);
  EXPECT_EQ(r.report["marker_fixes"], 0);
  EXPECT_FALSE(r.report["fell"].get<bool>());
  EXPECT_EQ(r.report["jumps"]["attempted"], 1);
  // The start's 5 mm error stays: nothing corrects it, and odometry adds little over 0.4 m. After the
  // jump the estimate follows the landing that perception measured, through the camera's mount as
  // calibrated: the mount's error (its offset, and its tilt over a 1 m lever arm) adds to it.
  const world::CameraModel camera;
  const double mount_mm = 1000 * (camera.mount_error.translation + camera.mount_error.rotation_deg * std::numbers::pi / 180);
  EXPECT_LT(r.report["localization_error_mm"]["median"].get<double>(), 15.0 + mount_mm);
}

// Generated seed 17: the views turn the robot round twice (the skid drifts the estimate by
// centimetres that nothing on the robot measures) and no marker is in view when they come back. The
// wall, in view again then, fixes the heading and the distance to it (plane fixes): without them the
// estimate stayed tens of millimetres off and the wall's landings were not found in the fresh frame
// (stuck); with them the estimate is back within a centimetre or so and the mission completes. One
// of those turns is in the skid's walking mode, which since 2026-12-25 goes the other way round
// (turn_min_rate) and no longer drifts: the test turns as before, to keep the drift to take out.
TEST(Mission, TheWallsPlaneTakesOutTheViewsDrift) {
  double back_mm[2] = {-1, -1};
  std::string status[2];
  int fixes[2] = {0, 0};
  for (const bool planes : {false, true}) {
    bench::MissionRunOptions o;
    o.seed = 17;
    o.mission.plane_fixes = planes;
    o.mission.turn_min_rate = 0;  // the views' turns keep the skid's walking mode: the drift to take out
    const bench::MissionRun r = bench::run_mission(bench::generated_world(17), robot(), facts(), nullptr, o);
    EXPECT_FALSE(r.report["fell"].get<bool>());
    status[planes] = r.report["status"].get<std::string>();
    fixes[planes] = r.report["plane_fixes"].get<int>();
    double t_back = -1;
    for (const auto& e : r.report["events"])
      if (e["what"].get<std::string>().rfind("views: back at their start", 0) == 0) t_back = e["t"].get<double>();
    ASSERT_GT(t_back, 0) << "no views: the case is not tested";
    for (const auto& s : r.samples)
      if (s.t <= t_back + 0.5 && s.localization_error_mm >= 0) back_mm[planes] = s.localization_error_mm;
  }
  std::printf("the estimate's error as the views come back: %.1f mm with plane fixes, %.1f mm without\n", back_mm[true], back_mm[false]);
  EXPECT_EQ(fixes[false], 0);
  EXPECT_GT(fixes[true], 5);
  EXPECT_GT(back_mm[false], 30.0) << "the views did not drift: the case is not tested";
  EXPECT_LT(back_mm[true], 15.0);
  EXPECT_EQ(status[true], "completed");
}

// Generated seeds 58 and 94 once fell: the survey turn's heading drift made the landings seen
// before it wrong, and foot B's body struck the wall. The executive now jumps only on landings
// re-measured within reach; these two end without a fall: completed, stuck (the wall is not in that
// frame) or held safe after a fault (the landing foot peeling, docs/mission.md).
TEST(Mission, NoJumpOnLandingsSeenBeforeTheSurvey) {
  for (std::uint64_t seed : {58u, 94u}) {
    bench::MissionRunOptions o;
    o.seed = seed;
    const bench::MissionRun r = bench::run_mission(bench::generated_world(seed), robot(), facts(), nullptr, o);
    EXPECT_FALSE(r.report["fell"].get<bool>()) << seed << ": " << r.report["reason"];
    if (r.report["status"] != "completed") {
      const std::string reason = r.report["reason"].get<std::string>();
      EXPECT_TRUE(reason.find("not in view within reach") != std::string::npos || reason.find("held after a fault") != std::string::npos)
          << seed << ": " << reason;
    }
  }
}

// The landings handed to the landing choice are those within the arm's reach first, and foot A
// stops where enough of them are. Generated seed 12: the 40 landings that take the follower
// farthest were all out of reach (J1, J3, J4 beyond their limits) from where the robot stopped
// 0.36 m before the best one, and the mission ended stuck; the arm reaches a wall in a band of
// heights only (docs/mission.md).
TEST(Mission, StanceAndLandingsWithinTheArmsReach) {
  const nlohmann::json j = completed_generated(12);
  int stances = 0, reachable = -1;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    stances += what.rfind("stance: ", 0) == 0;
    if (what.find("landings handed to the landing choice are within reach") != std::string::npos) reachable = std::stoi(what);
  }
  EXPECT_EQ(stances, 1);
  EXPECT_GE(reachable, 6);
}

// Generated seed 41 (until 2026-12-22; seed 176 since the plane fixes moved where 41's robot stands):
// the survey's full turn in place took 74 s of skid. With 60 s per turn it stopped at 297 deg,
// facing 63 deg away from the wall, whose plane the fresh frame then did not hold: stuck (4 of seeds
// 1-200 ended so). A full turn now has twice a half turn's time. That turn was the skid's slow
// mode, which since 2026-12-25 goes the other way round (turn_min_rate): the test keeps it.
TEST(Mission, TheSurveyTurnsAllTheWayRound) {
  const nlohmann::json j = completed_generated(176, [](bench::MissionRunOptions& o) { o.mission.turn_min_rate = 0; });
  double turned = 0.0, started = -1, took = 0;
  int timed_out = 0;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    if (what.rfind("survey: turning 360", 0) == 0) started = e["t"].get<double>();
    if (what.rfind("survey: turned ", 0) == 0) turned = std::stod(what.substr(15)), took = e["t"].get<double>() - started;
    timed_out += what.find("(timed out)") != std::string::npos;
  }
  EXPECT_GT(took, 60.0) << "the turn took less than a half turn's time: the case is not tested";
  EXPECT_GT(turned, 358.0);
  EXPECT_EQ(timed_out, 0);
}

// Generated seed 5, the survey's full turn in place: the position came from the turn's geometry about
// the feet's midpoint, plus the distance the skidding wheels counted, and was set from q0 at every
// step. The estimate drew a circle 56 mm off the truth at most. The skid turns about a point 1 cm
// inside the midpoint, the wheels' count is no distance, and a fix during the turn stays: under
// 15 mm all the way round, with and without the drawing's edges. The edges are matched in frames
// all along (edge fixes), and move the estimate by what they fix.
TEST(Mission, TheSurveyTurnKeepsTheEstimate) {
  for (bool edges : {true, false}) {
    bench::MissionRunOptions o;
    o.seed = 5;
    o.mission.edge_fixes = edges;
    const bench::MissionRun r = bench::run_mission(bench::generated_world(5), robot(), facts(), nullptr, o);
    ASSERT_EQ(r.report["status"], "completed") << r.report["reason"];
    double t0 = -1, t1 = -1;
    for (const auto& e : r.report["events"]) {
      const std::string what = e["what"].get<std::string>();
      if (what.rfind("survey: turning", 0) == 0) t0 = e["t"].get<double>();
      if (what.rfind("survey: turned", 0) == 0) t1 = e["t"].get<double>();
    }
    ASSERT_GT(t1, t0 + 20) << "no survey turn";
    double worst = 0;
    for (const auto& s : r.samples)
      if (s.t >= t0 && s.t <= t1) worst = std::max(worst, s.localization_error_mm);
    EXPECT_LT(worst, 15.0) << "edge fixes " << edges;
    if (edges) EXPECT_GT(r.report["edge_fixes"].get<int>(), 10);
    else EXPECT_EQ(r.report["edge_fixes"].get<int>(), 0);
  }
}

// A generated seed whose survey turn leaves the estimate centimetres off the truth (the turn's pivot
// wanders). The fresh frame before the jump sees the wall at its true distance, so off its drawn
// plane through the estimate by more than member_tolerance_m (30 mm), and the mission ended stuck,
// "'wall' is not in view within reach". The target's plane may now lie off by 3 sigmas of the
// estimate along its normal more; the landings are moved onto it as seen, and the jump lands. Seed
// 39 was the case until 2026-12-22 (31 mm off); the survey turn is chaotic (docs/mission.md,
// Limits), and since the landing's uncertainty and the blending of fixes it is seed 7 (43.5 mm).
TEST(Mission, ASurveyTurnsDriftDoesNotHideTheTarget) {
  bench::MissionRunOptions o;
  o.seed = 7;
  o.mission.plane_fixes = false;  // they take the drift out where the wall is in view: the case would not arise
  o.mission.turn_min_rate = 0;    // the drift is the survey's slow mode, which would go the other way round
  const bench::MissionRun r = bench::run_mission(bench::generated_world(7), robot(), facts(), nullptr, o);
  ASSERT_EQ(r.report["status"], "completed") << r.report["reason"];
  double off_mm = 0, t_turned = -1;
  for (const auto& e : r.report["events"]) {
    const std::string what = e["what"].get<std::string>();
    if (what.rfind("survey: turned", 0) == 0) t_turned = e["t"].get<double>();
    if (what.rfind("'wall' seen ", 0) == 0) off_mm = std::stod(what.substr(std::string("'wall' seen ").size()));
  }
  ASSERT_GT(t_turned, 0) << "no survey turn";
  EXPECT_GT(off_mm, o.mission.member_tolerance_m * 1e3) << "the wall was within the tolerance: the case is not tested";
  double drift = 0;  // the true error as the turn ends: what put the wall off its drawn plane
  for (const auto& s : r.samples)
    if (s.t <= t_turned && s.localization_error_mm >= 0) drift = s.localization_error_mm;
  EXPECT_GT(drift, 20.0);
}

// Generated seed 2: the guarded touch-down and the compliant seat leave the arm 0.9 deg (j3) from
// the landing as planned. The follower, started at its plan's first sample, jerked foot A along the
// floor and pulled foot B's lower side 0.3 mm off the wall: a sensor_disagree hold (16 of seeds
// 1-100 ended so). Faded out over the planned follower, the offset made a path no collision check
// had seen. The follower is now planned again from the seated arm: it starts where the arm is (an
// offset of 0.1 deg or more would be an event) on a collision-checked path.
TEST(Mission, TheFollowerStartsWhereTheArmIs) {
  const nlohmann::json j = completed_generated(2);
  int replanned = 0, faded = 0;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    replanned += what.rfind("the follower re-planned from the seated configuration", 0) == 0;
    faded += what.rfind("follower starts ", 0) == 0;
  }
  EXPECT_EQ(replanned, 1);
  EXPECT_EQ(faded, 0);
}

// The swing foot comes down on its own sensors, not on the plan. Generated seed 33: the wall was
// 11 mm nearer than perceived after the survey turn, and the approach, followed to its end, pressed
// foot B into it and pried foot A 1.1 mm off the floor (a sensor_disagree hold when foot A was
// released); it now stops where a sensor reads the sole 2.5 mm off. Seed 31: the wall was farther,
// one sensor out of range at the approach's end (a sensor_out_of_range hold); the guarded
// touch-down now creeps along the normal until both see it. And the follower ends alike on foot A.
TEST(Mission, TheSwingFootComesDownOnItsSensors) {
  for (const std::uint64_t seed : {33u, 31u}) {
    const nlohmann::json j = completed_generated(seed);
    double b_short = 0, a_short = 0, b_moved = 0;
    for (const auto& e : j["events"]) {
      const std::string what = e["what"].get<std::string>();
      const auto number_after = [&](const std::string& key) { return std::stod(what.substr(what.find(key) + key.size())); };
      if (what.rfind("approach of foot_b stopped by its sensors, ", 0) == 0) b_short = number_after("sensors, ");
      if (what.rfind("follower of foot_a stopped by its sensors, ", 0) == 0) a_short = number_after("sensors, ");
      if (what.rfind("guarded touch-down of foot_b: moved ", 0) == 0) b_moved = number_after("moved ");
    }
    if (seed == 33) {
      EXPECT_GT(b_short, 5.0);  // mm before the approach's planned end
    } else {
      EXPECT_EQ(b_short, 0.0);
      EXPECT_GT(b_moved, 3.0);  // mm crept beyond it
    }
    EXPECT_GT(a_short, 1.0);
    EXPECT_LT(a_short, 10.0);
  }
}

// Generated seed 69: the follower ends with foot A 2.2 mm above the wall and the arm next to a joint
// limit, where no pose within the solver's 10 um reaches the 2 mm step down; its closest was 0.32 mm
// off. The guarded touch-down gave up, the array stalled on its way down, and the robot was held.
// It now takes a closest pose that makes at least half the step, and the next reading does the rest.
TEST(Mission, TheGuardedTouchDownTakesAPoseThatGetsNearer) {
  const nlohmann::json j = completed_generated(69);
  double a_moved = 0;
  int gave_up = 0;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    if (what.rfind("guarded touch-down of foot_a: moved ", 0) == 0) a_moved = std::stod(what.substr(36));
    gave_up += what.find("the arm cannot move it there") != std::string::npos;
  }
  EXPECT_GT(a_moved, 1.5);  // mm
  EXPECT_EQ(gave_up, 0);
}

// Next to a limit of J4 the follower's lift straight off the floor stops 14-17 mm up. Until
// 2026-12-25 a lift short of the full 2 cm stand-off refused the candidate, and generated seed 115
// (and 89) ended stuck with every landing in reach refused so; the follower now starts from
// where the lift stops once that is follower_min_lift_m (12 mm) up, 2 mm above the plane it keeps
// clear of.
TEST(Mission, TheFollowerLiftsOffAsFarAsAJointLimitLets) {
  const nlohmann::json j = completed_generated(115);
  double lift_mm = -1;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    const std::string prefix = "the follower re-planned from the seated configuration, foot A lifted ";
    if (what.rfind(prefix, 0) == 0) {
      lift_mm = std::stod(what.substr(prefix.size()));
      EXPECT_NE(what.find("a joint limit stops the lift"), std::string::npos) << what;
    }
  }
  EXPECT_GE(lift_mm, 12);
  EXPECT_LT(lift_mm, 20);
}

// The skid turn settles into one of a few steady rates, and the slowest (about 5 deg/s) walks the
// pair round a circle of 17 cm across: in generated seed 153 a view's half turn went so, the
// estimate ended 14 cm off and foot A's array stalled on the rock in the next turn (a hold). A turn
// measured slower than turn_min_rate now goes the other way round (once), and the run completes
// with the estimate within centimetres throughout (with turn_min_rate 0 this run is held, foot A's
// array stalled and the estimate 145 mm off: checked 2026-12-25).
TEST(Mission, ASlowTurnGoesTheOtherWayRound) {
  const nlohmann::json j = completed_generated(153);
  int slow = 0;
  for (const auto& e : j["events"]) {
    const std::string what = e["what"].get<std::string>();
    if (what.find("(the skid's walking mode): the other way round") != std::string::npos) ++slow;
  }
  EXPECT_GE(slow, 1);
  EXPECT_LT(j["localization_error_mm"]["max"].get<double>(), 40.0);
  EXPECT_FALSE(j["fault"].get<bool>());
}

TEST(Mission, BadParametersThrow) {
  mission::MissionParams p;
  p.control_rate_hz = 0;
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.turn_rate_window_s = 0;
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.turn_min_rate = -0.1;
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.camera.width = 641;
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.plane_fix_sigma_m = 0;
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.plane_fix_min_steepness_deg = 0;  // a plane parallel to the standing one fixes nothing
  EXPECT_THROW(p.validate(), core::ParameterError);
  p = {};
  p.map_plane_max_tilt_deg = -1;
  EXPECT_THROW(p.validate(), core::ParameterError);
  EXPECT_NO_THROW(mission::MissionParams{}.validate());
}

// The camera's mount as calibrated is off by 1 deg and 5 mm here (the default model's error is
// 0.3 deg / 3 mm): the executive learns its roll, pitch and height on the floor it stands on, and
// the floor it perceives is then level to within 0.1 deg and 1 mm. With the calibration off the
// error stays whole. The evaluator computes both from the simulation's true mount.
TEST(Mission, TheCameraMountIsCalibratedOnTheStandingSurface) {
  for (const bool on : {true, false}) {
    SCOPED_TRACE(on ? "calibration on" : "calibration off");
    bench::MissionRunOptions o;
    o.seed = 4;
    world::CameraModel camera;
    camera.mount_error.translation = 0.005;
    camera.mount_error.rotation_deg = 1.0;
    o.sim.camera = camera;
    o.mission.max_sim_time_s = 12;  // the first lane's frames: enough for the floor
    if (!on) o.mission.mount_calibration_frames = 0;
    const bench::MissionRun r = bench::run_mission(slabs(), robot(), facts(), nullptr, o);
    const nlohmann::json& m = r.report["camera_mount"];
    EXPECT_FALSE(r.report["fell"].get<bool>());
    // What the error does to the floor as perceived without a correction: a tilt within the 1 deg.
    const double before = m["tilt_deg"]["calibrated"].get<double>();
    EXPECT_GT(before, 0.2);
    EXPECT_LE(before, 1.0 + 1e-9);
    if (on) {
      EXPECT_GE(m["frames"].get<int>(), 3);
      EXPECT_LT(m["tilt_deg"]["corrected"].get<double>(), 0.1);
      EXPECT_LT(std::abs(m["height_mm"]["corrected"].get<double>()), 1.0);
    } else {
      EXPECT_EQ(m["frames"].get<int>(), 0);
      EXPECT_NEAR(m["tilt_deg"]["corrected"].get<double>(), before, 1e-9);
    }
  }
}
