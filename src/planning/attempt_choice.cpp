#include "planning/attempt_choice.hpp"

#include <utility>

namespace tandem::planning {

bool worth_another_route(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSingular:
    case PlanStatus::kJointLimitReached:
    case PlanStatus::kContact:
    case PlanStatus::kNotConverged:
    case PlanStatus::kDiverged:
    case PlanStatus::kIntegratorFailure: return true;
    default: return false;
  }
}

AttemptChoice::Next AttemptChoice::take_plan(size_t k, PlanResult r, bool close, const std::string& name,
                                             const std::string& note) {
  if (k == 0 && !close && !worth_another_route(r.status)) {
    chosen_ = std::move(r);
    return Next::kReturn;
  }
  if (k > 0 && r.status == PlanStatus::kConverged && !close) {
    r.message += "; route " + name + " (" + tried_ + ")";
    chosen_ = std::move(r);
    chosen_later_ = true;
    return Next::kReturn;
  }
  add_tried(name, (close ? std::string("converged closer than delta") : std::string(status_name(r.status))) + note);
  const bool go_on = close || worth_another_route(r.status);
  if (close && !reserve_) {
    reserve_ = r;
    reserve_name_ = name;
  }
  if (k == 0) first_ = std::move(r);
  return k == 0 || go_on ? Next::kGoOn : Next::kStop;
}

AttemptChoice::Next AttemptChoice::take_failed_screen(PlanStatus status, const std::string& name) {
  add_tried(name, std::string(status_name(status)) + " (screen)");
  return worth_another_route(status) ? Next::kGoOn : Next::kStop;
}

PlanResult AttemptChoice::result(double compute_s) {
  if (chosen_) {
    if (chosen_later_) chosen_->compute_time_s = compute_s;
    return std::move(*chosen_);
  }
  if (reserve_) {
    reserve_->message += "; route " + reserve_name_ + ", no other route kept delta (" + tried_ + ")";
    reserve_->compute_time_s = compute_s;
    return std::move(*reserve_);
  }
  first_.message += "; no other route helped (" + tried_ + ")";
  first_.compute_time_s = compute_s;
  return std::move(first_);
}

void AttemptChoice::add_tried(const std::string& name, const std::string& outcome) {
  tried_ += (tried_.empty() ? "" : ", ") + name + ": " + outcome;
}

}  // namespace tandem::planning
