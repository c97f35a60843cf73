// Summary table and the time plots (joints, torques, manipulability, clearance).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "report/figures.hpp"
#include "report/svg.hpp"

namespace tandem::report {
namespace {

using nlohmann::json;

const char* kPanelDash[] = {"", "7 4", "2 3"};

std::string value_text(const json& j, int digits = 4) {
  if (j.is_null()) return "-";
  if (j.is_boolean()) return j.get<bool>() ? "yes" : "no";
  if (j.is_number()) return fmt(j.get<double>(), digits);
  if (j.is_string()) return j.get<std::string>();
  return j.dump();
}

std::string section(const std::string& id, const std::string& title, const std::string& caption,
                    const std::string& body) {
  std::ostringstream o;
  o << "<section class=\"figure\" id=\"" << id << "\">\n<h2>" << esc(title) << "</h2>\n<p class=\"caption\">"
    << caption << "</p>\n"
    << body << "</section>\n";
  return o.str();
}

std::string control_label(int k) {
  return k < 2 ? "u" + std::to_string(k + 1) + " wheel " + std::to_string(k + 1)
               : "u" + std::to_string(k + 1) + " joint " + std::to_string(k - 1);
}

}  // namespace

std::string summary_section(const ReportData& d) {
  const json& s = d.summary;
  auto get = [&](const char* key) -> json { return s.contains(key) ? s.at(key) : json(); };
  std::ostringstream rows;
  auto row = [&](const std::string& name, const std::string& value, const std::string& cls = "") {
    rows << "<tr" << (cls.empty() ? "" : " class=\"" + cls + "\"") << "><th>" << esc(name) << "</th><td>"
         << esc(value) << "</td></tr>\n";
  };
  const std::string status = value_text(get("status"));
  row("status", status, status == "converged" ? "ok" : "bad");
  if (s.contains("message")) row("message", value_text(get("message")));
  if (s.contains("scene")) row("scene", value_text(get("scene")));
  if (s.contains("method")) row("method", value_text(get("method")));
  row("final time T [s]", value_text(get("final_time_s")));
  if (s.contains("converged")) row("converged", value_text(get("converged")));
  if (s.contains("limits_satisfied")) row("limits satisfied", value_text(get("limits_satisfied")));
  if (s.contains("lambda_L")) row("lambda_L", value_text(get("lambda_L")));
  bool any_torque_limit = false;
  for (const RobotTrack& r : d.robots)
    for (double v : r.torque_limits) any_torque_limit = any_torque_limit || std::isfinite(v);
  if (any_torque_limit) {
    row("peak torque ratio |u|/u_max", value_text(get("max_torque_ratio")));
  } else {
    row("peak torque ratio |u|/u_max", "- (no torque limits in the scene)");
  }
  if (s.contains("max_abs_torque") && s.at("max_abs_torque").is_object())
    for (const auto& [name, list] : s.at("max_abs_torque").items()) {
      std::string text;
      if (list.is_array())
        for (const json& v : list) text += (text.empty() ? "" : ", ") + value_text(v);
      row("peak |u| [N m], " + name, text);
    }
  if (s.contains("closed_chain_residual_max_m")) row("closed-chain residual max [m]", value_text(get("closed_chain_residual_max_m")));
  if (s.contains("closed_chain_orientation_residual_max_rad"))
    row("closed-chain orientation residual max [rad]", value_text(get("closed_chain_orientation_residual_max_rad")));
  if (s.contains("initial_closed_chain_residual_m")) row("initial closed-chain residual [m]", value_text(get("initial_closed_chain_residual_m")));
  if (s.contains("nonholonomic_residual_max")) row("nonholonomic residual max", value_text(get("nonholonomic_residual_max")));
  if (s.contains("joint_limit_use_max")) row("joint-limit use max", value_text(get("joint_limit_use_max")));
  if (s.contains("cond_E_max")) row("cond(E) max", value_text(get("cond_E_max")));
  if (d.clearance.json.is_object()) {
    const json& c = d.clearance.json;
    row("min clearance [m]", c.contains("min_clearance_m") ? value_text(c.at("min_clearance_m")) : "-",
        c.contains("violations") && c.at("violations").is_number() && c.at("violations").get<double>() > 0 ? "bad" : "");
    row("safety margin delta [m]", fmt(d.clearance.delta_m));
    if (c.contains("violations")) row("samples below delta", value_text(c.at("violations")));
  } else if (d.clearance.present) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& v : d.clearance.d)
      for (double x : v)
        if (std::isfinite(x)) m = std::min(m, x);
    row("min clearance [m]", fmt(m));
  } else {
    row("min clearance [m]", "- (no clearance data)");
  }
  row("samples", std::to_string(d.t.size()));
  if (s.contains("steps")) row("integrator steps", value_text(get("steps")));
  if (s.contains("compute_time_s")) row("compute time [s]", value_text(get("compute_time_s")));

  std::ostringstream body;
  body << "<table class=\"summary\" id=\"summary-table\">\n" << rows.str() << "</table>\n";
  // Pair table from clearance.json, closest first.
  if (d.clearance.json.is_object() && d.clearance.json.contains("pairs") && d.clearance.json.at("pairs").is_array() &&
      !d.clearance.json.at("pairs").empty()) {
    std::vector<json> pairs(d.clearance.json.at("pairs").begin(), d.clearance.json.at("pairs").end());
    auto dist = [](const json& p) {
      const json& v = p.at("min_distance_m");
      return v.is_number() ? v.get<double>() : std::numeric_limits<double>::infinity();
    };
    std::stable_sort(pairs.begin(), pairs.end(), [&](const json& a, const json& b) { return dist(a) < dist(b); });
    body << "<details><summary>" << pairs.size()
         << " checked pairs (closest first)</summary>\n<table class=\"pairs\" id=\"pairs-table\"><tr><th>a</th><th>b</th>"
            "<th>class</th><th>min distance [m]</th><th>at t [s]</th><th>samples below delta</th></tr>\n";
    for (const json& p : pairs) {
      auto f = [&](const char* k) { return p.contains(k) ? value_text(p.at(k)) : std::string("-"); };
      body << "<tr><td>" << esc(f("a")) << "</td><td>" << esc(f("b")) << "</td><td>" << esc(f("class")) << "</td><td>"
           << esc(f("min_distance_m")) << "</td><td>" << esc(f("t_min_s")) << "</td><td>" << esc(f("violations"))
           << "</td></tr>\n";
    }
    body << "</table></details>\n";
  }
  if (!d.notes.empty()) {
    body << "<ul class=\"notes\">";
    for (const std::string& n : d.notes) body << "<li>" << esc(n) << "</li>";
    body << "</ul>\n";
  }
  return section("fig-summary", "Summary", "Numbers from summary.json" +
                                               std::string(d.clearance.json.is_object() ? " and clearance.json" : "") + ".",
                 body.str());
}

