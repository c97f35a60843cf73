// plan()'s rule for which attempt along routes becomes the plan (planning/attempt_choice.hpp):
// converged plans that keep delta return at once, the first one closer than delta waits in
// reserve for a clear one, failures no route can mend end the attempts. Outcomes are made up
// here (a status, a message, a compute time): the rule reads nothing else.

#include <gtest/gtest.h>

#include "planning/attempt_choice.hpp"

namespace tandem::planning {
namespace {

using Next = AttemptChoice::Next;

PlanResult outcome(PlanStatus status, const std::string& message, double compute_s = 1.0) {
  PlanResult r;
  r.status = status;
  r.message = message;
  r.compute_time_s = compute_s;
  return r;
}

TEST(AttemptChoice, TheFirstAttemptsClearPlanReturnsAsItIs) {
  AttemptChoice choice;
  EXPECT_EQ(choice.take_plan(0, outcome(PlanStatus::kConverged, "met", 0.25), false, "variant 0"), Next::kReturn);
  const PlanResult r = choice.result(9.0);
  EXPECT_EQ(r.message, "met");
  EXPECT_EQ(r.compute_time_s, 0.25);  // its own: nothing else was spent
}

TEST(AttemptChoice, AFirstFailureNoRouteCanMendReturnsAtOnce) {
  AttemptChoice choice;
  EXPECT_EQ(choice.take_plan(0, outcome(PlanStatus::kCancelled, "cancelled"), false, "variant 0"), Next::kReturn);
  EXPECT_EQ(choice.result(3.0).status, PlanStatus::kCancelled);
}

TEST(AttemptChoice, APlanCloserThanDeltaWaitsForAClearOne) {
  AttemptChoice choice;
  EXPECT_EQ(choice.take_plan(0, outcome(PlanStatus::kConverged, "close one"), true, "variant 0"), Next::kGoOn);
  EXPECT_EQ(choice.take_plan(1, outcome(PlanStatus::kJointLimitReached, "pinned"), false, "variant 0 steered"),
            Next::kGoOn);
  EXPECT_EQ(choice.take_failed_screen(PlanStatus::kContact, "variant 1"), Next::kGoOn);
  EXPECT_EQ(choice.take_plan(3, outcome(PlanStatus::kConverged, "clear one"), false, "variant 1 steered",
                             " (screen converged)"),
            Next::kReturn);
  const PlanResult r = choice.result(7.5);
  EXPECT_EQ(r.message,
            "clear one; route variant 1 steered (variant 0: converged closer than delta, variant 0 steered: "
            "joint_limit_reached, variant 1: contact (screen))");
  EXPECT_EQ(r.compute_time_s, 7.5);  // every attempt's
}

TEST(AttemptChoice, TheFirstCloseOneIsThePlanWhenNoneStaysClear) {
  AttemptChoice choice;
  EXPECT_EQ(choice.take_plan(0, outcome(PlanStatus::kContact, "touched"), false, "variant 0"), Next::kGoOn);
  EXPECT_EQ(choice.take_plan(1, outcome(PlanStatus::kConverged, "close one"), true, "variant 1"), Next::kGoOn);
  EXPECT_EQ(choice.take_plan(2, outcome(PlanStatus::kConverged, "closer one"), true, "variant 2"), Next::kGoOn);
  EXPECT_EQ(choice.take_plan(3, outcome(PlanStatus::kDiverged, "ran away"), false, "variant 2 steered"), Next::kGoOn);
  const PlanResult r = choice.result(4.0);
  EXPECT_EQ(r.status, PlanStatus::kConverged);
  EXPECT_EQ(r.message,
            "close one; route variant 1, no other route kept delta (variant 0: contact, variant 1: converged "
            "closer than delta, variant 2: converged closer than delta, variant 2 steered: diverged)");
  EXPECT_EQ(r.compute_time_s, 4.0);
}

TEST(AttemptChoice, WithoutAReserveTheFirstAttemptsFailureIsThePlan) {
  AttemptChoice choice;
  EXPECT_EQ(choice.take_plan(0, outcome(PlanStatus::kJointLimitReached, "pinned first"), false, "variant 0"),
            Next::kGoOn);
  EXPECT_EQ(choice.take_plan(1, outcome(PlanStatus::kContact, "touched"), false, "variant 1"), Next::kGoOn);
  const PlanResult r = choice.result(2.0);
  EXPECT_EQ(r.status, PlanStatus::kJointLimitReached);
  EXPECT_EQ(r.message, "pinned first; no other route helped (variant 0: joint_limit_reached, variant 1: contact)");
  EXPECT_EQ(r.compute_time_s, 2.0);
}

TEST(AttemptChoice, ALaterFailureNoRouteCanMendEndsTheAttempts) {
  AttemptChoice first_plan;
  first_plan.take_plan(0, outcome(PlanStatus::kContact, "touched"), false, "variant 0");
  EXPECT_EQ(first_plan.take_plan(1, outcome(PlanStatus::kComputeTimeLimit, "late"), false, "variant 1"), Next::kStop);
  EXPECT_EQ(first_plan.result(60.0).message, "touched; no other route helped (variant 0: contact, variant 1: compute_time_limit)");

  AttemptChoice screened;
  screened.take_plan(0, outcome(PlanStatus::kContact, "touched"), false, "variant 0");
  EXPECT_EQ(screened.take_failed_screen(PlanStatus::kCancelled, "variant 1"), Next::kStop);
  EXPECT_EQ(screened.result(1.0).status, PlanStatus::kContact);
}

TEST(AttemptChoice, FailuresAnotherRouteMayMend) {
  for (const PlanStatus s : {PlanStatus::kSingular, PlanStatus::kJointLimitReached, PlanStatus::kContact,
                             PlanStatus::kNotConverged, PlanStatus::kDiverged, PlanStatus::kIntegratorFailure})
    EXPECT_TRUE(worth_another_route(s)) << status_name(s);
  for (const PlanStatus s : {PlanStatus::kConverged, PlanStatus::kComputeTimeLimit, PlanStatus::kCancelled,
                             PlanStatus::kClearanceViolated, PlanStatus::kNoRoute})
    EXPECT_FALSE(worth_another_route(s)) << status_name(s);
}

}  // namespace
}  // namespace tandem::planning
