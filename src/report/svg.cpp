#include "report/svg.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

namespace tandem::report {
namespace {

double nice_step(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  void settle() {
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double d = std::max(1e-3, 0.05 * std::abs(hi));
      lo -= d, hi += d;
    }
  }
};

/// Indices to draw: all when short, else per pixel column the first, min, max and last point.
std::vector<std::size_t> reduce(const std::vector<double>& x, const std::vector<double>& y, double x0, double x1,
                                int columns) {
  std::vector<std::size_t> keep;
  const std::size_t n = std::min(x.size(), y.size());
  if (n <= static_cast<std::size_t>(3 * columns)) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  long current = std::numeric_limits<long>::min();
  std::size_t first = 0, lo = 0, hi = 0, last = 0;
  auto flush = [&] {
    std::array<std::size_t, 4> idx = {first, lo, hi, last};
    std::sort(idx.begin(), idx.end());
    for (std::size_t k = 0; k < 4; ++k)
      if (keep.empty() || keep.back() != idx[k]) keep.push_back(idx[k]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const long col = static_cast<long>(std::floor((x[i] - x0) / (x1 - x0) * columns));
    if (!std::isfinite(y[i])) {  // keep breaks
      if (current != std::numeric_limits<long>::min()) flush();
      current = std::numeric_limits<long>::min();
      keep.push_back(i);
      continue;
    }
    if (col != current) {
      if (current != std::numeric_limits<long>::min()) flush();
      current = col;
      first = lo = hi = last = i;
    } else {
      last = i;
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
    }
  }
  if (current != std::numeric_limits<long>::min()) flush();
  return keep;
}

}  // namespace

std::string esc(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fmt(double v, int digits) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  if (buffer[0] == '-' && std::strtod(buffer, nullptr) == 0.0) return buffer + 1;  // no "-0"
  return buffer;
}

std::string figure_section(const std::string& id, const std::string& title, const std::string& caption,
                           const std::string& body) {
  std::ostringstream o;
  o << "<section class=\"figure\" id=\"" << id << "\">\n<h2>" << esc(title) << "</h2>\n<p class=\"caption\">"
    << caption << "</p>\n"
    << body << "</section>\n";
  return o.str();
}

const std::string& palette(int k) {
  static const std::vector<std::string> colours = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                   "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return colours[static_cast<std::size_t>(k) % colours.size()];
}

std::string line_plot(const PlotSpec& spec) {
  const int W = spec.width, H = spec.height;
  const double left = 64, right = 16, top = 30, legend_h = 22;
  const double bottom = 40 + legend_h;
  const double pw = W - left - right, ph = H - top - bottom;
  Range xr, yr;
  for (const PlotSeries& s : spec.series) {
    for (double v : *s.x) xr.add(v);
    for (double v : *s.y) yr.add(v);
  }
  for (const HLine& h : spec.hlines) yr.add(h.y);
  if (spec.include_zero) yr.add(0.0);
  xr.settle();
  yr.settle();
  const double pad = 0.04 * (yr.hi - yr.lo);
  yr.lo -= pad, yr.hi += pad;
  auto X = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto Y = [&](double y) { return top + (yr.hi - y) / (yr.hi - yr.lo) * ph; };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" id=\"" << esc(spec.id) << "\" width=\"" << W
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << esc(spec.title)
    << "\">\n";
  o << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"#fff\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"18\" text-anchor=\"middle\" class=\"ptitle\">" << esc(spec.title) << "</text>\n";
  // grid and ticks
  o << "<g class=\"grid\" font-size=\"11\" fill=\"#444\">\n";
  const double xs = nice_step(xr.hi - xr.lo, 8), ys = nice_step(yr.hi - yr.lo, 6);
  for (double v = std::ceil(xr.lo / xs) * xs; v <= xr.hi + 1e-9 * xs; v += xs) {
    const double x = X(v);
    o << "<line x1=\"" << fmt(x, 6) << "\" y1=\"" << top << "\" x2=\"" << fmt(x, 6) << "\" y2=\"" << top + ph
      << "\" stroke=\"#e6e6e6\"/><text x=\"" << fmt(x, 6) << "\" y=\"" << top + ph + 14
      << "\" text-anchor=\"middle\">" << fmt(std::abs(v) < 1e-9 * xs ? 0.0 : v, 4) << "</text>\n";
  }
  for (double v = std::ceil(yr.lo / ys) * ys; v <= yr.hi + 1e-9 * ys; v += ys) {
    const double y = Y(v);
    o << "<line x1=\"" << left << "\" y1=\"" << fmt(y, 6) << "\" x2=\"" << left + pw << "\" y2=\"" << fmt(y, 6)
      << "\" stroke=\"#e6e6e6\"/><text x=\"" << left - 6 << "\" y=\"" << fmt(y + 4, 6) << "\" text-anchor=\"end\">"
      << fmt(std::abs(v) < 1e-9 * ys ? 0.0 : v, 4) << "</text>\n";
  }
  o << "</g>\n";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#888\"/>\n";
  o << "<text x=\"" << left + pw / 2 << "\" y=\"" << top + ph + 32 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << esc(spec.x_label) << "</text>\n";
  o << "<text transform=\"translate(14," << top + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">"
    << esc(spec.y_label) << "</text>\n";
  // limit lines
  for (const HLine& h : spec.hlines) {
    if (!std::isfinite(h.y)) continue;
    o << "<line class=\"" << esc(h.css_class) << "\" data-value=\"" << fmt(h.y, 8) << "\" x1=\"" << left << "\" y1=\""
      << fmt(Y(h.y), 6) << "\" x2=\"" << left + pw << "\" y2=\"" << fmt(Y(h.y), 6) << "\" stroke=\"" << esc(h.color)
      << "\" stroke-width=\"1.2\" stroke-dasharray=\"" << esc(h.dash) << "\"><title>" << esc(h.label) << " = "
      << fmt(h.y) << "</title></line>\n";
  }
  // series
  o << "<clipPath id=\"" << esc(spec.id) << "-clip\"><rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw
    << "\" height=\"" << ph << "\"/></clipPath>\n";
  o << "<g clip-path=\"url(#" << esc(spec.id) << "-clip)\">\n";
  for (const PlotSeries& s : spec.series) {
    const std::vector<std::size_t> idx = reduce(*s.x, *s.y, xr.lo, xr.hi, static_cast<int>(pw));
    std::string points;
    auto flush = [&] {
      if (points.empty()) return;
      o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << esc(s.color) << "\" stroke-width=\"" << s.width << "\"";
      if (!s.dash.empty()) o << " stroke-dasharray=\"" << esc(s.dash) << "\"";
      o << " points=\"" << points << "\"><title>" << esc(s.label) << "</title></polyline>\n";
      points.clear();
    };
    for (std::size_t i : idx) {
      const double y = (*s.y)[i];
      if (!std::isfinite(y)) {
        flush();
        continue;
      }
      points += fmt(X((*s.x)[i]), 6) + "," + fmt(Y(y), 6) + " ";
    }
    flush();
  }
  o << "</g>\n";
  // legend: series, then distinct limit labels
  std::ostringstream legend;
  double lx = left;
  const double ly = H - 12;
  auto entry = [&](const std::string& label, const std::string& colour, const std::string& dash) {
    legend << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 22 << "\" y2=\"" << ly - 4
           << "\" stroke=\"" << esc(colour) << "\" stroke-width=\"2\"";
    if (!dash.empty()) legend << " stroke-dasharray=\"" << esc(dash) << "\"";
    legend << "/><text x=\"" << lx + 26 << "\" y=\"" << ly << "\" font-size=\"11\">" << esc(label) << "</text>";
    lx += 34 + 6.2 * static_cast<double>(label.size());
  };
  for (const PlotSeries& s : spec.series) entry(s.label, s.color, s.dash);
  std::set<std::string> seen;
  for (const HLine& h : spec.hlines)
    if (std::isfinite(h.y) && !h.label.empty() && seen.insert(h.label).second) entry(h.label, h.color, h.dash);
  o << "<g class=\"legend\">" << legend.str() << "</g>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace tandem::report
