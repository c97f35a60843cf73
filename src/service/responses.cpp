#include "service/responses.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include <tandem/io/outputs.hpp>

namespace tandem::service {
namespace {

using nlohmann::json;

json number_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json plan_json(const JobOutcome& outcome) {
  const PlanResult& r = outcome.result;
  json plan = {{"status", status_name(r.status)},
               {"message", r.message},
               {"converged", r.converged},
               {"limits_satisfied", r.limits_satisfied},
               {"clearance_ok", r.clearance_ok ? json(*r.clearance_ok) : json(nullptr)},
               {"final_time_s", r.final_time_s},
               {"samples", r.samples.size()},
               {"compute_time_s", r.compute_time_s}};
  if (outcome.clearance) {
    plan["min_clearance_m"] = number_or_null(outcome.clearance->min_clearance_m);
    plan["clearance_violations"] = outcome.clearance->violations();
    plan["clearance_warnings"] = outcome.clearance->warnings;
  }
  return plan;
}

json links_json(const JobSnapshot& job) {
  const std::string self = "/v1/plans/" + job.id;
  json links = {{"self", self}};
  if (job.state != JobState::kDone) return links;
  links["trajectory"] = self + "/trajectory";
  links["summary"] = self + "/summary";
  if (job.outcome->clearance) links["clearance"] = self + "/clearance";
  return links;
}

}  // namespace

std::string error_body(const std::string& code, const std::string& message) {
  // Messages may quote request bytes that are not UTF-8 (a 0xFF in a JSON string, a text cut in
  // the middle of a character): they become U+FFFD instead of making dump() throw (issue 9, D3).
  return json{{"error", {{"code", code}, {"message", message}}}}.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string status_json(const JobSnapshot& job) {
  const SceneModel& scene = *job.scene;
  json j = {{"id", job.id},
            {"state", state_name(job.state)},
            {"scene", scene.name},
            {"method", method_name(scene.generator.method)},
            {"cancel_requested", job.cancel_requested},
            {"queued_s", job.queued_s},
            {"running_s", job.running_s},
            {"progress", {{"t_s", job.progress_t_s},
                          {"time_limit_s", scene.generator.time_limit_s},
                          {"goal_distance_m", number_or_null(job.goal_distance_m)}}}};
  if (job.state == JobState::kDone) j["plan"] = plan_json(*job.outcome);
  if (job.state == JobState::kFailed) j["error"] = {{"code", job.error_code}, {"message", job.error_message}};
  j["links"] = links_json(job);
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string trajectory_json(const SceneModel& scene, const PlanResult& result) {
  json rows = json::array();
  for (const TrajectorySample& s : result.samples) {
    json row = json::array();
    for (double v : trajectory_row(scene, s)) row.push_back(number_or_null(v));
    rows.push_back(std::move(row));
  }
  return json{{"columns", trajectory_columns(scene)}, {"rows", std::move(rows)}}.dump() + "\n";
}

}  // namespace tandem::service
