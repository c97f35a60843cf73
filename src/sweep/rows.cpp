// sweep.csv and summary.json of a sweep.

#include <tandem/sweep/sweep.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sweep/csv_text.hpp"
#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>
#include "io/json_write.hpp"

namespace tandem::sweep {
namespace {

using csv::field;
using csv::number;

const char* flag(bool v) { return v ? "true" : "false"; }

std::vector<std::string> cells(const SweepRow& r) {
  return {std::to_string(r.task), r.method, number(r.goal_W[0]), number(r.goal_W[1]), number(r.goal_W[2]),
          r.status, std::to_string(r.exit_code), number(r.final_time_s), number(r.compute_time_s),
          number(r.min_clearance_m), number(r.max_torque_ratio), number(r.joint_limit_use_max),
          number(r.timed_final_time_s), r.clearance_ok ? flag(*r.clearance_ok) : "", r.timing,
          number(r.start_W[0]), number(r.start_W[1]), number(r.start_W[2]), flag(r.converged),
          flag(r.limits_satisfied), std::to_string(r.clearance_violations), field(r.closest_pair),
          number(r.closest_time_s), number(r.cond_E_max), number(r.closed_chain_residual_max_m), number(r.lambda_L),
          std::to_string(r.steps), std::to_string(r.rhs_evaluations), std::to_string(r.seed),
          std::to_string(r.attempts), number(r.cpu_time_s), field(r.message)};
}

using Json = nlohmann::ordered_json;  // summary.json keeps the order written here


Json spread(const std::vector<double>& values) {
  return {{"n", values.size()},
          {"p5", io_detail::finite_or_null<Json>(percentile(values, 5))},
          {"p50", io_detail::finite_or_null<Json>(percentile(values, 50))},
          {"p95", io_detail::finite_or_null<Json>(percentile(values, 95))},
          {"max", io_detail::finite_or_null<Json>(percentile(values, 100))}};
}

/// Counts, success rate and spreads of a group of rows.
Json group(const std::vector<const SweepRow*>& rows) {
  std::map<std::string, long> status, exit_codes;
  std::vector<double> times, timed, compute, cpu;
  long ok = 0, clear = 0, violated = 0;
  for (const SweepRow* r : rows) {
    ++status[r->status];
    ++exit_codes[std::to_string(r->exit_code)];
    if (r->exit_code == 0) {
      ++ok;
      times.push_back(r->final_time_s);
      if (std::isfinite(r->timed_final_time_s)) timed.push_back(r->timed_final_time_s);
    }
    if (r->clearance_ok) ++(*r->clearance_ok ? clear : violated);
    if (std::isfinite(r->compute_time_s)) compute.push_back(r->compute_time_s);
    if (std::isfinite(r->cpu_time_s)) cpu.push_back(r->cpu_time_s);
  }
  const long unchecked = static_cast<long>(rows.size()) - clear - violated;
  return {{"runs", rows.size()},
          {"status", status},
          {"exit_codes", exit_codes},
          {"succeeded", ok},
          {"success_rate", rows.empty() ? Json(nullptr) : Json(double(ok) / rows.size())},
          {"clearance", {{"ok", clear}, {"violated", violated}, {"unchecked", unchecked}}},
          {"final_time_s", spread(times)},
          {"timed_final_time_s", spread(timed)},
          {"compute_time_s", spread(compute)},
          {"cpu_time_s", spread(cpu)}};
}

}  // namespace

std::vector<std::string> row_columns() {
  return {"task", "method", "goal_x", "goal_y", "goal_phi", "status", "exit_code", "final_time_s",
          "compute_time_s", "min_clearance_m", "max_torque_ratio", "joint_limit_use_max", "timed_final_time_s",
          "clearance_ok", "timing", "start_x", "start_y",
          "start_phi", "converged", "limits_satisfied", "clearance_violations", "closest_pair", "closest_time_s",
          "cond_E_max", "closed_chain_residual_max_m", "lambda_L", "steps", "rhs_evaluations", "seed",
          "attempts", "cpu_time_s", "message"};
}

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::ostringstream out;
  const auto columns = row_columns();
  for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << '\n';
  for (const SweepRow& r : rows) {
    const auto values = cells(r);
    for (size_t c = 0; c < values.size(); ++c) out << (c ? "," : "") << values[c];
    out << '\n';
  }
  return out.str();
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double h = (values.size() - 1) * std::clamp(p, 0.0, 100.0) / 100.0;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - lo) * (values[hi] - values[lo]);
}

std::string sweep_summary_json(const std::vector<SweepRow>& rows, const std::string& options_json) {
  Json j;
  j["format"] = "tandem-sweep/1";
  j["options"] = Json::parse(options_json);
  std::vector<const SweepRow*> all;
  std::map<std::string, std::vector<const SweepRow*>> by_method, by_timing;
  for (const SweepRow& r : rows) {
    all.push_back(&r);
    by_method[r.method].push_back(&r);
    by_timing[r.timing].push_back(&r);
  }
  j["all"] = group(all);
  const auto groups = [](const std::map<std::string, std::vector<const SweepRow*>>& by) {
    Json out = Json::object();
    for (const auto& [name, group_rows] : by) out[name] = group(group_rows);
    return out;
  };
  j["methods"] = groups(by_method);
  j["timings"] = groups(by_timing);
  return j.dump(2) + "\n";
}

}  // namespace tandem::sweep
