// Top views: motion snapshots with the map slice (Pajak 2018 Figs. 4, 8) and the animated
// playback (inline JavaScript). Moving bodies are placed by kin::chain_frames; the playback's
// script transcribes the same function (playback.cpp), checked against it by
// tests/report/chromium_render_test.cpp.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "report/figures.hpp"
#include "report/svg.hpp"
#include "report/topview.hpp"

namespace tandem::report {
namespace {

const char* kRobotDash[] = {"", "7 4", "2 3", "9 3 2 3"};

std::vector<P2> placed(const kin::Frame2<double>& frame, const std::vector<P2>& points) {
  std::vector<P2> out;
  for (const P2& p : points) {
    const kin::Point2<double> w = frame.transform(p[0], p[1]);
    out.push_back({w.x, w.y});
  }
  return out;
}

/// Joint 1, the following joints, then the gripper.
std::vector<P2> arm_points(const kin::ChainFrames<double>& f) {
  std::vector<P2> out;
  for (int k = 0; k < f.joints; ++k) out.push_back({f.link[k].origin.x, f.link[k].origin.y});
  out.push_back({f.gripper.origin.x, f.gripper.origin.y});
  return out;
}

std::string polygon(const View& v, const std::vector<P2>& pts) {
  std::string s;
  for (const P2& p : pts) s += v.pt(p[0], p[1]) + " ";
  return s;
}

std::string segment(const View& v, const P2& a, const P2& b) {
  return "x1=\"" + fmt(v.px(a[0]), 6) + "\" y1=\"" + fmt(v.py(a[1]), 6) + "\" x2=\"" + fmt(v.px(b[0]), 6) + "\" y2=\"" +
         fmt(v.py(b[1]), 6) + "\"";
}

std::string map_layer(const MapSlice& m, const View& v) {
  std::ostringstream o;
  o << "<g class=\"map\" data-name=\"" << esc(m.name) << "\" fill=\"#777\" fill-opacity=\"0.75\"><title>map "
    << esc(m.name) << " (" << esc(m.file) << "): occupied voxels with z in [" << fmt(m.z_lo) << ", " << fmt(m.z_hi)
    << "] m</title>\n";
  const Eigen::Vector2d t = m.X_WM.translation().head<2>();
  const double yaw = std::atan2(m.X_WM.linear()(1, 0), m.X_WM.linear()(0, 0));
  const kin::Frame2<double> frame{{t.x(), t.y()}, yaw};
  for (const auto& s : m.squares) {
    const double h = 0.5 * s[2];
    if (m.axis_aligned) {
      const double x = v.px(t.x() + s[0] - h), y = v.py(t.y() + s[1] + h), e = s[2] * v.s;
      if (x > v.w || y > v.h || x + e < 0 || y + e < 0) continue;
      o << "<rect class=\"voxel\" x=\"" << fmt(x, 6) << "\" y=\"" << fmt(y, 6) << "\" width=\"" << fmt(e, 4)
        << "\" height=\"" << fmt(e, 4) << "\"/>";
    } else {
      const std::vector<P2> corners =
          placed(frame, {{s[0] + h, s[1] + h}, {s[0] - h, s[1] + h}, {s[0] - h, s[1] - h}, {s[0] + h, s[1] - h}});
      o << "<polygon class=\"voxel\" points=\"" << polygon(v, corners) << "\"/>";
    }
  }
  o << "\n</g>\n";
  return o.str();
}

/// The route's footprint at object pose p (x, y, phi): each element a capsule, drawn as a round-capped
/// segment as wide as the capsule.
std::string route_footprint(const View& v, const std::vector<FootprintElement>& elements, const Eigen::Vector3d& p) {
  const kin::Frame2<double> frame{{p.x(), p.y()}, p.z()};
  std::ostringstream o;
  o << "<g class=\"route-footprint\" stroke=\"#9467bd\" stroke-opacity=\"0.18\" stroke-linecap=\"round\">";
  for (const FootprintElement& e : elements) {
    const std::vector<P2> ends = placed(frame, {{e.p0_O.x(), e.p0_O.y()}, {e.p1_O.x(), e.p1_O.y()}});
    o << "<line " << segment(v, ends[0], ends[1]) << " stroke-width=\"" << fmt(2.0 * e.radius_m * v.s, 5)
      << "\"><title>" << esc(e.body) << " (route footprint, r = " << fmt(e.radius_m, 4) << " m)</title></line>";
  }
  o << "</g>\n";
  return o.str();
}

/// The route (orange polyline through its waypoints), the reference p_d the generator tracked
/// (purple), and the route's footprint at kRouteFootprints evenly spaced reference samples.
std::string route_layer(const ReportData& d, const View& v) {
  if (!d.route) return "";
  constexpr std::size_t kRouteFootprints = 6;
  const RouteDrawing& r = *d.route;
  std::ostringstream o;
  o << "<g class=\"route\">\n";
  const std::size_t n = r.reference.size();
  if (!r.footprint.empty() && n > 0)
    for (std::size_t j = 0; j < kRouteFootprints; ++j)
      o << route_footprint(v, r.footprint, r.reference[(n - 1) * j / (kRouteFootprints - 1)]);
  std::string ref;
  const std::size_t step = std::max<std::size_t>(1, n / 1500);
  for (std::size_t k = 0; k < n; k += step) ref += v.pt(r.reference[k].x(), r.reference[k].y()) + " ";
  if (n > 0) ref += v.pt(r.reference[n - 1].x(), r.reference[n - 1].y());
  o << "<polyline class=\"reference\" fill=\"none\" stroke=\"#9467bd\" stroke-width=\"1.5\" points=\"" << ref
    << "\"><title>reference p_d(t) of the object</title></polyline>\n";
  o << "<polyline class=\"route-line\" fill=\"none\" stroke=\"#ff7f0e\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\" points=\""
    << polygon(v, r.waypoints) << "\"><title>route: " << r.waypoints.size() << " waypoints</title></polyline>\n";
  for (const P2& w : r.waypoints)
    o << "<circle class=\"waypoint\" cx=\"" << fmt(v.px(w[0]), 6) << "\" cy=\"" << fmt(v.py(w[1]), 6)
      << "\" r=\"3\" fill=\"#ff7f0e\"/>";
  o << "\n</g>\n";
  return o.str();
}

}  // namespace

const char* robot_dash(std::size_t i) { return kRobotDash[std::min<std::size_t>(i, 3)]; }

std::vector<P2> platform_outline(const ReportData& d, std::size_t i, const kin::ChainFrames<double>& f) {
  return placed(f.platform, d.robots[i].footprint_P);
}

std::vector<P2> object_outline(const ReportData& d, const kin::ChainFrames<double>& leader) {
  return placed(leader.object, d.object_footprint_O);
}

View make_view(const ReportData& d, int max_w, int max_h) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto add = [&](const P2& p) {
    x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  };
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    for (std::size_t i = 0; i < d.robots.size(); ++i) {
      const kin::ChainFrames<double> f = d.frames(i, k);
      for (const P2& p : platform_outline(d, i, f)) add(p);
      for (const P2& p : arm_points(f)) add(p);
      add({f.object.origin.x, f.object.origin.y});
      if (i == 0)
        for (const P2& p : object_outline(d, f)) add(p);
    }
  }
  add({d.scene->task.goal.x(), d.scene->task.goal.y()});
  if (d.route)
    for (const P2& w : d.route->waypoints) add(w);
  const double m = 0.4;
  x0 -= m, x1 += m, y0 -= m, y1 += m;
  View v;
  v.pad = 24;
  v.s = std::min((max_w - 2 * v.pad) / (x1 - x0), (max_h - 2 * v.pad) / (y1 - y0));
  v.x0 = x0;
  v.y1 = y1;
  v.w = static_cast<int>(std::ceil((x1 - x0) * v.s + 2 * v.pad));
  v.h = static_cast<int>(std::ceil((y1 - y0) * v.s + 2 * v.pad));
  return v;
}

