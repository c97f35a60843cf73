// Summary table and the time plots (joints, torques, manipulability, clearance).

#include <algorithm>
#include <cmath>
#include <sstream>

#include <tandem/model/names.hpp>

#include "report/figures.hpp"
#include "report/svg.hpp"

namespace tandem::report {
namespace {

const char* kPanelDash[] = {"", "7 4", "2 3"};

std::string section(const std::string& id, const std::string& title, const std::string& caption,
                    const std::string& body) {
  return figure_section(id, title, caption, body);
}

/// "q3" for ("q", 3). (Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) about
/// "literal" + std::to_string(...) in these figures.)
std::string numbered(const char* prefix, int k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}

std::string control_label(int k) {
  return k < 2 ? "u" + std::to_string(k + 1) + " wheel " + std::to_string(k + 1)
               : "u" + std::to_string(k + 1) + " joint " + std::to_string(k - 1);
}

std::string yes_no(bool value) { return value ? "yes" : "no"; }

std::string summary_rows(const ReportData& d) {
  const PlanResult& r = *d.result;
  const PlanMetrics& m = r.metrics;
  std::ostringstream rows;
  auto row = [&](const std::string& name, const std::string& value, const std::string& cls = "") {
    rows << "<tr" << (cls.empty() ? "" : " class=\"" + cls + "\"") << "><th>" << esc(name) << "</th><td>"
         << esc(value) << "</td></tr>\n";
  };
  row("status", status_name(r.status), r.status == PlanStatus::kConverged ? "ok" : "bad");
  row("message", r.message);
  row("scene", d.scene->name);
  row("method", method_name(d.scene->generator.method));
  row("final time T [s]", fmt(r.final_time_s));
  if (r.timing) row("timing", timing_summary(r));
  row("converged", yes_no(r.converged));
  row("limits satisfied", yes_no(r.limits_satisfied));
  row("lambda_L", fmt(r.lambda_L));
  bool any_torque_limit = false;
  for (const RobotModel& robot : d.scene->robots) any_torque_limit = any_torque_limit || robot.torque_limits.size() > 0;
  row("peak torque ratio |u|/u_max", any_torque_limit ? fmt(m.max_torque_ratio) : "- (no torque limits in the scene)");
  for (std::size_t i = 0; i < m.max_abs_torque.size() && i < d.robots.size(); ++i) {
    std::string text;
    for (int k = 0; k < m.max_abs_torque[i].size(); ++k) text += (k ? ", " : "") + fmt(m.max_abs_torque[i][k]);
    row("peak |u| [N m], " + d.robots[i].name(), text);
  }
  row("closed-chain residual max [m]", fmt(m.closed_chain_residual_max_m));
  row("closed-chain orientation residual max [rad]", fmt(m.closed_chain_orientation_residual_max_rad));
  row("initial closed-chain residual [m]", fmt(m.initial_closed_chain_residual_m));
  row("nonholonomic residual max", fmt(m.nonholonomic_residual_max));
  row("joint-limit use max", fmt(m.joint_limit_use_max));
  row("cond(E) max", fmt(m.cond_E_max));
  if (const ClearanceReport* c = d.clearance.report) {
    row("min clearance [m]", fmt(c->min_clearance_m), c->violations() > 0 ? "bad" : "");
    row("safety margin delta [m]", fmt(c->delta_m));
    row("samples below delta", std::to_string(c->violations()));
    for (const std::string& w : c->warnings) row("clearance warning", w, "bad");
  } else {
    row("min clearance [m]", "- (no clearance data)");
  }
  row("samples", std::to_string(d.t.size()));
  row("integrator steps", std::to_string(r.steps));
  row("compute time [s]", fmt(r.compute_time_s));
  return rows.str();
}

/// The checked pairs, closest first.
std::string pairs_table(const ReportData& d) {
  const ClearanceReport* c = d.clearance.report;
  if (!c || c->pairs.empty()) return "";
  std::vector<const PairClearance*> pairs;
  for (const PairClearance& p : c->pairs) pairs.push_back(&p);
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const PairClearance* a, const PairClearance* b) { return a->min_distance_m < b->min_distance_m; });
  std::ostringstream body;
  body << "<details><summary>" << pairs.size()
       << " checked pairs (closest first)</summary>\n<table class=\"pairs\" id=\"pairs-table\"><tr><th>a</th><th>b</th>"
          "<th>class</th><th>min distance [m]</th><th>at t [s]</th><th>samples below delta</th></tr>\n";
  for (const PairClearance* p : pairs)
    body << "<tr><td>" << esc(body_name(*d.scene, p->a)) << "</td><td>" << esc(body_name(*d.scene, p->b)) << "</td><td>"
         << pair_class_name(classify_pair(p->a, p->b)) << "</td><td>" << fmt(p->min_distance_m) << "</td><td>"
         << fmt(p->t_min_s) << "</td><td>" << p->violations << "</td></tr>\n";
  body << "</table></details>\n";
  return body.str();
}

}  // namespace

