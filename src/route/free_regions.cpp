// Connected free regions of the footprint space on an (x, y, phi) grid (free_regions.hpp).

#include <tandem/route/free_regions.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include <tandem/core/error.hpp>

#include "route/route_parts.hpp"

namespace tandem {
namespace {

constexpr long kMaxStates = 50000000;

/// Union-find with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

Eigen::Vector3d FreeRegions::pose(int ix, int iy, int ih) const {
  return {bounds_m_[0] + (ix + 0.5) * options_.cell_m, bounds_m_[2] + (iy + 0.5) * options_.cell_m,
          -M_PI + (2.0 * M_PI * ih) / options_.headings};
}

FreeRegions::FreeRegions(const FootprintField& field, const Eigen::Vector4d& bounds_m, const FreeRegionOptions& options)
    : bounds_m_(bounds_m), options_(options) {
  const auto t0 = std::chrono::steady_clock::now();
  throw_unless(options.cell_m > 0.0 && options.headings >= 3, "free regions: expected cell_m > 0 and headings >= 3");
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds_m[1] - bounds_m[0]) / options.cell_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds_m[3] - bounds_m[2]) / options.cell_m)));
  const double states = static_cast<double>(nx_) * ny_ * options.headings;
  throw_unless(states <= kMaxStates, "free regions: " + std::to_string(static_cast<long>(states)) +
                                         " grid states, expected at most 50 million (a coarser cell_m or fewer headings)");
  const Footprint& fp = field.footprint();
  const double step_xy = options.cell_m, step_phi = fp.reach_m * 2.0 * M_PI / options.headings;
  const double room = options.min_clearance_m + 0.5 * std::max(step_xy, step_phi);  // enough to skip the motion check
  std::vector<float> clearance(static_cast<size_t>(states));
  for (int ih = 0; ih < options.headings; ++ih)
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix)
        clearance[index(ix, iy, ih)] = field.clear(pose(ix, iy, ih), options.min_clearance_m)  // fails fast in walls
                                           ? static_cast<float>(field.clearance(pose(ix, iy, ih), room))
                                           : -1.0f;

  const route_detail::StateChecker checker{field, options.min_clearance_m};
  DisjointSets sets(clearance.size());
  const auto join_if_clear = [&](long a, long b, const Eigen::Vector3d& pa, const Eigen::Vector3d& pb, double step) {
    if (clearance[a] < options.min_clearance_m || clearance[b] < options.min_clearance_m) return;
    const double half = 0.5 * step;  // every pose of the step is within half of it from one end
    if (std::min(clearance[a], clearance[b]) - half >= options.min_clearance_m || route_detail::motion_clear(checker, pa, pb))
      sets.join(static_cast<int>(a), static_cast<int>(b));
  };
  for (int ih = 0; ih < options.headings; ++ih)
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const long s = index(ix, iy, ih);
        if (clearance[s] < options.min_clearance_m) continue;
        const Eigen::Vector3d p = pose(ix, iy, ih);
        if (ix + 1 < nx_) join_if_clear(s, index(ix + 1, iy, ih), p, pose(ix + 1, iy, ih), step_xy);
        if (iy + 1 < ny_) join_if_clear(s, index(ix, iy + 1, ih), p, pose(ix, iy + 1, ih), step_xy);
        Eigen::Vector3d next = pose(ix, iy, (ih + 1) % options.headings);
        next.z() = p.z() + 2.0 * M_PI / options.headings;  // across -pi: the short way round
        join_if_clear(s, index(ix, iy, (ih + 1) % options.headings), p, next, step_phi);
      }
  label_.assign(clearance.size(), -1);
  std::vector<int> region_of_root(clearance.size(), -1);
  for (size_t s = 0; s < clearance.size(); ++s) {
    if (clearance[s] < options.min_clearance_m) continue;
    ++free_states_;
    int& region = region_of_root[sets.find(static_cast<int>(s))];
    if (region < 0) region = static_cast<int>(region_count_++);
    label_[s] = region;
  }
  build_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double FreeRegions::separation_margin(const FootprintField& field, const FreeRegionOptions& options) {
  // A pose's nearest grid state: x and y within half a cell (floor), phi within half a step (lround).
  const double snap = options.cell_m * std::sqrt(0.5) + field.footprint().reach_m * M_PI / options.headings;
  // FootprintField's bound: the best of four surrounding centres loses up to 2 x half the
  // field cell's diagonal against the distance to the occupied centres, the samples along a
  // segment half their spacing (at most a field cell).
  double cell = 0.0;
  for (int layer = 0; layer < field.layer_count(); ++layer) cell = std::max(cell, field.layer(layer).cell_m);
  const double looseness = cell * std::sqrt(2.0) + 0.5 * cell;
  return snap + looseness;
}

int FreeRegions::region_of(const Eigen::Vector3d& p) const {
  const int ix = static_cast<int>(std::floor((p.x() - bounds_m_[0]) / options_.cell_m));
  const int iy = static_cast<int>(std::floor((p.y() - bounds_m_[2]) / options_.cell_m));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return -1;
  const double turns = (p.z() + M_PI) / (2.0 * M_PI) * options_.headings;
  const int ih = static_cast<int>(std::lround(turns)) % options_.headings;
  return label_[index(ix, iy, (ih + options_.headings) % options_.headings)];
}

bool FreeRegions::connected(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const int ra = region_of(a);
  return ra >= 0 && ra == region_of(b);
}

}  // namespace tandem