std::string static_layer(const ReportData& d, const View& v, const std::string& id) {
  std::ostringstream o;
  o << "<clipPath id=\"" << id << "-clip\"><rect x=\"0\" y=\"0\" width=\"" << v.w << "\" height=\"" << v.h
    << "\"/></clipPath>\n<g clip-path=\"url(#" << id << "-clip)\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << v.w << "\" height=\"" << v.h << "\" fill=\"#fff\"/>\n";
  // 1 m grid with labels
  const double wx0 = v.x0 - v.pad / v.s, wx1 = v.x0 + (v.w - v.pad) / v.s;
  const double wy1 = v.y1 + v.pad / v.s, wy0 = v.y1 - (v.h - v.pad) / v.s;
  o << "<g class=\"grid\" stroke=\"#eee\" font-size=\"10\" fill=\"#999\">\n";
  for (double x = std::ceil(wx0); x <= wx1; x += 1.0)
    o << "<line x1=\"" << fmt(v.px(x), 6) << "\" y1=\"0\" x2=\"" << fmt(v.px(x), 6) << "\" y2=\"" << v.h
      << "\"/><text stroke=\"none\" x=\"" << fmt(v.px(x) + 2, 6) << "\" y=\"" << v.h - 4 << "\">" << fmt(x) << "</text>\n";
  for (double y = std::ceil(wy0); y <= wy1; y += 1.0)
    o << "<line x1=\"0\" y1=\"" << fmt(v.py(y), 6) << "\" x2=\"" << v.w << "\" y2=\"" << fmt(v.py(y), 6)
      << "\"/><text stroke=\"none\" x=\"2\" y=\"" << fmt(v.py(y) - 2, 6) << "\">" << fmt(y) << "</text>\n";
  o << "</g>\n";
  for (const MapSlice& m : d.maps) o << map_layer(m, v);
  for (const Shape2& s : d.obstacles) {
    o << "<g class=\"obstacle\" data-name=\"" << esc(s.name) << "\" fill=\"#c9a27a\" stroke=\"#7a5230\" stroke-width=\"1\"><title>"
      << esc(s.name) << "</title>";
    if (s.circle) {
      o << "<circle cx=\"" << fmt(v.px(s.centre[0]), 6) << "\" cy=\"" << fmt(v.py(s.centre[1]), 6) << "\" r=\""
        << fmt(s.radius * v.s, 5) << "\"/>";
    } else {
      o << "<polygon points=\"" << polygon(v, s.polygon) << "\"/>";
    }
    o << "</g>\n";
  }
  return o.str();  // the caller closes the clip group
}

