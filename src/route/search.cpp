// The route search in SE(2): OMPL's RRT-Connect, seeded, with an iteration budget, then OMPL's
// path simplifier with a clearance term (route_parts.hpp, design.md "Routes").
//
// Determinism: OMPL's global seed (ompl::RNG::setSeed) only takes effect before the first RNG of
// the process is made, so every random number here comes from RNGs seeded locally from
// request.seed: the state sampler, the planner's own and the simplifier's. The budget is counted
// in samples (one per RRT-Connect iteration), so the same request gives the same route on any
// machine and under any load; the wall-clock budget is a safety net that ends the search early
// (reported as such) and is the only thing that can make two runs differ.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/GreedyKCenters.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <chrono>
#include <functional>
#include <cmath>

#include "route/route_parts.hpp"

namespace tandem::route_detail {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Eigen::Vector3d pose_of(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

void set_pose(ob::State* s, const Eigen::Vector3d& p) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x(), p.y());
  double yaw = std::remainder(p.z(), 2.0 * M_PI);  // OMPL's SO(2) holds [-pi, pi)
  if (yaw >= M_PI) yaw -= 2.0 * M_PI;
  se2->setYaw(yaw);
}

/// Where the object's origin may lie: a necessary condition of a valid pose, so that the sampler
/// can skip the walls and the unknown space of a map without losing a valid state. If a footprint
/// element covers O with room r to spare (its radius minus O's distance from its segment), every
/// valid pose has O at least r + min_clearance from that element's obstacles.
struct OriginTest {
  const FootprintField* field = nullptr;
  int layer = -1;
  double least_m = 0.0;
  bool operator()(double x, double y) const {
    return layer < 0 || field->point_distance(layer, Eigen::Vector2d(x, y)) >= least_m;
  }
};

OriginTest origin_test(const StateChecker& checker) {
  OriginTest test;
  const FootprintField& field = checker.field;
  if (field.layer_count() == 0) return test;
  for (int e = 0; e < static_cast<int>(field.footprint().elements.size()); ++e) {
    const FootprintElement& el = field.footprint().elements[e];
    const Eigen::Vector2d ab = el.p1_O - el.p0_O;
    const double t = ab.squaredNorm() > 0.0 ? std::clamp(-el.p0_O.dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    const double room = el.radius_m - (el.p0_O + t * ab).norm();
    if (room > 0.0 && room + checker.min_clearance_m > test.least_m) {
      test.field = &field;
      test.layer = field.element_layer(e);
      test.least_m = room + checker.min_clearance_m;
    }
  }
  return test;
}

/// Uniform samples of SE(2) from a locally seeded RNG, drawn again (up to 1000 times) while the
/// object's origin falls where no valid pose has it; counts the samples (the budget).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, const Eigen::Vector4d& bounds, unsigned seed, const OriginTest& origin,
                long* samples)
      : ob::StateSampler(space), bounds_(bounds), origin_(origin), samples_(samples) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* s) override {
    ++*samples_;
    double x = 0.0, y = 0.0;
    for (int draw = 0; draw < 1000; ++draw) {
      x = rng_.uniformReal(bounds_[0], bounds_[1]);
      y = rng_.uniformReal(bounds_[2], bounds_[3]);
      if (origin_(x, y)) break;
    }
    set_pose(s, {x, y, rng_.uniformReal(-M_PI, M_PI)});
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    const Eigen::Vector3d c = pose_of(near);
    set_pose(s, {std::clamp(c.x() + rng_.uniformReal(-distance, distance), bounds_[0], bounds_[1]),
                 std::clamp(c.y() + rng_.uniformReal(-distance, distance), bounds_[2], bounds_[3]),
                 c.z() + rng_.uniformReal(-distance, distance)});
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    const Eigen::Vector3d c = pose_of(mean);
    set_pose(s, {std::clamp(c.x() + rng_.gaussian(0.0, stddev), bounds_[0], bounds_[1]),
                 std::clamp(c.y() + rng_.gaussian(0.0, stddev), bounds_[2], bounds_[3]), c.z() + rng_.gaussian(0.0, stddev)});
  }

 private:
  Eigen::Vector4d bounds_;
  OriginTest origin_;
  long* samples_;
};

