// Moving pairs through round covers (see geometry/sphere_pairs.hpp).

#include "geometry/sphere_pairs.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <tuple>

#include "geometry/sphere_set.hpp"

namespace tandem::geometry_detail {
namespace {

// The clusters of a cover: elements grouped by the cell of a grid of edge `cell` that holds
// their centre; one bounding sphere per occupied cell (widened by 1e-12 against rounding).
void cluster_elements(RoundCover& cover, double cell) {
  cover.clusters = cluster_by_cell(
      cover.elements, cell, [](const RoundElement& e) { return Eigen::Vector3d(0.5 * (e.a_G + e.b_G)); },
      [](const RoundElement& e) { return std::array<Eigen::Vector3d, 2>{e.a_G, e.b_G}; },
      [](const RoundElement& e) { return e.radius; });
  for (CoverCluster& c : cover.clusters) c.radius *= 1.0 + 1e-12;
  Eigen::AlignedBox3d box;
  for (const CoverCluster& c : cover.clusters) box.extend(c.centre_G);
  cover.centre_G = box.center();
  for (const CoverCluster& c : cover.clusters)
    cover.radius = std::max(cover.radius, (c.centre_G - cover.centre_G).norm() + c.radius);
  cover.radius *= 1.0 + 1e-12;
  for (const RoundElement& e : cover.elements)
    cover.core_reach = std::max({cover.core_reach, (e.a_G - cover.centre_G).norm(), (e.b_G - cover.centre_G).norm()});
  cover.core_reach *= 1.0 + 1e-12;
  cover.element_reach.assign(cover.elements.size(), 0.0);
  for (const CoverCluster& c : cover.clusters)
    for (int k = c.begin; k < c.end; ++k) {
      const RoundElement& e = cover.elements[k];
      cover.element_reach[k] = std::max((e.a_G - c.centre_G).norm(), (e.b_G - c.centre_G).norm()) + e.radius;
    }
}

// The margin by which cover_distance's element bound must clear the best distance before an
// element is skipped: far above the rounding of the bound and of the element distance it
// bounds (1e-15 m for scenes of metres), so a skipped element could not have been the answer.
constexpr double kElementBoundMargin = 1e-9;

// Closest points of two element cores (points or segments) and their squared distance.
double closest_core_points(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, bool a_point,
                           const Eigen::Vector3d& b0, const Eigen::Vector3d& b1, bool b_point,
                           Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  const auto on_segment = [](const Eigen::Vector3d& p, const Eigen::Vector3d& s0, const Eigen::Vector3d& s1) {
    const Eigen::Vector3d d = s1 - s0;
    const double t = std::clamp((p - s0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return Eigen::Vector3d(s0 + t * d);
  };
  if (a_point && b_point) {
    pa = a0;
    pb = b0;
  } else if (b_point) {
    pa = on_segment(b0, a0, a1);
    pb = b0;
  } else if (a_point) {
    pa = a0;
    pb = on_segment(a0, b0, b1);
  } else {
    const Witness w = segment_segment_distance(a0, a1, b0, b1);
    pa = w.p_FA;
    pb = w.p_FB;
  }
  return (pb - pa).squaredNorm();
}

}  // namespace

RoundCover make_round_cover(const BodyGeometry& g, double cell_m) {
  RoundCover cover;
  const GeometrySpec& spec = g.spec;
  if (spec.type == GeometrySpec::Type::kSphere || spec.type == GeometrySpec::Type::kCapsule) {
    cover.exact = true;
    cover.elements.push_back({g.proxy_G.p0_F, g.proxy_G.p1_F, g.proxy_G.radius});
  } else {
    for (const CoverSphere& s : cover_spheres(g, cell_m)) {
      cover.elements.push_back({s.c_G, s.c_G, s.radius});
      cover.max_sphere_radius_m = std::max(cover.max_sphere_radius_m, s.radius);
    }
  }
  cluster_elements(cover, 4.0 * cell_m);
  static std::atomic<std::uint64_t> next_id{1};
  cover.id = next_id.fetch_add(1, std::memory_order_relaxed);
  return cover;
}

namespace {

// The search of cover_distance, everything in A's frame (X_AB). `lowest`: the smallest cluster
// bound computed, a lower bound of every element distance when no cluster pair is a candidate.
std::optional<CoverWitness> cover_search(const RoundCover& a, const Eigen::Isometry3d& X_WA, const RoundCover& b,
                                         const Eigen::Isometry3d& X_AB, double seed_m, CoverPairWorkspace& ws,
                                         double& lowest) {
  lowest = std::numeric_limits<double>::infinity();
  ws.centres_WB.resize(b.clusters.size());
  for (std::size_t j = 0; j < b.clusters.size(); ++j) ws.centres_WB[j] = apply_pose(X_AB, b.clusters[j].centre_G);
  // B's clusters against A's sphere first: a cluster bounded beyond the seed by the margin is
  // beyond it against every cluster of A (the triangle inequality), so leaving it out leaves
  // the candidates, and their order, as they were.
  ws.columns.clear();
  for (int j = 0; j < static_cast<int>(b.clusters.size()); ++j) {
    if (a.clusters.size() > 1) {
      const double column = (a.centre_G - ws.centres_WB[j]).norm() - a.radius - b.clusters[j].radius;
      if (column - kElementBoundMargin >= seed_m) {
        lowest = std::min(lowest, column);
        continue;
      }
    }
    ws.columns.push_back(j);
  }
  ws.candidates.clear();
  for (int i = 0; i < static_cast<int>(a.clusters.size()); ++i)
    for (const int j : ws.columns) {
      const double bound = (a.clusters[i].centre_G - ws.centres_WB[j]).norm() - a.clusters[i].radius - b.clusters[j].radius;
      lowest = std::min(lowest, bound);
      if (bound < seed_m) ws.candidates.push_back({bound, i, j});
    }
  if (ws.candidates.empty()) return std::nullopt;
  std::sort(ws.candidates.begin(), ws.candidates.end(),
            [](const auto& x, const auto& y) { return x.lower_bound < y.lower_bound; });
  double best = seed_m;
  const RoundElement* best_a = nullptr;
  Eigen::Vector3d core_A, core_B;
  double radius_b = 0.0;
  for (const CoverPairWorkspace::Candidate& c : ws.candidates) {
    if (c.lower_bound >= best) break;
    const CoverCluster& ca = a.clusters[c.i];
    const CoverCluster& cb = b.clusters[c.j];
    for (int k = cb.begin; k < cb.end; ++k) {
      const RoundElement& eb = b.elements[k];
      const bool b_point = eb.a_G == eb.b_G;
      const Eigen::Vector3d b0 = apply_pose(X_AB, eb.a_G);
      const Eigen::Vector3d b1 = b_point ? b0 : apply_pose(X_AB, eb.b_G);
      // The element of B against A's cluster sphere first (a segment through its point nearest
      // the sphere's centre: every element of the cluster is farther by at most its radius).
      const Eigen::Vector3d axis = b1 - b0;
      const double axis2 = b_point ? 0.0 : axis.squaredNorm();
      // centre_gap: the distance from A's cluster centre to B's element core.
      double centre_gap;
      if (b_point) {
        centre_gap = (b0 - ca.centre_G).norm();
      } else {
        const Eigen::Vector3d nearest = b0 + std::clamp((ca.centre_G - b0).dot(axis) / axis2, 0.0, 1.0) * axis;
        centre_gap = (nearest - ca.centre_G).norm();
      }
      if (centre_gap - ca.radius - eb.radius >= best) continue;
      if (!a.exact) {
        // A's elements are cover spheres (points): the cases of closest_core_points for a point,
        // written out with B's segment direction and length taken once (the same operations).
        // An element is skipped first when the centre's gap minus its reach from the centre
        // (a lower bound of its distance: the triangle inequality) clears best by the margin:
        // it could not have come below best, so the answer is the same bit for bit.
        const double skip_gap = centre_gap - eb.radius - kElementBoundMargin;
        for (int m = ca.begin; m < ca.end; ++m) {
          if (skip_gap - a.element_reach[m] >= best) continue;
          const RoundElement& ea = a.elements[m];
          const double reach = best + ea.radius + eb.radius;
          if (reach <= 0.0) continue;  // cannot come below best (overlap already found)
          const Eigen::Vector3d pb =
              b_point ? b0 : Eigen::Vector3d(b0 + std::clamp((ea.a_G - b0).dot(axis) / axis2, 0.0, 1.0) * axis);
          const double d2 = (pb - ea.a_G).squaredNorm();
          if (d2 >= reach * reach) continue;
          const double d = std::sqrt(d2) - ea.radius - eb.radius;
          if (d < best) {
            best = d;
            best_a = &ea;
            core_A = ea.a_G;
            core_B = pb;
            radius_b = eb.radius;
          }
        }
        continue;
      }
      for (int m = ca.begin; m < ca.end; ++m) {
        const RoundElement& ea = a.elements[m];
        const double reach = best + ea.radius + eb.radius;
        if (reach <= 0.0) continue;  // cannot come below best (overlap already found)
        Eigen::Vector3d pa, pb;
        const double d2 = closest_core_points(ea.a_G, ea.b_G, ea.a_G == ea.b_G, b0, b1, b_point, pa, pb);
        if (d2 >= reach * reach) continue;
        const double d = std::sqrt(d2) - ea.radius - eb.radius;
        if (d < best) {
          best = d;
          best_a = &ea;
          core_A = pa;
          core_B = pb;
          radius_b = eb.radius;
        }
      }
    }
  }
  if (!best_a) return std::nullopt;
  CoverWitness out;
  out.distance = std::max(best, 0.0);
  out.core_WA = X_WA * core_A;
  out.core_WB = X_WA * core_B;
  out.radius_a = best_a->radius;
  out.radius_b = radius_b;
  return out;
}

// How far the cover searched beyond the seed when it found nothing below it, for the bound it
// keeps (a pair just beyond the band is then skipped for the next few centimetres of motion).
constexpr double kMemoReach = 0.1;

}  // namespace

std::optional<CoverWitness> cover_distance(const RoundCover& a, const Eigen::Isometry3d& X_WA,
                                           const RoundCover& b, const Eigen::Isometry3d& X_WB,
                                           double seed_m, CoverPairWorkspace& ws) {
  // Everything in A's frame.
  const Eigen::Isometry3d X_AB = X_WA.inverse() * X_WB;
  // Temporal coherence: a lower bound of every element distance at an earlier X_AB0. From there
  // B's core points (within core_reach of its centre C) moved in A's frame by at most
  // |R - R0|_F core_reach + |X_AB C - X_AB0 C|, and element distances are 1-Lipschitz in them.
  if (a.id != 0 && b.id != 0 && ws.memo_a == a.id && ws.memo_b == b.id &&
      ws.memo_lower - kElementBoundMargin >= seed_m) {
    const double moved = (X_AB.linear() - ws.memo_X_AB.linear()).norm() * b.core_reach +
                         (X_AB * b.centre_G - ws.memo_X_AB * b.centre_G).norm();
    if (ws.memo_lower - moved - kElementBoundMargin >= seed_m) return std::nullopt;
  }
  ws.memo_a = ws.memo_b = 0;
  double lowest = 0.0;
  std::optional<CoverWitness> found = cover_search(a, X_WA, b, X_AB, seed_m, ws, lowest);
  if (found || !std::isfinite(seed_m)) return found;
  // Nothing below the seed: keep a lower bound, the cluster bounds' when no cluster pair was a
  // candidate, else the smallest element distance up to kMemoReach beyond the seed.
  double lower = lowest;
  if (!ws.candidates.empty()) {
    const std::optional<CoverWitness> probe = cover_search(a, X_WA, b, X_AB, seed_m + kMemoReach, ws, lowest);
    lower = probe ? probe->distance : seed_m + kMemoReach;
  }
  ws.memo_a = a.id;
  ws.memo_b = b.id;
  ws.memo_X_AB = X_AB;
  ws.memo_lower = lower;
  return std::nullopt;
}

}  // namespace tandem::geometry_detail
