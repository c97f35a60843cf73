// Closed-form convex distances (Ericson, Real-Time Collision Detection, 2005: 5.1.9 for
// segment-segment, 4.4 for the box separating-axis test).

#include "geometry/convex_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace tandem::geometry_detail {
namespace {

using Eigen::Vector3d;

Witness swapped(const Witness& w) { return {w.distance, w.p_FB, w.p_FA}; }

void keep_closer(const Witness& candidate, Witness& best) {
  if (candidate.distance < best.distance) best = candidate;
}

// The 8 corners of a box in its own frame.
std::array<Vector3d, 8> corners_B(const Vector3d& h) {
  std::array<Vector3d, 8> c;
  for (int k = 0; k < 8; ++k)
    c[k] = Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
  return c;
}

// The 12 edges of a box as corner index pairs (corners differ in one bit).
constexpr std::array<std::array<int, 2>, 12> kEdges = {{{0, 1}, {2, 3}, {4, 5}, {6, 7},
                                                         {0, 2}, {1, 3}, {4, 6}, {5, 7},
                                                         {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

// Separating-axis test of two boxes; b given in a's frame (R_AB, p_AB). True when they overlap.
bool boxes_overlap(const Vector3d& ha, const Vector3d& hb, const Eigen::Matrix3d& R,
                   const Vector3d& t) {
  constexpr double kParallel = 1e-12;
  const Eigen::Matrix3d absR = R.cwiseAbs().array() + kParallel;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t[i]) > ha[i] + hb.dot(absR.row(i))) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) > ha.dot(absR.col(j)) + hb[j]) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * absR(i2, j) + ha[i2] * absR(i1, j);
      const double rb = hb[j1] * absR(i, j2) + hb[j2] * absR(i, j1);
      if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

// Clips the segment (box frame) against the box slabs; true when a part lies inside the box.
bool segment_hits_box(const Vector3d& a0, const Vector3d& a1, const Vector3d& h) {
  double t_min = 0.0, t_max = 1.0;
  const Vector3d d = a1 - a0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(a0[i]) > h[i]) return false;
      continue;
    }
    double t0 = (-h[i] - a0[i]) / d[i], t1 = (h[i] - a0[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

}  // namespace

Witness point_box_distance(const Vector3d& p_F, const Obb& box) {
  const Vector3d q_B = box.X_FB.inverse() * p_F;
  const Vector3d c_B = q_B.cwiseMax(-box.half).cwiseMin(box.half);
  return {(q_B - c_B).norm(), p_F, box.X_FB * c_B};
}

Witness segment_segment_distance(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                                 const Vector3d& q2) {
  constexpr double kEps = 1e-18;
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const Vector3d c1 = p1 + d1 * s, c2 = p2 + d2 * t;
  return {(c1 - c2).norm(), c1, c2};
}

Witness segment_box_distance(const Vector3d& a0, const Vector3d& a1, const Obb& box) {
  const Eigen::Isometry3d X_BF = box.X_FB.inverse();
  const Vector3d a0_B = X_BF * a0, a1_B = X_BF * a1;
  if (segment_hits_box(a0_B, a1_B, box.half)) return {0.0, a0, a0};
  // Disjoint: the closest pair is an endpoint against the box or the segment against an edge.
  const Obb local{Eigen::Isometry3d::Identity(), box.half};
  Witness best = point_box_distance(a0_B, local);
  keep_closer(point_box_distance(a1_B, local), best);
  const auto c = corners_B(box.half);
  for (const auto& e : kEdges) keep_closer(segment_segment_distance(a0_B, a1_B, c[e[0]], c[e[1]]), best);
  return {best.distance, box.X_FB * best.p_FA, box.X_FB * best.p_FB};
}

Witness box_box_distance(const Obb& a, const Obb& b) {
  const Eigen::Isometry3d X_AB = a.X_FB.inverse() * b.X_FB;
  if (boxes_overlap(a.half, b.half, X_AB.linear(), X_AB.translation())) {
    const Vector3d p = a.X_FB.translation();
    return {0.0, p, p};
  }
  // Disjoint convex polytopes: a closest pair is vertex-vs-body or edge-vs-edge (a face-face or
  // edge-face closest pair contains one of these: slide along the flat set to its boundary).
  const Obb a_A{Eigen::Isometry3d::Identity(), a.half};
  const Obb b_A{X_AB, b.half};
  const auto ca = corners_B(a.half);
  auto cb = corners_B(b.half);
  for (auto& v : cb) v = X_AB * v;
  Witness best{std::numeric_limits<double>::infinity(), Vector3d::Zero(), Vector3d::Zero()};
  // point_box_distance returns (the point, the box point): swap for B's corners against A.
  for (const auto& v : ca) keep_closer(point_box_distance(v, b_A), best);
  for (const auto& v : cb) keep_closer(swapped(point_box_distance(v, a_A)), best);
  for (const auto& ea : kEdges)
    for (const auto& eb : kEdges)
      keep_closer(segment_segment_distance(ca[ea[0]], ca[ea[1]], cb[eb[0]], cb[eb[1]]), best);
  return {best.distance, a.X_FB * best.p_FA, a.X_FB * best.p_FB};
}

double box_box_separation(const Obb& a, const Obb& b) {
  const Eigen::Isometry3d X_AB = a.X_FB.inverse() * b.X_FB;
  const Eigen::Matrix3d& R = X_AB.linear();
  const Eigen::Matrix3d absR = R.cwiseAbs();
  const Vector3d& t = X_AB.translation();
  const Vector3d& ha = a.half;
  const Vector3d& hb = b.half;
  double gap = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) gap = std::max(gap, std::abs(t[i]) - ha[i] - hb.dot(absR.row(i)));
  for (int j = 0; j < 3; ++j)
    gap = std::max(gap, std::abs(t.dot(R.col(j))) - ha.dot(absR.col(j)) - hb[j]);
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      // Axis e_i x (R e_j) in A's frame; its length is sin of the angle between the edges.
      const double length = std::sqrt(R(i1, j) * R(i1, j) + R(i2, j) * R(i2, j));
      if (length < 1e-9) continue;  // parallel edges: covered by the face axes
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * absR(i2, j) + ha[i2] * absR(i1, j);
      const double rb = hb[j1] * absR(i, j2) + hb[j2] * absR(i, j1);
      gap = std::max(gap, (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) - ra - rb) / length);
    }
  }
  return gap;
}