/// The last few Reeds-Shepp paths computed on this thread, by turning radius and end states.
/// RRT-Connect computes the same path up to three times per extension (the distance to the
/// nearest state, the interpolation towards the sample, the motion check of the same two states),
/// each OMPL's 48 path words; a path depends only on the radius and the two states' numbers, so
/// the one kept is the one OMPL would compute again, bit for bit.
class PathMemo {
 public:
  using Path = ob::ReedsSheppStateSpace::ReedsSheppPath;
  /// space.reedsShepp(from, to), from the memo when the same radius and states were asked recently.
  const Path& path(const ob::ReedsSheppStateSpace& space, double rho_m, const ob::State* from, const ob::State* to) {
    const Key key = key_of(rho_m, from, to);
    for (const Entry& e : entries_)
      if (e.filled && e.key == key) return e.path;
    Entry& e = entries_[next_];
    next_ = (next_ + 1) % entries_.size();
    e = {true, key, space.reedsShepp(from, to)};
    return e.path;
  }
  static PathMemo& of_thread() {
    thread_local PathMemo memo;
    return memo;
  }

 private:
  // The numbers' bits: -0 and 0 are not the same input to OMPL's trigonometry.
  using Key = std::array<std::uint64_t, 7>;
  static Key key_of(double rho_m, const ob::State* from, const ob::State* to) {
    const auto* a = from->as<ob::SE2StateSpace::StateType>();
    const auto* b = to->as<ob::SE2StateSpace::StateType>();
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    return {bits(rho_m), bits(a->getX()), bits(a->getY()), bits(a->getYaw()),
            bits(b->getX()), bits(b->getY()), bits(b->getYaw())};
  }
  struct Entry {
    bool filled = false;
    Key key{};
    Path path;
  };
  std::array<Entry, 4> entries_{};
  size_t next_ = 0;
};

/// OMPL's Reeds-Shepp space whose distance and interpolation take their paths from the thread's
/// PathMemo: the same numbers as OMPL's own (tests/route/reeds_shepp_test.cpp).
class MemoReedsSheppSpace : public ob::ReedsSheppStateSpace {
 public:
  explicit MemoReedsSheppSpace(double rho_m) : ob::ReedsSheppStateSpace(rho_m) {}
  double distance(const ob::State* s1, const ob::State* s2) const override {
    return rho_ * PathMemo::of_thread().path(*this, rho_, s1, s2).length();
  }
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    // As OMPL's: the ends copied, else the path at t.
    if (t >= 1.0) {
      if (to != state) copyState(state, to);
      return;
    }
    if (t <= 0.0) {
      if (from != state) copyState(state, from);
      return;
    }
    ob::ReedsSheppStateSpace::interpolate(from, PathMemo::of_thread().path(*this, rho_, from, to), t, state);
  }
  using ob::ReedsSheppStateSpace::interpolate;
};

class FootprintValidity : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si, const StateChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* s) const override { return checker_.valid(pose_of(s)); }
  double clearance(const ob::State* s) const override { return checker_.clearance(pose_of(s), 1e300); }

 private:
  const StateChecker& checker_;
};

/// Spacing of the poses along a Reeds-Shepp motion between which the footprint is checked as a
/// straight motion: a 0.05 m chord of an arc of radius rho leaves it by 0.05^2 / (8 rho), 0.3 mm
/// for rho = 1 m, against the 4 cm cells of the field.
constexpr double kReedsSheppCheckSpacing_m = 0.05;

/// The poses the object passes through from s1 to s2 under the space's interpolation: the two
/// states for SE(2) (a straight motion, the shorter turn), the dense Reeds-Shepp path otherwise.
std::vector<Eigen::Vector3d> motion_poses(double rho_m, const ob::State* s1, const ob::State* s2, double spacing_m) {
  const Eigen::Vector3d a = pose_of(s1);
  if (rho_m <= 0.0) return {a, nearest_turn(a, pose_of(s2))};
  return reeds_shepp_poses(a, pose_of(s2), rho_m, spacing_m);
}

