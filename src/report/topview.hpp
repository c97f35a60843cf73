#pragma once
// Pieces shared by the two top views (topview.cpp: the motion figure; playback.cpp: the animated
// playback): the world-to-pixel view, the static layer (grid, map slice, obstacles), the paths.

#include <string>
#include <vector>

#include "report/report_data.hpp"
#include "report/svg.hpp"

namespace tandem::report {

/// World (m, y up) to SVG pixels (y down).
struct View {
  double x0 = 0, y1 = 0, s = 100, pad = 20;
  int w = 800, h = 600;
  double px(double x) const { return (x - x0) * s + pad; }
  double py(double y) const { return (y1 - y) * s + pad; }
  std::string pt(double x, double y) const { return fmt(px(x), 6) + "," + fmt(py(y), 6); }
};

/// A view of at most max_w x max_h pixels holding every body at every sample and the goal.
View make_view(const ReportData& d, int max_w, int max_h);
/// Background, 1 m grid, map slice and obstacles, inside an open clip group the caller closes.
std::string static_layer(const ReportData& d, const View& v, const std::string& id);
/// Platform centre paths, the object frame path and the goal.
std::string paths_layer(const ReportData& d, const View& v);

const char* robot_dash(std::size_t robot);
std::string robot_legend(const ReportData& d);
/// Length of the heading tick drawn from the platform origin: half its outline's front.
double heading_tick_m(const RobotTrack& robot);
/// Outlines in the world: robot i's platform in frames f, the object placed by the leader's f.
std::vector<P2> platform_outline(const ReportData& d, std::size_t i, const kin::ChainFrames<double>& f);
std::vector<P2> object_outline(const ReportData& d, const kin::ChainFrames<double>& leader);

}  // namespace tandem::report
