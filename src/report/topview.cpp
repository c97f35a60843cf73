// Top views: motion snapshots with the map slice (Pajak 2018 Figs. 4, 8) and the animated
// playback (inline JavaScript).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "report/figures.hpp"
#include "report/svg.hpp"

namespace tandem::report {
namespace {

using nlohmann::json;
using P2 = std::array<double, 2>;

const char* kRobotDash[] = {"", "7 4", "2 3", "9 3 2 3"};
const char* robot_dash(std::size_t i) { return kRobotDash[std::min<std::size_t>(i, 3)]; }

/// World (m, y up) to SVG pixels (y down).
struct View {
  double x0 = 0, y1 = 0, s = 100, pad = 20;
  int w = 800, h = 600;
  double px(double x) const { return (x - x0) * s + pad; }
  double py(double y) const { return (y1 - y) * s + pad; }
  std::string pt(double x, double y) const { return fmt(px(x), 6) + "," + fmt(py(y), 6); }
};

std::vector<P2> platform_corners(const RobotTrack& r, std::size_t k) {
  const double c = std::cos(r.theta[k]), s = std::sin(r.theta[k]);
  const double cy = std::cos(r.platform.yaw), sy = std::sin(r.platform.yaw);
  std::vector<P2> out;
  for (const auto& [a, b] : std::array<std::pair<double, double>, 4>{{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}}) {
    const double lx = r.platform.cx + cy * a * r.platform.hx - sy * b * r.platform.hy;
    const double ly = r.platform.cy + sy * a * r.platform.hx + cy * b * r.platform.hy;
    out.push_back({r.x[k] + c * lx - s * ly, r.y[k] + s * lx + c * ly});
  }
  return out;
}

/// Arm base (l0 ahead of the platform centre), then the end of each link.
std::vector<P2> arm_points(const RobotTrack& r, std::size_t k) {
  std::vector<P2> out;
  double x = r.x[k] + r.base_offset_m * std::cos(r.theta[k]), y = r.y[k] + r.base_offset_m * std::sin(r.theta[k]);
  double a = r.theta[k];
  out.push_back({x, y});
  for (int j = 0; j < r.joint_count(); ++j) {
    a += r.q[j][k];
    x += r.link_lengths_m[j] * std::cos(a);
    y += r.link_lengths_m[j] * std::sin(a);
    out.push_back({x, y});
  }
  return out;
}

std::array<P2, 2> beam_ends(const ReportData& d, std::size_t k) {
  const double c = std::cos(d.obj_phi[k]), s = std::sin(d.obj_phi[k]);
  const double mx = d.obj_x[k] + c * d.beam_offset_x - s * d.beam_offset_y;
  const double my = d.obj_y[k] + s * d.beam_offset_x + c * d.beam_offset_y;
  const double h = 0.5 * d.beam_length_m;
  return {P2{mx - h * c, my - h * s}, P2{mx + h * c, my + h * s}};
}

View make_view(const ReportData& d, int max_w, int max_h) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto add = [&](const P2& p) {
    x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]), y1 = std::max(y1, p[1]);
  };
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    for (const RobotTrack& r : d.robots) {
      for (const P2& p : platform_corners(r, k)) add(p);
      for (const P2& p : arm_points(r, k)) add(p);
    }
    for (const P2& p : beam_ends(d, k)) add(p);
  }
  const json& params = d.summary.at("parameters");
  if (params.contains("task") && params.at("task").contains("goal")) {
    const json& g = params.at("task").at("goal");
    if (g.is_array() && g.size() >= 2 && g[0].is_number() && g[1].is_number()) add({g[0].get<double>(), g[1].get<double>()});
  }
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

std::string polygon(const View& v, const std::vector<P2>& pts) {
  std::string s;
  for (const P2& p : pts) s += v.pt(p[0], p[1]) + " ";
  return s;
}