std::string paths_layer(const ReportData& d, const View& v) {
  std::ostringstream o;
  const std::size_t n = d.t.size(), step = std::max<std::size_t>(1, n / 1500);
  std::vector<std::size_t> picked;
  for (std::size_t k = 0; k < n; k += step) picked.push_back(k);
  if (picked.back() != n - 1) picked.push_back(n - 1);
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    std::string pts;
    for (std::size_t k : picked) pts += v.pt(d.robots[i].x[k], d.robots[i].y[k]) + " ";
    o << "<polyline class=\"path\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\"";
    if (*robot_dash(i)) o << " stroke-dasharray=\"" << robot_dash(i) << "\"";
    o << " points=\"" << pts << "\"><title>platform centre path of " << esc(d.robots[i].name()) << "</title></polyline>\n";
  }
  std::string pts;
  for (std::size_t k : picked) {
    const kin::Point2<double> p = d.frames(0, k).object.origin;
    pts += v.pt(p.x, p.y) + " ";
  }
  o << "<polyline class=\"path\" fill=\"none\" stroke=\"#000\" stroke-width=\"1\" stroke-dasharray=\"1 3\" points=\""
    << pts << "\"><title>object frame O path</title></polyline>\n";
  const double x = v.px(d.scene->task.goal.x()), y = v.py(d.scene->task.goal.y());
  o << "<g class=\"goal\" stroke=\"#d62728\" stroke-width=\"2\"><line x1=\"" << fmt(x - 6, 6) << "\" y1=\"" << fmt(y - 6, 6)
    << "\" x2=\"" << fmt(x + 6, 6) << "\" y2=\"" << fmt(y + 6, 6) << "\"/><line x1=\"" << fmt(x - 6, 6) << "\" y1=\""
    << fmt(y + 6, 6) << "\" x2=\"" << fmt(x + 6, 6) << "\" y2=\"" << fmt(y - 6, 6) << "\"/><title>goal p_f</title></g>\n";
  return o.str();
}

