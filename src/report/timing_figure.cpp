// The re-timing's figure (timing: optimal): s_dot(s) on the grid of TOPP-RA, and a band along
// the same s axis coloured by the actuator that binds on each grid interval, with a table of
// its runs.

#include <cstdlib>
#include <map>
#include <sstream>

#include <tandem/timing/plan_timing.hpp>

#include "report/figures.hpp"
#include "report/svg.hpp"

namespace tandem::report {
namespace {

// The band's layout matches line_plot's (left and right margins, width) so that both share the
// s axis pixel for pixel.
constexpr int kWidth = 1300;
constexpr double kLeft = 64, kRight = 16, kBandTop = 8, kBandHeight = 34;

/// A stretch of grid intervals over which the same actuator binds at the same kind of limit.
struct BindingRun {
  std::string actuator, limit;  // "<robot>/u<k>", "torque" | "velocity" ("" when nothing binds)
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
};

/// Grid interval i gets the binding of its first point (the one its s_ddot was chosen for).
std::vector<BindingRun> binding_runs(const timing::TimingReport& r) {
  std::vector<BindingRun> runs;
  for (std::size_t i = 0; i + 1 < r.s.size(); ++i) {
    if (runs.empty() || runs.back().actuator != r.binding[i] || runs.back().limit != r.binding_limit[i])
      runs.push_back({r.binding[i], r.binding_limit[i], r.s[i], r.s[i + 1], r.t_s[i], r.t_s[i + 1]});
    runs.back().s1 = r.s[i + 1];
    runs.back().t1 = r.t_s[i + 1];
  }
  return runs;
}

/// "follower u4 (joint 2)" for "follower/u4"; a velocity limit says so.
std::string actuator_label(const std::string& actuator, const std::string& limit) {
  if (actuator.empty()) return "none";
  const std::size_t slash = actuator.rfind('/');
  std::string label = actuator;
  if (slash != std::string::npos && slash + 2 <= actuator.size() && actuator[slash + 1] == 'u') {
    // Controls as in trajectory.csv and the torques figure: u1, u2 the wheels, u3.. the joints.
    const int k = std::atoi(actuator.c_str() + slash + 2);
    label = actuator.substr(0, slash);
    label += ' ';
    label += actuator.substr(slash + 1);
    if (k >= 1) label += k <= 2 ? " (wheel " + std::to_string(k) + ")" : " (joint " + std::to_string(k - 2) + ")";
  }
  return label + (limit == "velocity" ? " (velocity limit)" : "");
}

std::string sdot_plot(const timing::TimingReport& r) {
  PlotSpec p;
  p.id = "plot-timing-sdot";
  p.title = "Path speed s_dot(s) of the re-timing";
  p.x_label = "s [s] (the generator's time along its path)";
  p.y_label = "s_dot";
  p.width = kWidth;
  p.height = 300;
  p.include_zero = true;
  p.series.push_back({"s_dot (TOPP-RA grid)", "#000", "", &r.s, &r.s_dot, 1.8});
  p.hlines.push_back({1.0, "s_dot = 1 (the generator's own timing)", "#888", "6 4", "reference generator-speed"});
  return line_plot(p);
}

std::string binding_band(const timing::TimingReport& r, const std::vector<BindingRun>& runs,
                         const std::map<std::string, std::string>& colours) {
  const double s0 = r.s.front(), s1 = r.s.back(), pw = kWidth - kLeft - kRight;
  const auto X = [&](double s) { return kLeft + (s - s0) / (s1 - s0) * pw; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" id=\"plot-timing-binding\" width=\"" << kWidth
    << "\" height=\"" << kBandTop + kBandHeight + 22 << "\" role=\"img\" aria-label=\"binding actuator along the path\">\n";
  for (const BindingRun& run : runs) {
    const std::string label = actuator_label(run.actuator, run.limit);
    o << "<rect class=\"binding\" data-actuator=\"" << esc(run.actuator) << "\" data-limit=\"" << esc(run.limit)
      << "\" data-s0=\"" << fmt(run.s0, 8) << "\" data-s1=\"" << fmt(run.s1, 8) << "\" x=\"" << fmt(X(run.s0), 6)
      << "\" y=\"" << kBandTop << "\" width=\"" << fmt(X(run.s1) - X(run.s0), 6) << "\" height=\"" << kBandHeight
      << "\" fill=\"" << colours.at(run.actuator + run.limit) << "\"><title>" << esc(label) << ": s " << fmt(run.s0)
      << " to " << fmt(run.s1) << ", t " << fmt(run.t0) << " to " << fmt(run.t1) << " s</title></rect>\n";
  }
  o << "<rect x=\"" << kLeft << "\" y=\"" << kBandTop << "\" width=\"" << pw << "\" height=\"" << kBandHeight
    << "\" fill=\"none\" stroke=\"#888\"/>\n";
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kBandTop + kBandHeight + 16
    << "\" text-anchor=\"middle\" font-size=\"12\">binding actuator along s (same axis as above)</text>\n</svg>\n";
  return o.str();
}

/// Swatches: each actuator with the share of the re-timed T it binds.
std::string binding_legend(const std::vector<BindingRun>& runs, const std::map<std::string, std::string>& colours,
                           double T) {
  std::map<std::string, double> time;
  std::vector<std::pair<std::string, std::string>> order;
  for (const BindingRun& run : runs) {
    if (!time.count(run.actuator + run.limit)) order.emplace_back(run.actuator, run.limit);
    time[run.actuator + run.limit] += run.t1 - run.t0;
  }
  std::ostringstream o;
  o << "<p class=\"legend\" id=\"timing-binding-legend\">";
  for (const auto& [actuator, limit] : order)
    o << "<span class=\"swatch\" style=\"background:" << colours.at(actuator + limit) << "\"></span>"
      << esc(actuator_label(actuator, limit)) << " (" << fmt(T > 0 ? 100 * time[actuator + limit] / T : 0.0, 3)
      << "% of T)";
  o << "</p>\n";
  return o.str();
}

std::string runs_table(const std::vector<BindingRun>& runs) {
  std::ostringstream o;
  o << "<details><summary>" << runs.size()
    << " stretches of the path with one binding actuator</summary>\n<table class=\"pairs\" id=\"timing-binding-table\">"
       "<tr><th>actuator</th><th>limit</th><th>s from [s]</th><th>s to [s]</th><th>t from [s]</th><th>t to [s]</th></tr>\n";
  for (const BindingRun& run : runs)
    o << "<tr><td>" << esc(actuator_label(run.actuator, "")) << "</td><td>" << esc(run.limit.empty() ? "-" : run.limit)
      << "</td><td>" << fmt(run.s0) << "</td><td>" << fmt(run.s1) << "</td><td>" << fmt(run.t0) << "</td><td>"
      << fmt(run.t1) << "</td></tr>\n";
  o << "</table></details>\n";
  return o.str();
}

}  // namespace

std::string timing_summary(const PlanResult& result) {
  const timing::TimingReport& r = *result.timing;
  return "optimal (TOPP-RA, " + r.torque_split + " split) on the generator's path of " + fmt(r.path_time_s) + " s, " +
         std::to_string(r.s.size()) + " grid points";
}

std::string timing_figure(const ReportData& d) {
  const timing::TimingReport* r = d.result->timing.get();
  if (!r || r->s.size() < 2) return "";
  const std::vector<BindingRun> runs = binding_runs(*r);
  std::map<std::string, std::string> colours;
  for (const BindingRun& run : runs)
    if (!colours.count(run.actuator + run.limit))
      colours[run.actuator + run.limit] = run.actuator.empty() ? "#ccc" : palette(static_cast<int>(colours.size()));
  const std::string caption =
      "The time-optimal re-timing of the generator's path (timing: optimal, TOPP-RA, " + esc(r->torque_split) +
      " split): T = " + fmt(r->duration_s) + " s on the generator's path of " + fmt(r->path_time_s) + " s, " +
      std::to_string(r->s.size()) +
      " grid points. Top: the path speed s_dot at the grid points (s is the generator's time, so s_dot = 1 "
      "is its own timing). Bottom: on each grid interval, the actuator whose limit binds (the most loaded one "
      "at the interval's start, |u|/u_max or |rate|/v_max).";
  return figure_section("fig-timing", "Time-optimal timing: s_dot(s) and the binding actuator", caption,
                        sdot_plot(*r) + binding_band(*r, runs, colours) + binding_legend(runs, colours, r->duration_s) +
                            runs_table(runs));
}

}  // namespace tandem::report