std::string joints_figure(const ReportData& d) {
  std::ostringstream body;
  body << "<div class=\"panels\">\n";
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    PlotSpec p;
    p.id = "plot-joints-r" + std::to_string(i + 1);
    p.title = "Joints of robot " + std::to_string(i + 1) + " (" + r.name + ")";
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    for (int k = 0; k < r.joint_count(); ++k) {
      const std::string colour = palette(k);
      p.series.push_back({"q" + std::to_string(k + 1), colour, "", &d.t, &r.q[k]});
      const std::string dash = k == 0 ? "7 4" : "2 3";  // the paper: dashed for joint 1, dotted for 2 and 3
      for (double limit : r.joint_limits[k])
        p.hlines.push_back({limit, "q" + std::to_string(k + 1) + " limits", colour, dash, "limit joint-limit"});
    }
    body << line_plot(p);
  }
  body << "</div>\n";
  return section("fig-joints", "Joint trajectories (Pajak 2018 Figs. 5, 9)",
                 "Manipulator joint angles q<sub>k</sub>(t) of each robot. Horizontal lines: the joint limits "
                 "(dashed: joint 1, dotted: the others), in the joint's colour.",
                 body.str());
}

std::string torques_figure(const ReportData& d) {
  std::ostringstream body;
  body << "<div class=\"panels\">\n";
  bool any_limit = false;
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    PlotSpec p;
    p.id = "plot-torques-r" + std::to_string(i + 1);
    p.title = "Torques of robot " + std::to_string(i + 1) + " (" + r.name + ")";
    p.x_label = "t [s]";
    p.y_label = "u [N m]";
    p.include_zero = true;
    for (int k = 0; k < static_cast<int>(r.u.size()); ++k) {
      const std::string colour = palette(k);
      p.series.push_back({control_label(k), colour, "", &d.t, &r.u[k]});
      if (k < static_cast<int>(r.torque_limits.size()) && std::isfinite(r.torque_limits[k])) {
        any_limit = true;
        const std::string dash = k < 2 ? "7 4" : "2 3";
        for (double sign : {1.0, -1.0})
          p.hlines.push_back({sign * r.torque_limits[k], "u" + std::to_string(k + 1) + " limit", colour, dash,
                              "limit torque-limit"});
      }
    }
    body << line_plot(p);
  }
  body << "</div>\n";
  return section("fig-torques", "Torques (Pajak 2018 Figs. 6, 7, 10, 11)",
                 std::string("Controls of each robot: wheel torques u1, u2 and joint torques u3.. . ") +
                     (any_limit ? "Horizontal lines: &plusmn;u<sub>max</sub> (dashed: wheels, dotted: joints)."
                                : "The scene sets no torque limits (torque_limits_Nm is empty)."),
                 body.str());
}