Witness swept_distance(const SweptPrimitive& a, const SweptPrimitive& b) {
  using Core = SweptPrimitive::Core;
  if (a.core == Core::kBox && b.core != Core::kBox) return swapped(swept_distance(b, a));
  Witness core;
  if (a.core == Core::kBox) {
    core = box_box_distance(a.box, b.box);
  } else if (b.core == Core::kBox) {
    core = segment_box_distance(a.p0_F, a.p1_F, b.box);
  } else {
    core = segment_segment_distance(a.p0_F, a.p1_F, b.p0_F, b.p1_F);
  }
  const double d = core.distance - a.radius - b.radius;
  if (d <= 0.0 || core.distance <= 0.0) return {0.0, core.p_FA, core.p_FB};
  const Vector3d n_AB = (core.p_FB - core.p_FA) / core.distance;
  return {d, core.p_FA + a.radius * n_AB, core.p_FB - b.radius * n_AB};
}

SweptPrimitive transformed(const SweptPrimitive& s, const Eigen::Isometry3d& X_GF) {
  SweptPrimitive out = s;
  out.p0_F = X_GF * s.p0_F;
  out.p1_F = X_GF * s.p1_F;
  // The box pose is read for a box core only (a point or segment keeps s's, unread): the pose
  // product is a third of a placement's instructions.
  if (s.core == SweptPrimitive::Core::kBox) out.box.X_FB = X_GF * s.box.X_FB;
  return out;
}

}  // namespace tandem::geometry_detail