/// Grid, map slice and obstacles: what does not move.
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
  for (const MapSlice& m : d.maps) {
    o << "<g class=\"map\" data-name=\"" << esc(m.name) << "\" fill=\"#777\" fill-opacity=\"0.75\"><title>map "
      << esc(m.name) << " (" << esc(m.file) << "): occupied voxels with z in [" << fmt(m.z_lo) << ", " << fmt(m.z_hi)
      << "] m</title>\n";
    for (const auto& s : m.squares) {
      const double x = v.px(s[0] - 0.5 * s[2]), y = v.py(s[1] + 0.5 * s[2]), e = s[2] * v.s;
      if (x > v.w || y > v.h || x + e < 0 || y + e < 0) continue;
      o << "<rect class=\"voxel\" x=\"" << fmt(x, 6) << "\" y=\"" << fmt(y, 6) << "\" width=\"" << fmt(e, 4)
        << "\" height=\"" << fmt(e, 4) << "\"/>";
    }
    o << "\n</g>\n";
  }
  for (const Shape2& s : d.obstacles) {
    o << "<g class=\"obstacle\" data-name=\"" << esc(s.name) << "\" fill=\"#c9a27a\" stroke=\"#7a5230\" stroke-width=\"1\"><title>"
      << esc(s.name) << "</title>";
    if (s.kind == Shape2::Kind::kRect) {
      const Rect2& r = s.rect;
      const double c = std::cos(r.yaw), sn = std::sin(r.yaw);
      std::vector<P2> pts;
      for (const auto& [a, b] : std::array<std::pair<double, double>, 4>{{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}})
        pts.push_back({r.cx + c * a * r.hx - sn * b * r.hy, r.cy + sn * a * r.hx + c * b * r.hy});
      o << "<polygon points=\"" << polygon(v, pts) << "\"/>";
    } else if (s.kind == Shape2::Kind::kCircle) {
      o << "<circle cx=\"" << fmt(v.px(s.cx), 6) << "\" cy=\"" << fmt(v.py(s.cy), 6) << "\" r=\"" << fmt(s.r * v.s, 5) << "\"/>";
    } else {
      std::vector<P2> pts(s.polygon.begin(), s.polygon.end());
      o << "<polygon points=\"" << polygon(v, pts) << "\"/>";
    }
    o << "</g>\n";
  }
  return o.str();  // the caller closes the clip group
}

std::string paths_layer(const ReportData& d, const View& v) {
  std::ostringstream o;
  const std::size_t n = d.t.size(), step = std::max<std::size_t>(1, n / 1500);
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    std::string pts;
    for (std::size_t k = 0; k < n; k += step) pts += v.pt(d.robots[i].x[k], d.robots[i].y[k]) + " ";
    pts += v.pt(d.robots[i].x[n - 1], d.robots[i].y[n - 1]);
    o << "<polyline class=\"path\" fill=\"none\" stroke=\"#999\" stroke-width=\"1\"";
    if (*robot_dash(i)) o << " stroke-dasharray=\"" << robot_dash(i) << "\"";
    o << " points=\"" << pts << "\"><title>platform centre path of " << esc(d.robots[i].name) << "</title></polyline>\n";
  }
  std::string pts;
  for (std::size_t k = 0; k < n; k += step) pts += v.pt(d.obj_x[k], d.obj_y[k]) + " ";
  pts += v.pt(d.obj_x[n - 1], d.obj_y[n - 1]);
  o << "<polyline class=\"path\" fill=\"none\" stroke=\"#000\" stroke-width=\"1\" stroke-dasharray=\"1 3\" points=\""
    << pts << "\"><title>object frame O path</title></polyline>\n";
  const json& params = d.summary.at("parameters");
  if (params.contains("task") && params.at("task").contains("goal")) {
    const json& g = params.at("task").at("goal");
    if (g.is_array() && g.size() >= 2 && g[0].is_number() && g[1].is_number()) {
      const double x = v.px(g[0].get<double>()), y = v.py(g[1].get<double>());
      o << "<g class=\"goal\" stroke=\"#d62728\" stroke-width=\"2\"><line x1=\"" << fmt(x - 6, 6) << "\" y1=\"" << fmt(y - 6, 6)
        << "\" x2=\"" << fmt(x + 6, 6) << "\" y2=\"" << fmt(y + 6, 6) << "\"/><line x1=\"" << fmt(x - 6, 6) << "\" y1=\""
        << fmt(y + 6, 6) << "\" x2=\"" << fmt(x + 6, 6) << "\" y2=\"" << fmt(y - 6, 6)
        << "\"/><title>goal p_f</title></g>\n";
    }
  }
  return o.str();
}