/// The continuous check of motion_clear along OMPL's interpolation (the shorter turn; or along
/// the Reeds-Shepp path, piece by piece).
class FootprintMotion : public ob::MotionValidator {
 public:
  FootprintMotion(const ob::SpaceInformationPtr& si, const StateChecker& checker, double rho_m)
      : ob::MotionValidator(si), checker_(checker), rho_m_(rho_m) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = poses_clear(checker_, motion_poses(rho_m_, s1, s2, kReedsSheppCheckSpacing_m));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    if (rho_m_ > 0.0) {
      const std::vector<Eigen::Vector3d> poses = motion_poses(rho_m_, s1, s2, kReedsSheppCheckSpacing_m);
      size_t until = 0;
      const bool ok = poses_clear(checker_, poses, &until);
      if (!ok) {
        const double fraction = poses.size() > 1 ? static_cast<double>(until) / (poses.size() - 1) : 0.0;
        if (last.first) si_->getStateSpace()->interpolate(s1, s2, fraction, last.first);
        last.second = fraction;
      }
      (ok ? valid_ : invalid_)++;
      return ok;
    }
    const Eigen::Vector3d a = pose_of(s1), b = nearest_turn(a, pose_of(s2));
    double fraction = 0.0;
    const bool ok = motion_clear(checker_, a, b, &fraction);
    if (!ok) {
      if (last.first) set_pose(last.first, a + fraction * (b - a));
      last.second = fraction;
    }
    (ok ? valid_ : invalid_)++;
    return ok;
  }

 private:
  const StateChecker& checker_;
  double rho_m_;
};

/// Path cost: its length in the footprint metric, each stretch weighted by 1 + w (1 - c / c_p)^2
/// where its clearance c is below the preferred clearance c_p (the clearance term).
class ClearanceObjective : public ob::OptimizationObjective {
 public:
  static constexpr double kWeight = 4.0;  ///< a stretch touching the margin costs 1 + 4 = 5 times its length
  ClearanceObjective(const ob::SpaceInformationPtr& si, const StateChecker& checker, double preferred_m, double rho_m)
      : ob::OptimizationObjective(si), checker_(checker), preferred_m_(preferred_m), rho_m_(rho_m) {}
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    if (rho_m_ <= 0.0) return straight_cost(pose_of(s1), nearest_turn(pose_of(s1), pose_of(s2)));
    const std::vector<Eigen::Vector3d> poses = motion_poses(rho_m_, s1, s2, kSampleSpacing_m);
    double cost = 0.0;
    for (size_t i = 0; i + 1 < poses.size(); ++i) cost += straight_cost(poses[i], poses[i + 1]).value();
    return ob::Cost(cost);
  }

 private:
  ob::Cost straight_cost(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const double length = footprint_displacement(checker_.field.footprint(), a, b);
    const int n = 1 + static_cast<int>(std::ceil(length / kSampleSpacing_m));
    double weight = 0.0;
    for (int i = 0; i < n; ++i) weight += factor(a + ((i + 0.5) / n) * (b - a));
    return ob::Cost(length * weight / n);
  }
  static constexpr double kSampleSpacing_m = 0.25;
  double factor(const Eigen::Vector3d& p) const {
    if (preferred_m_ <= checker_.min_clearance_m) return 1.0;
    const double c = checker_.clearance(p, preferred_m_);
    const double x = std::clamp((preferred_m_ - c) / (preferred_m_ - checker_.min_clearance_m), 0.0, 1.0);
    return 1.0 + kWeight * x * x;
  }
  const StateChecker& checker_;
  double preferred_m_;
  double rho_m_;
};

/// Longest RRT-Connect extension in the footprint metric: OMPL's default (a fifth of the space's
/// extent, 8 m on geb079) nearly always runs into a wall in a 2.4 m corridor and the trees do
/// not grow (23 states after 13765 iterations on geb079-route-pallets); 0.75 m is a few
/// corridor widths of travel, or a turn of 15 degrees for a 3 m footprint reach.
constexpr double kRange_m = 0.75;

