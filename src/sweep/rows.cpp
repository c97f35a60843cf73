// sweep.csv and summary.json of a sweep.

#include <tandem/sweep/sweep.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <tandem/core/error.hpp>
#include <tandem/model/names.hpp>

namespace tandem::sweep {
namespace {

/// The shortest text that reads back as the same double; empty for NaN.
std::string number(double v) {
  if (std::isnan(v)) return "";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, end);
}

/// RFC 4180: quoted when it holds a comma, a quote or a line break; quotes doubled.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::vector<std::string> cells(const SweepRow& r) {
  return {std::to_string(r.task), r.method, number(r.goal_W[0]), number(r.goal_W[1]), number(r.goal_W[2]),
          r.status, std::to_string(r.exit_code), number(r.final_time_s), number(r.compute_time_s),
          number(r.min_clearance_m), number(r.max_torque_ratio), number(r.joint_limit_use_max),
          number(r.start_W[0]), number(r.start_W[1]), number(r.start_W[2]), r.converged ? "true" : "false",
          r.limits_satisfied ? "true" : "false", std::to_string(r.clearance_violations), field(r.closest_pair),
          number(r.closest_time_s), number(r.cond_E_max), number(r.closed_chain_residual_max_m), number(r.lambda_L),
          std::to_string(r.steps), std::to_string(r.rhs_evaluations), std::to_string(r.seed),
          std::to_string(r.attempts), field(r.message)};
}

using Json = nlohmann::ordered_json;  // summary.json keeps the order written here

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json spread(const std::vector<double>& values) {
  return {{"n", values.size()},
          {"p5", finite_or_null(percentile(values, 5))},
          {"p50", finite_or_null(percentile(values, 50))},
          {"p95", finite_or_null(percentile(values, 95))},
          {"max", finite_or_null(percentile(values, 100))}};
}

/// Counts, success rate and spreads of a group of rows.
Json group(const std::vector<const SweepRow*>& rows) {
  std::map<std::string, long> status, exit_codes;
  std::vector<double> times, compute;
  long ok = 0;
  for (const SweepRow* r : rows) {
    ++status[r->status];
    ++exit_codes[std::to_string(r->exit_code)];
    if (r->exit_code == 0) {
      ++ok;
      times.push_back(r->final_time_s);
    }
    if (std::isfinite(r->compute_time_s)) compute.push_back(r->compute_time_s);
  }
  return {{"runs", rows.size()},
          {"status", status},
          {"exit_codes", exit_codes},
          {"succeeded", ok},
          {"success_rate", rows.empty() ? Json(nullptr) : Json(double(ok) / rows.size())},
          {"final_time_s", spread(times)},
          {"compute_time_s", spread(compute)}};
}

}  // namespace

std::string tasks_csv(const std::vector<SweepTask>& units) {
  std::ostringstream out;
  out << "task,method,seed,attempts,start_x,start_y,start_phi,goal_x,goal_y,goal_phi\n";
  const auto pose = [&](const std::optional<Eigen::Vector3d>& p) {
    for (int i = 0; i < 3; ++i) out << ',' << (p ? number((*p)[i]) : "");
  };
  for (const SweepTask& t : units) {
    const auto& o = t.overrides;
    out << t.index << ',' << (o.method ? method_name(*o.method) : "")
        << ',' << t.seed << ',' << t.attempts;
    pose(o.start_W);
    pose(o.goal_W);
    out << '\n';
  }
  return out.str();
}

std::vector<std::string> row_columns() {
  return {"task", "method", "goal_x", "goal_y", "goal_phi", "status", "exit_code", "final_time_s",
          "compute_time_s", "min_clearance_m", "max_torque_ratio", "joint_limit_use_max", "start_x", "start_y",
          "start_phi", "converged", "limits_satisfied", "clearance_violations", "closest_pair", "closest_time_s",
          "cond_E_max", "closed_chain_residual_max_m", "lambda_L", "steps", "rhs_evaluations", "seed",
          "attempts", "message"};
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
  std::map<std::string, std::vector<const SweepRow*>> by_method;
  for (const SweepRow& r : rows) {
    all.push_back(&r);
    by_method[r.method].push_back(&r);
  }
  j["all"] = group(all);
  Json methods = Json::object();
  for (const auto& [name, group_rows] : by_method) methods[name] = group(group_rows);
  j["methods"] = methods;
  return j.dump(2) + "\n";
}

}  // namespace tandem::sweep