std::string pose(const ReportData& d, const View& v, std::size_t k, const std::string& colour) {
  std::ostringstream o;
  o << "<g class=\"pose\" data-t=\"" << fmt(d.t[k], 6) << "\">";
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    const std::string dash = *robot_dash(i) ? std::string(" stroke-dasharray=\"") + robot_dash(i) + "\"" : "";
    o << "<polygon class=\"platform\" points=\"" << polygon(v, platform_corners(r, k)) << "\" fill=\"" << colour
      << "\" fill-opacity=\"0.08\" stroke=\"" << colour << "\" stroke-width=\"1.5\"" << dash << "/>";
    // heading tick from the centre
    const double hx = r.x[k] + 0.5 * r.platform.hx * std::cos(r.theta[k]), hy = r.y[k] + 0.5 * r.platform.hx * std::sin(r.theta[k]);
    o << "<line x1=\"" << fmt(v.px(r.x[k]), 6) << "\" y1=\"" << fmt(v.py(r.y[k]), 6) << "\" x2=\"" << fmt(v.px(hx), 6)
      << "\" y2=\"" << fmt(v.py(hy), 6) << "\" stroke=\"" << colour << "\" stroke-width=\"1\"/>";
    o << "<polyline class=\"arm\" fill=\"none\" points=\"" << polygon(v, arm_points(r, k)) << "\" stroke=\"" << colour
      << "\" stroke-width=\"2.5\" stroke-linejoin=\"round\"" << dash << "/>";
  }
  const auto b = beam_ends(d, k);
  o << "<line class=\"beam\" x1=\"" << fmt(v.px(b[0][0]), 6) << "\" y1=\"" << fmt(v.py(b[0][1]), 6) << "\" x2=\""
    << fmt(v.px(b[1][0]), 6) << "\" y2=\"" << fmt(v.py(b[1][1]), 6) << "\" stroke=\"" << colour
    << "\" stroke-width=\"5\" stroke-opacity=\"0.6\" stroke-linecap=\"round\"/>";
  o << "</g>\n";
  return o.str();
}

std::size_t index_at(const std::vector<double>& t, double time) {
  const auto it = std::lower_bound(t.begin(), t.end(), time);
  if (it == t.end()) return t.size() - 1;
  return static_cast<std::size_t>(it - t.begin());
}

std::string robot_legend(const ReportData& d) {
  std::ostringstream o;
  for (std::size_t i = 0; i < d.robots.size(); ++i)
    o << (i ? ", " : "") << esc(d.robots[i].name) << " " << (i == 0 ? "solid" : i == 1 ? "dashed" : "dotted");
  return o.str();
}

std::string compact(double v) { return fmt(v, 6); }

}  // namespace

std::string motion_figure(const ReportData& d) {
  const View v = make_view(d, 1300, 760);
  const double T = d.t.back() - d.t.front();
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"topview\" id=\"plot-motion\" width=\"" << v.w << "\" height=\""
    << v.h << "\" viewBox=\"0 0 " << v.w << ' ' << v.h << "\">\n";
  o << static_layer(d, v, "motion") << paths_layer(d, v);
  static const char* colours[] = {"#1f77b4", "#2ca02c", "#ff7f0e", "#d62728"};
  std::ostringstream legend;
  for (int p = 0; p < 4; ++p) {
    const std::size_t k = index_at(d.t, d.t.front() + T * p / 3.0);
    o << pose(d, v, k, colours[p]);
    legend << "<span class=\"swatch\" style=\"background:" << colours[p] << "\"></span>t = " << fmt(d.t[k], 4) << " s ";
  }
  o << "</g>\n</svg>\n";
  std::string caption = "Top view at the start, T/3, 2T/3 and the end (" + robot_legend(d) +
                        "). Platforms as their footprint with a heading tick, arms from l<sub>0</sub> ahead of the "
                        "platform centre, the beam as a thick segment; grey: platform centre paths, dotted: the "
                        "object frame path, red cross: the goal. Grid lines every 1 m (x to the right, y up).";
  if (!d.maps.empty()) {
    caption += " Grey squares: occupied map voxels with z in [" + fmt(d.maps.front().z_lo) + ", " + fmt(d.maps.front().z_hi) +
               "] m (the height band of the robots, arms and object).";
  }
  if (!d.obstacles.empty()) caption += " Brown: obstacles (projected on the ground).";
  return "<section class=\"figure\" id=\"fig-motion\">\n<h2>Motion (Pajak 2018 Figs. 4, 8)</h2>\n<p class=\"caption\">" +
         caption + "</p>\n<p class=\"legend\">" + legend.str() + "</p>\n" + o.str() + "</section>\n";
}

