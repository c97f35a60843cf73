#pragma once
// Which of plan()'s attempts along routes becomes the plan (route_stage.cpp plans them; this is
// the rule alone, so that it is tested without planning: tests/planning/attempt_choice_test.cpp).

#include <cstddef>
#include <optional>
#include <string>

#include <tandem/planning/plan.hpp>

namespace tandem::planning {

/// Failures of the generator on one route that another route may avoid (an arm pinned at its
/// limits, a singular or runaway formation, a contact, no arrival in time).
bool worth_another_route(PlanStatus status);

/// The attempts' outcomes in order, and the plan they give:
/// - a converged plan that kept delta is the plan at once (attempt 0's as it is; a later one's
///   message names its route and what failed before);
/// - so is attempt 0's failure when no other route can mend it;
/// - the first converged plan closer than delta (`close`: the exact clearance report would reject
///   it) is kept in reserve while later routes may stay clear;
/// - a later failure that no route can mend ends the attempts;
/// - when they end, the plan is the reserve if there is one, else attempt 0's.
class AttemptChoice {
 public:
  /// What plan() does after an outcome.
  enum class Next { kReturn, kGoOn, kStop };

  /// The full plan of attempt k, named `name` in the messages; `note` follows its entry in the
  /// list of what was tried.
  Next take_plan(size_t k, PlanResult r, bool close, const std::string& name, const std::string& note = "");
  /// A later attempt whose screen did not converge (it is not planned in full).
  Next take_failed_screen(PlanStatus status, const std::string& name);
  /// The plan (after kReturn, kStop or the last attempt). compute_s, the attempts' compute time in
  /// all, replaces the plan's own unless attempt 0's plan returned at once.
  PlanResult result(double compute_s);

 private:
  void add_tried(const std::string& name, const std::string& outcome);

  std::optional<PlanResult> chosen_;  // the plan that returned at once
  bool chosen_later_ = false;         // chosen_ is a later attempt's
  PlanResult first_;                  // attempt 0's (it always runs)
  std::optional<PlanResult> reserve_;
  std::string reserve_name_;
  std::string tried_;                 // "name: outcome, ..."
};

}  // namespace tandem::planning