std::string pose(const ReportData& d, const View& v, std::size_t k, const std::string& colour) {
  std::ostringstream o;
  o << "<g class=\"pose\" data-t=\"" << fmt(d.t[k], 6) << "\">";
  kin::ChainFrames<double> leader;
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const kin::ChainFrames<double> f = d.frames(i, k);
    if (i == 0) leader = f;
    const std::string dash = *robot_dash(i) ? std::string(" stroke-dasharray=\"") + robot_dash(i) + "\"" : "";
    o << "<polygon class=\"platform\" points=\"" << polygon(v, platform_outline(d, i, f)) << "\" fill=\"" << colour
      << "\" fill-opacity=\"0.08\" stroke=\"" << colour << "\" stroke-width=\"1.5\"" << dash << "/>";
    const kin::Point2<double> tip = f.platform.transform(heading_tick_m(d.robots[i]), 0.0);
    o << "<line " << segment(v, {f.platform.origin.x, f.platform.origin.y}, {tip.x, tip.y}) << " stroke=\"" << colour
      << "\" stroke-width=\"1\"/>";
    o << "<polyline class=\"arm\" fill=\"none\" points=\"" << polygon(v, arm_points(f)) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2.5\" stroke-linejoin=\"round\"" << dash << "/>";
    if (d.object_footprint_O.empty())  // no object geometry: the virtual stick G -> O
      o << "<line class=\"stick\" " << segment(v, {f.gripper.origin.x, f.gripper.origin.y}, {f.object.origin.x, f.object.origin.y})
        << " stroke=\"" << colour << "\" stroke-width=\"4\" stroke-opacity=\"0.6\"/>";
  }
  if (!d.object_footprint_O.empty())
    o << "<polygon class=\"beam\" points=\"" << polygon(v, object_outline(d, leader)) << "\" fill=\"" << colour
      << "\" fill-opacity=\"0.6\" stroke=\"" << colour << "\" stroke-width=\"1\"/>";
  o << "</g>\n";
  return o.str();
}

double heading_tick_m(const RobotTrack& r) {
  double front = 0.0;
  for (const P2& p : r.footprint_P) front = std::max(front, p[0]);
  return 0.5 * front;
}

std::string robot_legend(const ReportData& d) {
  std::ostringstream o;
  for (std::size_t i = 0; i < d.robots.size(); ++i)
    o << (i ? ", " : "") << esc(d.robots[i].name()) << " " << (i == 0 ? "solid" : i == 1 ? "dashed" : "dotted");
  return o.str();
}

std::string motion_figure(const ReportData& d) {
  const View v = make_view(d, 1300, 760);
  const double T = d.t.back() - d.t.front();
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"topview\" id=\"plot-motion\" width=\"" << v.w << "\" height=\""
    << v.h << "\" viewBox=\"0 0 " << v.w << ' ' << v.h << "\">\n";
  o << static_layer(d, v, "motion") << route_layer(d, v) << paths_layer(d, v);
  static const char* colours[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#d62728"};
  std::ostringstream legend;
  for (int p = 0; p < 4; ++p) {
    const auto it = std::lower_bound(d.t.begin(), d.t.end(), d.t.front() + T * p / 3.0);
    const std::size_t k = it == d.t.end() ? d.t.size() - 1 : static_cast<std::size_t>(it - d.t.begin());
    o << pose(d, v, k, colours[p]);
    legend << "<span class=\"swatch\" style=\"background:" << colours[p] << "\"></span>t = " << fmt(d.t[k], 4) << " s ";
  }
  o << "</g>\n</svg>\n";
  std::string caption = "Top view at the start, T/3, 2T/3 and the end (" + robot_legend(d) +
                        "). Platforms and the object as the outline of their collision geometry on the ground, "
                        "with a heading tick; arms from joint 1 to the gripper; grey: platform centre paths, dotted: "
                        "the object frame path, red cross: the goal. Grid lines every 1 m (x to the right, y up).";
  if (!d.maps.empty()) {
    caption += " Grey squares: occupied map voxels with z in [" + fmt(d.maps.front().z_lo) + ", " + fmt(d.maps.front().z_hi) +
               "] m (the height band of the robots, arms and object).";
  }
  if (!d.obstacles.empty()) caption += " Brown: obstacles (their outline on the ground, rotations included).";
  if (d.route)
    caption += " Orange, dashed: the object's route through its " + std::to_string(d.route->waypoints.size()) +
               " waypoints; purple: the reference p_d(t) the generator tracked, with the route's conservative "
               "footprint (the discs and capsules the route planner kept clear) at six of its poses.";
  return "<section class=\"figure\" id=\"fig-motion\">\n<h2>Motion (Pajak 2018 Figs. 4, 8)</h2>\n<p class=\"caption\">" +
         caption + "</p>\n<p class=\"legend\">" + legend.str() + "</p>\n" + o.str() + "</section>\n";
}

}  // namespace tandem::report