std::string playback_figure(const ReportData& d) {
  const View v = make_view(d, 1300, 700);
  const std::size_t n = d.t.size();
  const std::size_t step = (n + 1999) / 2000;
  std::vector<std::size_t> frames;
  for (std::size_t k = 0; k < n; k += step) frames.push_back(k);
  if (frames.back() != n - 1) frames.push_back(n - 1);
  auto list = [&](const std::vector<double>& values) {
    std::string s = "[";
    for (std::size_t f = 0; f < frames.size(); ++f) s += (f ? "," : "") + compact(values[frames[f]]);
    return s + "]";
  };
  std::ostringstream data;
  data << "{\"view\":{\"x0\":" << compact(v.x0) << ",\"y1\":" << compact(v.y1) << ",\"s\":" << compact(v.s)
       << ",\"pad\":" << v.pad << "},\"t\":" << list(d.t) << ",\"robots\":[";
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    data << (i ? "," : "") << "{\"name\":" << json(r.name).dump() << ",\"l0\":" << compact(r.base_offset_m)
         << ",\"links\":[";
    for (int k = 0; k < r.joint_count(); ++k) data << (k ? "," : "") << compact(r.link_lengths_m[k]);
    data << "],\"plat\":[" << compact(r.platform.cx) << "," << compact(r.platform.cy) << "," << compact(r.platform.hx)
         << "," << compact(r.platform.hy) << "," << compact(r.platform.yaw) << "],\"dash\":\"" << robot_dash(i)
         << "\",\"x\":" << list(r.x) << ",\"y\":" << list(r.y) << ",\"th\":" << list(r.theta) << ",\"q\":[";
    for (int k = 0; k < r.joint_count(); ++k) data << (k ? "," : "") << list(r.q[k]);
    data << "]}";
  }
  data << "],\"obj\":{\"len\":" << compact(d.beam_length_m) << ",\"ox\":" << compact(d.beam_offset_x)
       << ",\"oy\":" << compact(d.beam_offset_y) << ",\"x\":" << list(d.obj_x) << ",\"y\":" << list(d.obj_y)
       << ",\"phi\":" << list(d.obj_phi) << "}}";
  std::string json_text = data.str();
  // '<' only occurs inside JSON strings (names): escaped, no "</script>" or "<!--" can end the element.
  for (std::size_t p = json_text.find('<'); p != std::string::npos; p = json_text.find('<', p + 6))
    json_text.replace(p, 1, "\\u003c");

  std::ostringstream o;
  o << "<section class=\"figure\" id=\"fig-playback\">\n<h2>Playback</h2>\n<p class=\"caption\">The plan replayed in "
       "its own time (" << robot_legend(d) << "): platforms, arms and beam at each sample. "
    << frames.size() << " frames"
    << (step > 1 ? " (every " + std::to_string(step) + "th sample)" : std::string()) << ".</p>\n";
  o << "<div class=\"controls\"><button type=\"button\" id=\"pb-play\">Play</button> "
       "<input type=\"range\" id=\"pb-slider\" min=\"0\" max=\""
    << frames.size() - 1 << "\" value=\"0\" step=\"1\"> <span id=\"pb-time\">t = 0 s</span> "
    << "<label>speed <select id=\"pb-speed\"><option value=\"0.5\">0.5x</option><option value=\"1\" selected>1x</option>"
       "<option value=\"2\">2x</option><option value=\"4\">4x</option></select></label></div>\n";
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"topview\" id=\"pb-svg\" width=\"" << v.w << "\" height=\""
    << v.h << "\" viewBox=\"0 0 " << v.w << ' ' << v.h << "\">\n"
    << static_layer(d, v, "pb") << paths_layer(d, v) << "<g id=\"pb-dyn\"></g>\n</g>\n</svg>\n";
  o << "<script type=\"application/json\" id=\"pb-data\">" << json_text << "</script>\n";
  o << R"JS(<script>