std::string summary_section(const ReportData& d) {
  std::ostringstream body;
  body << "<table class=\"summary\" id=\"summary-table\">\n" << summary_rows(d) << "</table>\n" << pairs_table(d);
  if (!d.notes.empty()) {
    body << "<ul class=\"notes\">";
    for (const std::string& n : d.notes) body << "<li>" << esc(n) << "</li>";
    body << "</ul>\n";
  }
  return section("fig-summary", "Summary",
                 std::string("The plan's result") + (d.clearance.report ? " and its clearance report" : "") + ".",
                 body.str());
}

std::string joints_figure(const ReportData& d) {
  std::ostringstream body;
  body << "<div class=\"panels\">\n";
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    PlotSpec p;
    p.id = "plot-joints-r" + std::to_string(i + 1);
    p.title = "Joints of robot " + std::to_string(i + 1) + " (" + r.name() + ")";
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    for (int k = 0; k < r.joint_count(); ++k) {
      const std::string colour = palette(k);
      p.series.push_back({numbered("q", k + 1), colour, "", &d.t, &r.q[k]});
      const std::string dash = k == 0 ? "7 4" : "2 3";  // the paper: dashed for joint 1, dotted for 2 and 3
      const LinkModel& link = r.model->arm.links[k];
      for (double limit : {link.lower_limit_rad, link.upper_limit_rad})
        p.hlines.push_back({limit, numbered("q", k + 1) + " limits", colour, dash, "limit joint-limit"});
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
    p.title = "Torques of robot " + std::to_string(i + 1) + " (" + r.name() + ")";
    p.x_label = "t [s]";
    p.y_label = "u [N m]";
    p.include_zero = true;
    for (int k = 0; k < static_cast<int>(r.u.size()); ++k) {
      const std::string colour = palette(k);
      p.series.push_back({control_label(k), colour, "", &d.t, &r.u[k]});
      const Eigen::VectorXd& u_max = r.model->torque_limits;
      if (k < u_max.size()) {
        any_limit = true;
        const std::string dash = k < 2 ? "7 4" : "2 3";
        for (double sign : {1.0, -1.0})
          p.hlines.push_back({sign * u_max[k], numbered("u", k + 1) + " limit", colour, dash,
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
    p.series.push_back({"w robot " + std::to_string(i + 1) + " (" + d.robots[i].name() + ")", palette(static_cast<int>(i)),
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
                   "No clearance data: no body of the scene has collision geometry, or the plan folder has no "
                   "clearance.json and clearance.csv.",
                   "<p class=\"nodata\">no data</p>\n");
  const double delta_m = c.report->delta_m, epsilon_m = c.report->epsilon_m;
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
    if (c.has_class[k])
      p.series.push_back({pair_class_name(static_cast<PairClass>(k)), colours[k], "", &c.t, &c.d[k]});
  p.hlines.push_back({delta_m, "delta (safety margin)", "#d62728", "7 4", "limit delta"});
  if (epsilon_m > 0)
    p.hlines.push_back({delta_m + epsilon_m, "delta + epsilon (penalty active below)", "#ff7f0e", "2 3", "limit activation"});
  std::string caption = "Smallest distance over the checked pairs of each class at each sample. "
                        "Red dashed: the safety margin delta = " + fmt(delta_m) + " m";
  if (epsilon_m > 0) caption += "; orange dotted: delta + epsilon = " + fmt(delta_m + epsilon_m) + " m";
  caption += ".";
  if (!d.scene->collision.enabled)
    caption += " Collision avoidance was off for this plan (collision.enabled: false): the distances are measured, not enforced.";
  if (p.series.empty()) caption += " No class has a checked pair.";
  return section("fig-clearance", "Clearance", esc(caption), line_plot(p));
}

}  // namespace tandem::report
