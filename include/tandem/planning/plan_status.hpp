#pragma once
/// @file
/// How a plan ends: the status, its name, and the one exception type that carries an expected
/// outcome out of the right-hand side (singular EE, a joint at its limit, a contact, a
/// cancellation) to the planner, which ends the run with that status. Adding an outcome touches
/// the enum and its name only.

#include <array>
#include <stdexcept>
#include <string>

#include <tandem/model/names.hpp>

namespace tandem {

enum class PlanStatus {
  kConverged,         ///< stop criterion met (eq. 78)
  kSingular,          ///< EE numerically singular at some time
  kJointLimitReached, ///< an arm joint reached a limit
  kContact,           ///< a checked pair touched
  kNotConverged,      ///< motion time limit reached before the stop criterion
  kComputeTimeLimit,  ///< wall-clock limit reached
  kCancelled,         ///< the caller cancelled the plan (PlanOptions::progress returned false)
  kClearanceViolated, ///< converged, but the exact clearance report found a pair below delta
  kDiverged,          ///< the state ran away (a rate beyond any robot's) before it became non-finite
  kNoRoute,           ///< task.route found no route (start or goal footprint in collision, none
                      ///< within the planner's budget, a blocked waypoint segment): nothing was integrated
  kIntegratorFailure  ///< step size collapsed or the state became non-finite (stays last: the name
                      ///< table test counts the values up to it)
};

inline constexpr std::array<EnumName<PlanStatus>, 11> kPlanStatusNames{{
    {PlanStatus::kConverged, "converged"},
    {PlanStatus::kSingular, "singular"},
    {PlanStatus::kJointLimitReached, "joint_limit_reached"},
    {PlanStatus::kContact, "contact"},
    {PlanStatus::kNotConverged, "not_converged"},
    {PlanStatus::kComputeTimeLimit, "compute_time_limit"},
    {PlanStatus::kCancelled, "cancelled"},
    {PlanStatus::kClearanceViolated, "clearance_violated"},
    {PlanStatus::kDiverged, "diverged"},
    {PlanStatus::kNoRoute, "no_route"},
    {PlanStatus::kIntegratorFailure, "integrator_failure"},
}};

inline const char* status_name(PlanStatus s) { return name_of(kPlanStatusNames, s); }

/// An expected outcome raised inside a plan's right-hand side. `what()` explains it without the
/// time, which the planner adds.
class PlanStop : public std::runtime_error {
 public:
  PlanStop(PlanStatus status, const std::string& message) : std::runtime_error(message), status_(status) {}
  PlanStatus status() const { return status_; }

 private:
  PlanStatus status_;
};

}  // namespace tandem