/// GNAT's pivot selection with a fixed seed. OMPL's default RNG takes its seed from a process-wide
/// sequence that starts from the clock, and RRT-Connect's default nearest-neighbour structure
/// (GNAT) picks its pivots with one: measured, the Reeds-Shepp search of one task found one of two
/// routes at random from process to process (task 60 of the geb079 route sweep, 3 runs).
template <typename T>
class SeededPivots : public ompl::GreedyKCenters<T> {
 public:
  SeededPivots() { this->rng_.setLocalSeed(kPivotSeed); }
  static constexpr unsigned kPivotSeed = 20261224;
};

template <typename T>
class SeededGNAT : public ompl::NearestNeighborsGNATNoThreadSafety<T> {
 public:
  SeededGNAT() { this->pivotSelector_ = SeededPivots<T>(); }
};

/// A pose with the cosine and sine of its heading, for the Reeds-Shepp bounds.
struct BoundPose {
  Eigen::Vector3d p;
  double c = 1.0, s = 0.0;
  explicit BoundPose(const Eigen::Vector3d& pose) : p(pose), c(std::cos(pose.z())), s(std::sin(pose.z())) {}
};

/// max(|d(x, y)|, rho |dphi|), dphi wrapped to [-pi, pi].
double simple_bound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m) {
  return std::max(std::hypot(b.x() - a.x(), b.y() - a.y()), rho_m * std::fabs(std::remainder(b.z() - a.z(), 2.0 * M_PI)));
}

/// The least length of a path of curvature at most 1 / rho_m, driven forward or backward, that
/// moves the origin by d_m > 0 along a line while its heading starts off that line's axis by da
/// and ends off it by db (both in [0, pi/2]; sa, sb their sines). The origin's progress along the
/// line is the integral of cos(delta) over the path's length, delta the heading's angle off the
/// axis, which changes by at most 1 / rho per metre: it is largest when delta falls from da to 0
/// as fast as it can and rises to db only at the end. Far (d >= rho (sa + sb)) that gives
/// L >= d + rho (da - sa) + rho (db - sb); nearer the two turns meet at an angle dm with
/// rho (sa - sin dm) + rho (sb - sin dm) = d and L >= rho (da + db - 2 dm). 0 where it gives
/// nothing beyond rho |da - db| (which rho |dphi| already bounds).
double turning_bound(double d_m, double da, double sa, double db, double sb, double rho_m) {
  if (d_m >= rho_m * (sa + sb)) return d_m + rho_m * ((da - sa) + (db - sb));
  if (d_m <= rho_m * std::fabs(sa - sb)) return 0.0;
  const double sm = std::clamp(0.5 * (sa + sb - d_m / rho_m), 0.0, 1.0);
  // asin is ill-conditioned near 1 (a few ulps of sm move it by up to 3e-8): 1e-6 rho to spare.
  return std::max(0.0, rho_m * (da + db - 2.0 * std::asin(sm)) - 1e-6 * rho_m);
}

/// reeds_shepp_lower_bound of two poses with their headings' cosines and sines, given their
/// simple_bound.
double refined_bound(const BoundPose& a, const BoundPose& b, double rho_m, double simple) {
  const double dx = b.p.x() - a.p.x(), dy = b.p.y() - a.p.y();
  const double d = std::hypot(dx, dy);
  if (!(d > 1e-9)) return simple;  // no line to follow
  // The headings' angles off the line's axis (either way along it), from the cross and dot
  // products with its direction (atan2: well conditioned at every angle).
  const double ux = dx / d, uy = dy / d;
  const double ca = std::fabs(ux * a.c + uy * a.s), sa = std::fabs(ux * a.s - uy * a.c);
  const double cb = std::fabs(ux * b.c + uy * b.s), sb = std::fabs(ux * b.s - uy * b.c);
  return std::max(simple, turning_bound(d, std::atan2(sa, ca), sa, std::atan2(sb, cb), sb, rho_m));
}

