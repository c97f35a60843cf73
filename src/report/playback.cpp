// The animated playback: the plan's samples (at most 2000 frames) embedded as JSON, drawn by an
// inline script. The script's `chainFrames` transcribes kin::chain_frames
// (src/kinematics/planar_kinematics.hpp) line by line; it is exposed as
// `window.tandemPlayback.frames(robot, frame)` so that tests/report/chromium_render_test.cpp can
// compare it with the C++ frames in headless Chromium.

#include <sstream>

#include <nlohmann/json.hpp>

#include "report/figures.hpp"
#include "report/topview.hpp"

namespace tandem::report {
namespace {

using nlohmann::json;

json points(const std::vector<P2>& polygon) {
  json list = json::array();
  for (const P2& p : polygon) list.push_back({p[0], p[1]});
  return list;
}

/// The playback's data: numbers at full precision (they are the plan's samples, not rounded).
json playback_data(const ReportData& d, const View& v, const std::vector<std::size_t>& frames) {
  auto series = [&](const std::vector<double>& values) {
    json list = json::array();
    for (std::size_t k : frames) list.push_back(values[k]);
    return list;
  };
  json robots = json::array();
  for (std::size_t i = 0; i < d.robots.size(); ++i) {
    const RobotTrack& r = d.robots[i];
    const RobotModel& m = *r.model;
    json links = json::array(), q = json::array();
    for (const LinkModel& l : m.arm.links) links.push_back(l.length_m);
    for (int k = 0; k < r.joint_count(); ++k) q.push_back(series(r.q[k]));
    robots.push_back({{"name", r.name()}, {"l0", m.arm.base_offset_m}, {"links", links},
                      {"grasp", {m.grasp.x_m, m.grasp.y_m, m.grasp.phi_rad}}, {"foot", points(r.footprint_P)},
                      {"tick", heading_tick_m(r)}, {"dash", robot_dash(i)}, {"x", series(r.x)}, {"y", series(r.y)},
                      {"th", series(r.theta)}, {"q", q}});
  }
  json t = series(d.t);
  return {{"view", {{"x0", v.x0}, {"y1", v.y1}, {"s", v.s}, {"pad", v.pad}}},
          {"sample", frames},
          {"t", t},
          {"robots", robots},
          {"object", {{"foot", points(d.object_footprint_O)}}}};
}

constexpr const char* kScript = R"JS(<script>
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
  // A planar frame {x, y, h}: the point (a, b) of the frame in the world.
  function transform(f, a, b) {
    var c = Math.cos(f.h), s = Math.sin(f.h);
    return {x: f.x + c * a - s * b, y: f.y + s * a + c * b};
  }
  // kin::chain_frames: platform P, links L_k (at their joints), gripper G, object O.
  function chainFrames(i, k) {
    var r = D.robots[i];
    var f = {platform: {x: r.x[k], y: r.y[k], h: r.th[k]}, links: []};
    var joint = transform(f.platform, r.l0, 0.0), heading = r.th[k];
    for (var j = 0; j < r.links.length; ++j) {
      heading = heading + r.q[j][k];
      f.links.push({x: joint.x, y: joint.y, h: heading});
      joint = {x: joint.x + r.links[j] * Math.cos(heading), y: joint.y + r.links[j] * Math.sin(heading)};
    }
    f.gripper = {x: joint.x, y: joint.y, h: heading};
    var o = transform(f.gripper, r.grasp[0], r.grasp[1]);
    f.object = {x: o.x, y: o.y, h: heading + r.grasp[2]};
    return f;
  }
  function placed(f, polygon) {
    return polygon.map(function (p) { var w = transform(f, p[0], p[1]); return px(w.x) + "," + py(w.y); }).join(" ");
  }
  function make(parent, tag, attrs) {
    var e = document.createElementNS(NS, tag);
    for (var a in attrs) e.setAttribute(a, attrs[a]);
    parent.appendChild(e);
    return e;
  }
  var colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];
  var parts = D.robots.map(function (r, i) {
    var c = colours[i % colours.length];
    var p = {
      plat: make(dyn, "polygon", {"class": "pb-platform", fill: c, "fill-opacity": "0.15", stroke: c, "stroke-width": "2", "stroke-dasharray": r.dash}),
      head: make(dyn, "line", {stroke: c, "stroke-width": "1.5"}),
      arm: make(dyn, "polyline", {"class": "pb-arm", fill: "none", stroke: c, "stroke-width": "3.5", "stroke-linejoin": "round", "stroke-dasharray": r.dash}),
      joints: r.links.map(function () { return make(dyn, "circle", {r: "3", fill: c}); })
    };
    if (!D.object.foot.length) p.stick = make(dyn, "line", {"class": "pb-stick", stroke: "#000", "stroke-width": "5", "stroke-opacity": "0.6"});
    return p;
  });
  var beam = D.object.foot.length ? make(dyn, "polygon", {"class": "pb-beam", fill: "#000", "fill-opacity": "0.6", stroke: "#000", "stroke-width": "1"}) : null;
  var frame = 0;
  function draw(k) {
    frame = k;
    var leader = null;
    D.robots.forEach(function (r, i) {
      var f = chainFrames(i, k), p = parts[i];
      if (i === 0) leader = f;
      p.plat.setAttribute("points", placed(f.platform, r.foot));
      var tip = transform(f.platform, r.tick, 0.0);
      p.head.setAttribute("x1", px(f.platform.x)); p.head.setAttribute("y1", py(f.platform.y));
      p.head.setAttribute("x2", px(tip.x)); p.head.setAttribute("y2", py(tip.y));
      var arm = f.links.map(function (l) { return px(l.x) + "," + py(l.y); });
      arm.push(px(f.gripper.x) + "," + py(f.gripper.y));
      p.arm.setAttribute("points", arm.join(" "));
      f.links.forEach(function (l, j) { p.joints[j].setAttribute("cx", px(l.x)); p.joints[j].setAttribute("cy", py(l.y)); });
      if (p.stick) {
        p.stick.setAttribute("x1", px(f.gripper.x)); p.stick.setAttribute("y1", py(f.gripper.y));
        p.stick.setAttribute("x2", px(f.object.x)); p.stick.setAttribute("y2", py(f.object.y));
      }
    });
    if (beam) beam.setAttribute("points", placed(leader.object, D.object.foot));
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
  window.tandemPlayback = {frames: chainFrames, sample: D.sample};
  draw(0);
  document.getElementById("fig-playback").setAttribute("data-playback-ready", String(n));
})();
</script>
)JS";

}  // namespace

std::string playback_figure(const ReportData& d) {
  const View v = make_view(d, 1300, 700);
  const std::size_t n = d.t.size();
  const std::size_t step = (n + 1999) / 2000;
  std::vector<std::size_t> frames;
  for (std::size_t k = 0; k < n; k += step) frames.push_back(k);
  if (frames.back() != n - 1) frames.push_back(n - 1);
  std::string json_text = playback_data(d, v, frames).dump();
  // '<' only occurs inside JSON strings (names): escaped, no "</script>" or "<!--" can end the element.
  for (std::size_t p = json_text.find('<'); p != std::string::npos; p = json_text.find('<', p + 6))
    json_text.replace(p, 1, "\\u003c");

  std::ostringstream o;
  o << "<section class=\"figure\" id=\"fig-playback\">\n<h2>Playback</h2>\n<p class=\"caption\">The plan replayed in "
       "its own time (" << robot_legend(d) << "): platforms, arms and the object at each sample. "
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
  o << "<script type=\"application/json\" id=\"pb-data\">" << json_text << "</script>\n" << kScript;
  o << "</section>\n";
  return o.str();
}

}  // namespace tandem::report
