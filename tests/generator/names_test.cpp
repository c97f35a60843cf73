// One table of names per enumeration (tandem/model/names.hpp, tandem/planning/plan_status.hpp):
// every value has exactly one name, names are distinct, and a name reads back as its value.

#include <gtest/gtest.h>

#include <set>

#include <tandem/model/names.hpp>
#include <tandem/planning/plan_status.hpp>

namespace tandem {
namespace {

template <class Enum, std::size_t N>
void expect_a_bijection(const std::array<EnumName<Enum>, N>& table, int enum_values) {
  ASSERT_EQ(static_cast<int>(N), enum_values) << "a value without a name";
  std::set<std::string> names;
  for (int v = 0; v < enum_values; ++v) {
    const Enum value = static_cast<Enum>(v);
    const std::string name = name_of(table, value);
    EXPECT_NE(name, "?") << "value " << v;
    EXPECT_TRUE(names.insert(name).second) << "name " << name << " twice";
    EXPECT_EQ(value_named(table, name), value) << name;
  }
  EXPECT_FALSE(value_named(table, "no-such-name").has_value());
}

TEST(Names, EveryEnumerationHasOneNamePerValue) {
  expect_a_bijection(kMethodNames, 2);
  expect_a_bijection(kGainReadingNames, 2);
  expect_a_bijection(kGainModeNames, 2);
  expect_a_bijection(kManipulabilityNames, 2);
  expect_a_bijection(kPenaltyShapeNames, 5);
  expect_a_bijection(kPenaltyTrackingNames, 2);
  expect_a_bijection(kTimingModeNames, 2);
  expect_a_bijection(kTorqueSplitNames, 2);
  expect_a_bijection(kPlanStatusNames, static_cast<int>(PlanStatus::kIntegratorFailure) + 1);
}

TEST(Names, TheSpellingsAreThoseOfTheSceneFormat) {
  EXPECT_STREQ(method_name(Method::kLeaderFollower), "leader-follower");
  EXPECT_STREQ(gain_reading_name(GainReading::kTimeScaling), "time-scaling");
  EXPECT_STREQ(status_name(PlanStatus::kCancelled), "cancelled");
  EXPECT_EQ(joined_names(kMethodNames), "leader-follower, centralized");
}

}  // namespace
}  // namespace tandem