/// The exact nearest neighbour under the Reeds-Shepp metric, found with cheap lower bounds.
/// A Reeds-Shepp path of length L (metres, unit speed) moves the object's origin by at most L and
/// turns it by at most L / rho, so L >= max(|d(x, y)|, rho |dphi|) (dphi wrapped to [-pi, pi]);
/// and it must turn onto and off the line between the origins (turning_bound). The first bound
/// of every tree state is taken (a few nanoseconds each), the second only of the states the first
/// does not rule out against the distance of the state with the least first bound, then the exact
/// distance (OMPL's Reeds-Shepp path: 48 path words, a few microseconds) only of the states whose
/// bound is below the best distance so far, in the order of their bounds. The answer is the state
/// of least distance, the earliest added among equal ones, whatever the bounds (they only skip
/// states that cannot be nearer): exact for OMPL's distance (the bounds hold for any path OMPL
/// returns). GNAT's pruning assumes the triangle inequality, which OMPL's best-of-48-words
/// distance need not keep, so GNAT's answer was not always this one (docs/design.md, "Bounded
/// nearest neighbours in Reeds-Shepp searches"). And it is what the searches spend on: measured,
/// GNAT's nearest() was 30% of a whole plan of the geb079 route sweep's task 60 (its trees of a
/// few dozen states sit in GNAT's one leaf, which compares the query with every state).
///
/// RRT-Connect asks the same query again while it extends a tree towards it (each time after
/// adding one state): the answer is then the last one or a state added since, and only those are
/// compared.
template <typename T>
class BoundedNearest : public ompl::NearestNeighbors<T> {
 public:
  using PoseOf = std::function<Eigen::Vector3d(const T&)>;
  BoundedNearest(double rho_m, PoseOf pose_of) : rho_m_(rho_m), pose_of_(std::move(pose_of)) {}
  bool reportsSortedResults() const override { return true; }
  void clear() override {
    data_.clear();
    poses_.clear();
    last_.valid = false;
  }
  void add(const T& data) override {
    data_.push_back(data);
    poses_.emplace_back(pose_of_(data));
  }
  bool remove(const T& data) override {
    const auto it = std::find(data_.begin(), data_.end(), data);
    if (it == data_.end()) return false;
    poses_.erase(poses_.begin() + (it - data_.begin()));
    data_.erase(it);
    last_.valid = false;
    return true;
  }
  T nearest(const T& data) const override {
    if (data_.empty()) throw ompl::Exception("BoundedNearest: no elements");
    const BoundPose q(pose_of_(data));
    const bool again = last_.valid && last_.query == q.p && last_.size <= data_.size();
    const size_t from = again ? last_.size : 0;
    size_t best = again ? last_.best : from;
    double best_d = again ? last_.best_d : 0.0;
    simple_.resize(data_.size());
    for (size_t i = from; i < data_.size(); ++i) {
      simple_[i] = simple_bound(q.p, poses_[i].p, rho_m_);
      if (!again && simple_[i] < simple_[best]) best = i;
    }
    if (!again) best_d = this->distFun_(data, data_[best]);
    // The candidates: the states whose bounds are not above the best distance, compared in the
    // order of their bounds until a bound exceeds the best distance found. (The bounds and the
    // distance are all rounded: a state whose bound exceeds the best by rounding only is still
    // compared.)
    const auto above = [](double bound, double d) { return bound > d * (1.0 + 1e-12) + 1e-12; };
    candidates_.clear();
    for (size_t i = from; i < data_.size(); ++i) {
      if (i == best || above(simple_[i], best_d)) continue;
      const double bound = refined_bound(q, poses_[i], rho_m_, simple_[i]);
      if (!above(bound, best_d)) candidates_.emplace_back(bound, i);
    }
    std::sort(candidates_.begin(), candidates_.end());
    for (const auto& [bound, i] : candidates_) {
      if (above(bound, best_d)) break;
      const double d = this->distFun_(data, data_[i]);
      if (d < best_d || (d == best_d && i < best)) {
        best_d = d;
        best = i;
      }
    }
    last_ = {true, q.p, data_.size(), best, best_d};
    return data_[best];
  }
  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    std::vector<std::pair<double, size_t>> all;
    for (size_t i = 0; i < data_.size(); ++i) all.emplace_back(this->distFun_(data, data_[i]), i);
    std::sort(all.begin(), all.end());
    nbh.clear();
    for (size_t i = 0; i < std::min(k, all.size()); ++i) nbh.push_back(data_[all[i].second]);
  }
  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    std::vector<std::pair<double, size_t>> all;
    for (size_t i = 0; i < data_.size(); ++i) {
      const double d = this->distFun_(data, data_[i]);
      if (d <= radius) all.emplace_back(d, i);
    }
    std::sort(all.begin(), all.end());
    nbh.clear();
    for (const auto& [d, i] : all) nbh.push_back(data_[i]);
  }
  std::size_t size() const override { return data_.size(); }
  void list(std::vector<T>& data) const override { data = data_; }

 private:
  /// The last query and its answer among the first `size` states.
  struct LastQuery {
    bool valid = false;
    Eigen::Vector3d query = Eigen::Vector3d::Zero();
    size_t size = 0, best = 0;
    double best_d = 0.0;
  };
  double rho_m_;
  PoseOf pose_of_;
  std::vector<T> data_;
  std::vector<BoundPose> poses_;
  mutable LastQuery last_;
  mutable std::vector<double> simple_;  // the query's cheap bounds
  mutable std::vector<std::pair<double, size_t>> candidates_;
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  /// rho_m > 0: a Reeds-Shepp search (its trees in BoundedNearest), else SE(2) (seeded GNAT).
  SeededRRTConnect(const ob::SpaceInformationPtr& si, unsigned seed, double rho_m) : og::RRTConnect(si), rho_m_(rho_m) {
    rng_.setLocalSeed(seed);
  }
  void setup() override {
    // (setNearestNeighbors would run setup twice, which OMPL warns about.)
    for (TreeData* tree : {&tStart_, &tGoal_}) {
      if (*tree) continue;
      if (rho_m_ > 0.0)
        *tree = std::make_shared<BoundedNearest<Motion*>>(rho_m_, [](Motion* const& m) { return pose_of(m->state); });
      else
        *tree = std::make_shared<SeededGNAT<Motion*>>();
    }
    og::RRTConnect::setup();
  }

 private:
  double rho_m_;
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, const ob::GoalPtr& goal, const ob::OptimizationObjectivePtr& obj,
                   unsigned seed)
      : og::PathSimplifier(si, goal, obj) {
    rng_.setLocalSeed(seed);
  }
};