(function () {
  "use strict";
  var D = JSON.parse(document.getElementById("pb-data").textContent);
  var NS = "http://www.w3.org/2000/svg";
  var dyn = document.getElementById("pb-dyn");
  var slider = document.getElementById("pb-slider");
  var button = document.getElementById("pb-play");
  var label = document.getElementById("pb-time");
  var speed = document.getElementById("pb-speed");
  var n = D.t.length;
  function px(x) { return (x - D.view.x0) * D.view.s + D.view.pad; }
  function py(y) { return (D.view.y1 - y) * D.view.s + D.view.pad; }
  function make(tag, attrs) {
    var e = document.createElementNS(NS, tag);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    dyn.appendChild(e);
    return e;
  }
  var colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
  var parts = D.robots.map(function (r, i) {
    var c = colours[i % colours.length];
    return {
      plat: make("polygon", {"class": "pb-platform", fill: c, "fill-opacity": "0.15", stroke: c, "stroke-width": "2", "stroke-dasharray": r.dash}),
      head: make("line", {stroke: c, "stroke-width": "1.5"}),
      arm: make("polyline", {"class": "pb-arm", fill: "none", stroke: c, "stroke-width": "3.5", "stroke-linejoin": "round", "stroke-dasharray": r.dash}),
      joints: make("g", {fill: c})
    };
  });
  var beam = make("line", {"class": "pb-beam", stroke: "#000", "stroke-width": "6", "stroke-opacity": "0.7", "stroke-linecap": "round"});
  var frame = 0;
  function draw(k) {
    frame = k;
    D.robots.forEach(function (r, i) {
      var x = r.x[k], y = r.y[k], th = r.th[k], c = Math.cos(th), s = Math.sin(th);
      var cy = Math.cos(r.plat[4]), sy = Math.sin(r.plat[4]);
      var pts = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(function (ab) {
        var lx = r.plat[0] + cy * ab[0] * r.plat[2] - sy * ab[1] * r.plat[3];
        var ly = r.plat[1] + sy * ab[0] * r.plat[2] + cy * ab[1] * r.plat[3];
        return px(x + c * lx - s * ly) + "," + py(y + s * lx + c * ly);
      });
      parts[i].plat.setAttribute("points", pts.join(" "));
      parts[i].head.setAttribute("x1", px(x)); parts[i].head.setAttribute("y1", py(y));
      parts[i].head.setAttribute("x2", px(x + 0.5 * r.plat[2] * c)); parts[i].head.setAttribute("y2", py(y + 0.5 * r.plat[2] * s));
      var ax = x + r.l0 * c, ay = y + r.l0 * s, a = th, arm = [px(ax) + "," + py(ay)];
      var joints = parts[i].joints;
      while (joints.firstChild) joints.removeChild(joints.firstChild);
      for (var j = 0; j < r.links.length; ++j) {
        var dot = document.createElementNS(NS, "circle");
        dot.setAttribute("cx", px(ax)); dot.setAttribute("cy", py(ay)); dot.setAttribute("r", "3");
        joints.appendChild(dot);
        a += r.q[j][k];
        ax += r.links[j] * Math.cos(a); ay += r.links[j] * Math.sin(a);
        arm.push(px(ax) + "," + py(ay));
      }
      parts[i].arm.setAttribute("points", arm.join(" "));
    });
    var o = D.obj, cp = Math.cos(o.phi[k]), sp = Math.sin(o.phi[k]);
    var mx = o.x[k] + cp * o.ox - sp * o.oy, my = o.y[k] + sp * o.ox + cp * o.oy, h = 0.5 * o.len;
    beam.setAttribute("x1", px(mx - h * cp)); beam.setAttribute("y1", py(my - h * sp));
    beam.setAttribute("x2", px(mx + h * cp)); beam.setAttribute("y2", py(my + h * sp));
    slider.value = k;
    label.textContent = "t = " + D.t[k].toFixed(2) + " s / " + D.t[n - 1].toFixed(2) + " s";
  }
  var playing = false, simTime = 0, last = null;
  function tick(now) {
    if (!playing) return;
    if (last !== null) simTime += (now - last) / 1000 * parseFloat(speed.value);
    last = now;
    var k = frame;
    while (k + 1 < n && D.t[k + 1] <= simTime) ++k;
    draw(k);
    if (k >= n - 1) { stop(); return; }
    window.requestAnimationFrame(tick);
  }
  function stop() { playing = false; last = null; button.textContent = "Play"; }
  button.addEventListener("click", function () {
    if (playing) { stop(); return; }
    if (frame >= n - 1) draw(0);
    simTime = D.t[frame];
    playing = true; last = null; button.textContent = "Pause";
    window.requestAnimationFrame(tick);
  });
  slider.addEventListener("input", function () {
    draw(parseInt(slider.value, 10));
    simTime = D.t[frame];
  });
  draw(0);
  document.getElementById("fig-playback").setAttribute("data-playback-ready", String(n));
})();
</script>
)JS";
  o << "</section>\n";
  return o.str();
}

}  // namespace tandem::report
