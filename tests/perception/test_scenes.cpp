// The seeded ground-truth scene suite: decisions, unsafe landings, plane and centroid errors, for
// ours and the paper's method (the paper's are reported, ours must meet the bounds).
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "perception_eval.hpp"

using namespace ara;

TEST(Scenes, OursDecidesEverySceneRightAndNeverLandsOffSteel) {
  bench::EvalOptions o;
  o.seed = 1;
  o.robot_yaml = std::string(ARA_SOURCE_DIR) + "/config/robot.yaml";
  o.params = perception::SwitchingParams::load(std::string(ARA_SOURCE_DIR) + "/config/perception.yaml");
  const auto outcomes = bench::evaluate_scenes(o);
  ASSERT_GE(outcomes.size(), 40u);
  const nlohmann::json s = bench::summarise(outcomes);
  std::cout << "seed 1: " << s["ours"].dump() << "\npaper: " << s["paper"].dump() << std::endl;
  for (const auto& oc : outcomes) {
    EXPECT_TRUE(oc.ours.correct) << oc.name << ": expected " << oc.expected << ", got " << oc.ours.mode;
    EXPECT_FALSE(oc.ours.unsafe) << oc.name;
  }
  EXPECT_EQ(s["ours"]["unsafe_landings"].get<int>(), 0);
  EXPECT_LE(s["ours"]["normal_error_deg"]["max"].get<double>(), 1.0);
  EXPECT_LE(s["ours"]["centroid_error_mm"]["median"].get<double>(), 5.0);
  // The suite covers every family of scene, each with its expected decision (the paper's method is
  // measured on them, not judged: its score is printed above, whatever it is).
  std::map<std::string, int> families;
  for (const auto& oc : outcomes) ++families[oc.name.substr(0, oc.name.rfind('_'))];
  for (const char* f : {"continuing", "lower_plate", "wall", "narrow_flange", "l_shape", "bolt_holes", "tilted", "nothing", "clutter"})
    EXPECT_GE(families[f], 3) << f;
}