ob::SpaceInformationPtr space_information(const StateChecker& checker, const SearchRequest& q, long* samples) {
  auto space = q.turning_radius_m > 0.0 ? std::make_shared<MemoReedsSheppSpace>(q.turning_radius_m)
                                        : std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, q.bounds_m[0]);
  bounds.setHigh(0, q.bounds_m[1]);
  bounds.setLow(1, q.bounds_m[2]);
  bounds.setHigh(1, q.bounds_m[3]);
  space->setBounds(bounds);
  // OMPL's SE(2) distance w_xy |d(x, y)| + w_phi |dphi| becomes the footprint displacement.
  space->setSubspaceWeight(0, 1.0);
  space->setSubspaceWeight(1, std::max(1e-3, checker.field.footprint().reach_m));
  const Eigen::Vector4d box = q.bounds_m;
  const unsigned seed = q.seed;
  const OriginTest origin = origin_test(checker);
  space->setStateSamplerAllocator([box, seed, origin, samples](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, box, seed, origin, samples);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, checker));
  si->setMotionValidator(std::make_shared<FootprintMotion>(si, checker, q.turning_radius_m));
  si->setup();
  return si;
}

/// Spacing of the waypoints a Reeds-Shepp route hands to the smoothing: its corners are then
/// short (5 cm of travel) and the curve stays within millimetres of the path.
constexpr double kReedsSheppWaypointSpacing_m = 0.05;

/// The OMPL path as poses from `start` on (as given, not wrapped), phi unwrapped along it (each
/// step the shorter turn, as OMPL moves; a Reeds-Shepp path densely, cusps included).
std::vector<Eigen::Vector3d> unwrapped(const og::PathGeometric& path, const Eigen::Vector3d& start, double rho_m) {
  std::vector<Eigen::Vector3d> poses = {start};
  for (size_t i = 1; i < path.getStateCount(); ++i) {
    if (rho_m <= 0.0) {
      poses.push_back(nearest_turn(poses.back(), pose_of(path.getState(i))));
      continue;
    }
    const std::vector<Eigen::Vector3d> piece =
        reeds_shepp_poses(poses.back(), pose_of(path.getState(i)), rho_m, kReedsSheppWaypointSpacing_m);
    poses.insert(poses.end(), piece.begin() + 1, piece.end());
  }
  return poses;
}

