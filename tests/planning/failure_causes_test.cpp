// Issue 10, item 2: failures say why. An arm pinned at its joint limits is joint_limit_reached
// (robot, joint, time) even where EE turns singular as a consequence; a singular EE names the
// robot and rows of its null direction; a runaway state is `diverged` with the terms that grew.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

#include "generator/singularity.hpp"
#include "planning/divergence.hpp"
#include "support/source_dir.hpp"

namespace tandem {
namespace {

using test::kSourceDir;

/// Paper case 1 with `from` replaced by `to` in its text.
SceneModel edited_case1(const std::string& from, const std::string& to) {
  std::ifstream in(kSourceDir + "/scenes/paper-case1.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return parse_scene(text, "edited-case1.yaml", kSourceDir + "/scenes");
}

TEST(FailureCauses, AnArmPinnedAtItsLimitsIsJointLimitReached) {
  // A random open-field goal (seed 7 of a uniform draw in x [-2, 5], y [-3, 3], phi [-pi, pi]):
  // the leader's three joints run into their upper limits by t = 1.37 s and EE turns singular
  // (cond 1.07e12); before item 2 this ended `singular` with nothing more.
  const SceneModel scene = edited_case1("goal: [4.0, 2.0, -pi/2]", "goal: [0.267, -2.095, 0.948]");
  const PlanResult r = plan(scene);
  EXPECT_EQ(r.status, PlanStatus::kJointLimitReached) << r.message;
  EXPECT_NE(r.message.find("of robot 'leader' pinned at its limit"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("EE turned singular"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("near t = "), std::string::npos) << r.message;
  EXPECT_NEAR(r.final_time_s, 1.37, 0.05);  // where the singularity was found
}

TEST(FailureCauses, ADivergenceWithAPinnedJointNamesTheJoint) {
  // The planner turns a runaway rate into joint_limit_reached when an arm joint is at
  // kPinnedJointUse (0.99) of its half range or more (the route scenes' leader: 99.13%,
  // docs/design.md); pinned_joint_description names that joint. Case 1's start has every joint
  // at 75% or less; the follower's second joint (limits +-pi/3) is set to 99.5% and then 98.5%.
  const SceneModel scene = edited_case1("goal: [4.0, 2.0, -pi/2]", "goal: [4.0, 2.0, -pi/2]");
  Eigen::VectorXd q(scene.coordinate_count());
  q << scene.robots[0].initial_q, scene.robots[1].initial_q;
  EXPECT_EQ(gen::pinned_joint_description(scene, q), "");
  const int joint = scene.coordinate_offset(1) + 5 + 1;  // x, y, theta, two wheels, then the joints
  q[joint] = 0.995 * M_PI / 3.0;
  const std::string pinned = gen::pinned_joint_description(scene, q);
  EXPECT_NE(pinned.find("joint 2 of robot 'follower' pinned at its limit"), std::string::npos) << pinned;
  EXPECT_NE(pinned.find("99.5% of its half range"), std::string::npos) << pinned;
  q[joint] = 0.985 * M_PI / 3.0;
  EXPECT_EQ(gen::pinned_joint_description(scene, q), "");
}

TEST(FailureCauses, ASingularEeNamesTheRobotAndRowsOfItsNullDirection) {
  // cond(EE) reaches 2.1e4 along case 1 (summary.json, condition_E_max) and is lower at the
  // start: a threshold of 1e4 makes EE "singular" during the motion with no joint pinned.
  const SceneModel scene = edited_case1("singular_condition: 1e12", "singular_condition: 1e4");
  const PlanResult r = plan(scene);
  ASSERT_EQ(r.status, PlanStatus::kSingular) << r.message;
  EXPECT_NE(r.message.find("singular EE (cond "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("its null direction lies "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("% in robot '"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("the dependent rows "), std::string::npos) << r.message;
}

TEST(FailureCauses, TheDivergenceAccountComparesWithOneSecondEarlier) {
  // The history keeps the oldest sample within the last second (and one before it): the
  // account of a runaway compares the state with where the terms stood a second earlier.
  planning::TermHistory history;
  for (int k = 0; k <= 30; ++k) {
    planning::TermSizes s;
    s.t = 0.1 * k;
    s.transversality = std::pow(10.0, 0.2 * k);  // grows 100x per second
    s.task = 0.5;
    s.condition = 1e3;
    history.record(s);
  }
  planning::TermSizes now = *history.last();
  now.t = 3.05;
  const std::string account = history.growth(now);
  EXPECT_NE(account.find("since t = 2 s"), std::string::npos) << account;  // 3.0 - 1 s, kept
  EXPECT_NE(account.find("|transversality| 1.00e+04 -> 1.00e+06"), std::string::npos) << account;
  EXPECT_NE(account.find("|task error| 5.00e-01 -> 5.00e-01"), std::string::npos) << account;
}

TEST(FailureCauses, TheFastestRateIsNamedAsInTheTrajectoryFile) {
  const SceneModel scene = edited_case1("goal: [4.0, 2.0, -pi/2]", "goal: [4.0, 2.0, -pi/2]");
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(16);
  qd[8 + 2] = -2e3;  // the follower's heading rate
  double rate = 0.0;
  EXPECT_EQ(planning::fastest_rate(scene, qd, rate), "r2.theta");
  EXPECT_EQ(rate, 2e3);
  EXPECT_GE(rate, planning::kDivergedRate);
}

}  // namespace
}  // namespace tandem
