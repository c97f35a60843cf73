#pragma once
/// @file
/// The connected free regions of the formation's footprint space, on a grid of (x, y, phi): are
/// two object poses joined by some route? A sweep over a map asks this once per task, to draw
/// tasks whose start and goal lie in one region (and, for no_route tests, in different ones).
///
/// Grid states are the cell centres (x, y) times `headings` equally spaced phi. A state is free
/// when the footprint keeps min_clearance_m there; two neighbouring free states (one step in x,
/// y or phi, phi wrapping around) are joined when the straight motion between them keeps it too
/// (the route's continuous motion check, skipped where both clearances leave room for the whole
/// step). A chain of joined states is a route, so "connected" is never wrong; a passage narrower
/// than the grid can be missed, so "disconnected" means "not at this grid".
///
/// The other claim, "no route at clearance c", needs a grid labelled at c less
/// `separation_margin`: every pose of a route that keeps c (as the route planner's checks see it)
/// has its nearest grid state within `snap` of it (half a cell's diagonal plus the footprint's
/// reach times half a heading step), and the field's bound lies within `looseness` below a
/// 1-Lipschitz function of the footprint's pose (its 4-centre bound loses up to a field cell's
/// diagonal, its samples along a segment half a field cell), so those states, and the straight
/// motions between the consecutive ones, keep c - snap - looseness on the grid. A route's states
/// therefore never leave one region of that grid: different regions there mean no route.

#include <Eigen/Core>
#include <vector>

#include <tandem/route/footprint_field.hpp>

namespace tandem {

struct FreeRegionOptions {
  double cell_m = 0.1;          ///< grid step in x and y, m
  int headings = 72;            ///< grid steps in phi over a full turn (5 degrees)
  double min_clearance_m = 0.05;
};

class FreeRegions {
 public:
  /// Labels the regions inside `bounds_m` (x0, x1, y0, y1) of the object's position.
  /// @throws Error when the grid would hold more than 50 million states.
  FreeRegions(const FootprintField& field, const Eigen::Vector4d& bounds_m, const FreeRegionOptions& options);

  /// The region of the grid state nearest to `pose`, or -1 when that state is not free (or
  /// outside the bounds).
  int region_of(const Eigen::Vector3d& pose) const;
  /// Both poses' nearest grid states are free and in the same region.
  bool connected(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  /// What a grid labelled at clearance c - this (the same cell and headings) needs so that
  /// different regions mean no route keeps clearance c in `field` (the file comment), m.
  static double separation_margin(const FootprintField& field, const FreeRegionOptions& options);

  long free_states() const { return free_states_; }
  long region_count() const { return region_count_; }
  long grid_states() const { return static_cast<long>(label_.size()); }
  double build_time_s() const { return build_time_s_; }

 private:
  long index(int ix, int iy, int ih) const { return (static_cast<long>(ih) * ny_ + iy) * nx_ + ix; }
  Eigen::Vector3d pose(int ix, int iy, int ih) const;

  Eigen::Vector4d bounds_m_;
  FreeRegionOptions options_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> label_;  ///< region per state, -1 when not free
  long free_states_ = 0;
  long region_count_ = 0;
  double build_time_s_ = 0.0;
};

}  // namespace tandem