/// One OMPL Reeds-Shepp space per thread and radius, with three states of it for
/// reeds_shepp_poses: building a state space is most of the cost of a short motion's poses
/// (measured on the geb079 route sweep's Reeds-Shepp searches).
struct CachedSpace {
  double rho_m = -1.0;
  std::shared_ptr<ob::ReedsSheppStateSpace> space;
  std::unique_ptr<ob::ScopedState<ob::SE2StateSpace>> from, to, at;
};

CachedSpace& cached_space(double rho_m) {
  thread_local CachedSpace cache;
  if (cache.rho_m != rho_m) {
    cache.space = std::make_shared<ob::ReedsSheppStateSpace>(rho_m);
    cache.from = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(cache.space);
    cache.to = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(cache.space);
    cache.at = std::make_unique<ob::ScopedState<ob::SE2StateSpace>>(cache.space);
    cache.rho_m = rho_m;
  }
  return cache;
}

}  // namespace

double reeds_shepp_lower_bound(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m) {
  return refined_bound(BoundPose(a), BoundPose(b), rho_m, simple_bound(a, b, rho_m));
}

double reeds_shepp_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m) {
  ob::ReedsSheppStateSpace& space = *cached_space(rho_m).space;
  ob::State *from = space.allocState(), *to = space.allocState();
  set_pose(from, a);
  set_pose(to, b);
  const double d = space.distance(from, to);
  space.freeState(from);
  space.freeState(to);
  return d;
}

Eigen::Vector3d reeds_shepp_interpolate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t, double rho_m) {
  ob::ReedsSheppStateSpace& space = *cached_space(rho_m).space;
  ob::State *from = space.allocState(), *to = space.allocState(), *at = space.allocState();
  set_pose(from, a);
  set_pose(to, b);
  space.interpolate(from, to, t, at);
  const Eigen::Vector3d p = pose_of(at);
  space.freeState(from);
  space.freeState(to);
  space.freeState(at);
  return p;
}

ReedsSheppStep search_space_step(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t, double rho_m) {
  const MemoReedsSheppSpace space(rho_m);
  ob::State *from = space.allocState(), *to = space.allocState(), *at = space.allocState();
  set_pose(from, a);
  set_pose(to, b);
  ReedsSheppStep step;
  step.distance_m = space.distance(from, to);
  space.interpolate(from, to, t, at);
  step.at = pose_of(at);
  space.freeState(from);
  space.freeState(to);
  space.freeState(at);
  return step;
}

size_t reeds_shepp_nearest(const std::vector<Eigen::Vector3d>& poses, const Eigen::Vector3d& query, double rho_m) {
  // Indices into poses, the query as poses.size().
  BoundedNearest<size_t> nearest(rho_m, [&](const size_t& i) { return i < poses.size() ? poses[i] : query; });
  nearest.setDistanceFunction([&](const size_t& i, const size_t& j) {
    return reeds_shepp_distance(i < poses.size() ? poses[i] : query, j < poses.size() ? poses[j] : query, rho_m);
  });
  for (size_t i = 0; i < poses.size(); ++i) nearest.add(i);
  return nearest.nearest(poses.size());
}

std::vector<size_t> reeds_shepp_nearest_growing(const std::vector<Eigen::Vector3d>& poses, const Eigen::Vector3d& query,
                                                double rho_m) {
  // Indices into poses, the query as poses.size().
  BoundedNearest<size_t> nearest(rho_m, [&](const size_t& i) { return i < poses.size() ? poses[i] : query; });
  nearest.setDistanceFunction([&](const size_t& i, const size_t& j) {
    return reeds_shepp_distance(i < poses.size() ? poses[i] : query, j < poses.size() ? poses[j] : query, rho_m);
  });
  std::vector<size_t> found;
  for (size_t i = 0; i < poses.size(); ++i) {
    nearest.add(i);
    found.push_back(nearest.nearest(poses.size()));
  }
  return found;
}