std::string manipulability_figure(const ReportData& d) {
  PlotSpec p;
  p.id = "plot-manipulability";
  p.title = "Manipulability";
  p.x_label = "t [s]";
  p.y_label = "w";
  p.width = 1300;
  p.height = 300;
  p.include_zero = true;
  for (std::size_t i = 0; i < d.robots.size(); ++i)
    p.series.push_back({"w robot " + std::to_string(i + 1) + " (" + d.robots[i].name + ")", palette(static_cast<int>(i)),
                        kPanelDash[std::min<std::size_t>(i, 2)], &d.t, &d.robots[i].w});
  p.series.push_back({"w_total (eq. 55)", "#000", "", &d.t, &d.w_total, 2.2});
  return section("fig-manipulability", "Manipulability (Pajak 2018 Figs. 18, 19)",
                 "Manipulability w of each robot and the total manipulability of the system w_total (eq. 55).",
                 line_plot(p));
}

std::string clearance_figure(const ReportData& d) {
  const ClearanceData& c = d.clearance;
  if (!c.present)
    return section("fig-clearance", "Clearance",
                   "No clearance data: the plan folder has no clearance.csv (no body of the scene has collision "
                   "geometry, or the plan was made without it).",
                   "<p class=\"nodata\">no data</p>\n");
  PlotSpec p;
  p.id = "plot-clearance";
  p.title = "Minimum distance per pair class";
  p.x_label = "t [s]";
  p.y_label = "distance [m]";
  p.width = 1300;
  p.height = 320;
  p.include_zero = true;
  static const char* colours[] = {"#9467bd", "#2ca02c", "#8c564b", "#17becf", "#ff7f0e"};
  for (int k = 0; k < kPairClassCount; ++k)
    if (c.has_class[k]) p.series.push_back({kPairClassNames[k], colours[k], "", &c.t, &c.d[k]});
  p.hlines.push_back({c.delta_m, "delta (safety margin)", "#d62728", "7 4", "limit delta"});
  if (c.epsilon_m > 0)
    p.hlines.push_back({c.delta_m + c.epsilon_m, "delta + epsilon (penalty active below)", "#ff7f0e", "2 3", "limit activation"});
  std::string caption = "Smallest distance over the checked pairs of each class at each sample (clearance.csv). "
                        "Red dashed: the safety margin delta = " + fmt(c.delta_m) + " m";
  if (c.epsilon_m > 0) caption += "; orange dotted: delta + epsilon = " + fmt(c.delta_m + c.epsilon_m) + " m";
  caption += ".";
  const json collision = d.summary.contains("parameters") && d.summary.at("parameters").contains("collision")
                             ? d.summary.at("parameters").at("collision")
                             : json();
  if (collision.is_object() && collision.contains("enabled") && collision.at("enabled") == false)
    caption += " Collision avoidance was off for this plan (collision.enabled: false): the distances are measured, not enforced.";
  if (p.series.empty()) caption += " No class has a checked pair.";
  return section("fig-clearance", "Clearance", esc(caption), line_plot(p));
}

}  // namespace tandem::report
