#pragma once
// Small SVG builders for the report: text escaping, number formatting and a line plot with
// horizontal limit lines and a legend.

#include <string>
#include <vector>

namespace tandem::report {

/// Escapes &, <, >, " and ' for HTML/SVG text and attribute values.
std::string esc(const std::string& text);

/// `v` with `digits` significant digits ("-" for NaN, "inf" for infinity).
std::string fmt(double v, int digits = 4);

/// A figure of the report: `<section class="figure" id="id">` with its title (escaped), its
/// caption (HTML) and its body.
std::string figure_section(const std::string& id, const std::string& title, const std::string& caption,
                           const std::string& body);

/// Colours of the report's series, cycled.
const std::string& palette(int k);

struct PlotSeries {
  std::string label, color;
  std::string dash;  ///< stroke-dasharray ("" = solid)
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;  ///< NaN values break the line
  double width = 1.6;
};

/// A horizontal line across the plot (a limit, a threshold).
struct HLine {
  double y = 0.0;
  std::string label, color, dash = "6 4";
  std::string css_class = "limit";
};

struct PlotSpec {
  std::string id, title, x_label, y_label;
  int width = 640, height = 300;
  std::vector<PlotSeries> series;
  std::vector<HLine> hlines;
  bool include_zero = false;  ///< the y range includes 0
};

/// An `<svg>` line plot. Long series are reduced to a min/max envelope per pixel column.
std::string line_plot(const PlotSpec& spec);

}  // namespace tandem::report