std::vector<Eigen::Vector3d> reeds_shepp_poses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rho_m,
                                               double spacing_m) {
  CachedSpace& cache = cached_space(rho_m);
  ob::ReedsSheppStateSpace* space = cache.space.get();
  ob::ScopedState<ob::SE2StateSpace>&from = *cache.from, &to = *cache.to, &at = *cache.at;
  set_pose(from.get(), a);
  set_pose(to.get(), b);
  ob::ReedsSheppStateSpace::ReedsSheppPath path = PathMemo::of_thread().path(*space, rho_m, from.get(), to.get());
  const double total = path.length();  // in turning radii
  // Fractions of the path: each segment's ends (its cusps among them) and points between them.
  std::vector<double> fractions = {0.0};
  double done = 0.0;
  for (double segment : path.length_) {
    const double len = std::fabs(segment);
    if (len <= 0.0 || total <= 0.0) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(len * rho_m / spacing_m)));
    for (int i = 1; i <= pieces; ++i) fractions.push_back((done + len * i / pieces) / total);
    done += len;
  }
  std::vector<Eigen::Vector3d> poses = {a};
  bool first = false;  // the path is computed above (true would compute it again)
  for (size_t i = 1; i < fractions.size(); ++i) {
    space->interpolate(from.get(), to.get(), std::min(1.0, fractions[i]), first, path, at.get());
    poses.push_back(nearest_turn(poses.back(), pose_of(at.get())));
  }
  if (poses.size() == 1) poses.push_back(nearest_turn(a, b));
  // The last pose is b itself (x, y exact), its phi unwrapped along the path.
  poses.back() = nearest_turn(poses[poses.size() - 2], b);
  return poses;
}

bool poses_clear(const StateChecker& checker, const std::vector<Eigen::Vector3d>& poses, size_t* clear_until) {
  if (clear_until) *clear_until = 0;
  for (size_t i = 0; i + 1 < poses.size(); ++i) {
    if (!motion_clear(checker, poses[i], poses[i + 1])) return false;
    if (clear_until) *clear_until = i + 1;
  }
  return poses.size() > 1 || (!poses.empty() && checker.valid(poses[0]));
}

SearchResult search_route(const StateChecker& checker, const SearchRequest& q) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  SearchResult result;
  // RRT-Connect waits for a valid goal until its budget ends: check both ends first.
  if (!checker.valid(q.start) || !checker.valid(q.goal)) return result;
  const auto t0 = std::chrono::steady_clock::now();
  long samples = 0;
  const ob::SpaceInformationPtr si = space_information(checker, q, &samples);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> start(si), goal(si);
  set_pose(start.get(), q.start);
  set_pose(goal.get(), q.goal);
  pdef->setStartAndGoalStates(start, goal, 1e-9);
  auto objective = std::make_shared<ClearanceObjective>(si, checker, q.preferred_clearance_m, q.turning_radius_m);
  pdef->setOptimizationObjective(objective);

  auto planner = std::make_shared<SeededRRTConnect>(si, q.seed + 1, q.turning_radius_m);
  planner->setRange(kRange_m);
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ob::PlannerTerminationCondition stop([&] {
    if (samples >= q.max_iterations) return true;
    const bool late = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > q.time_budget_s;
    result.time_budget_hit = result.time_budget_hit || late;
    return late;
  });
  const ob::PlannerStatus status = planner->solve(stop);
  result.iterations = samples;
  ob::PlannerData data(si);
  planner->getPlannerData(data);
  result.tree_states = data.numVertices();
  result.search_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return result;
  result.time_budget_hit = false;

  const auto t1 = std::chrono::steady_clock::now();
  og::PathGeometric path = *pdef->getSolutionPath()->as<og::PathGeometric>();
  SeededSimplifier simplifier(si, pdef->getGoal(), objective, q.seed + 2);
  simplifier.reduceVertices(path);          // shortest first, ignoring the clearance term
  simplifier.collapseCloseVertices(path);
  simplifier.shortcutPath(path);            // then the clearance term decides
  for (int round = 0; round < 3; ++round) simplifier.perturbPath(path, 0.5);
  simplifier.shortcutPath(path);
  result.path = unwrapped(path, q.start, q.turning_radius_m);
  result.simplify_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  result.found = true;
  return result;
}

}  // namespace tandem::route_detail
