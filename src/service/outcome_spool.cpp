#include "service/outcome_spool.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <tandem/route/route.hpp>
#include <tandem/timing/plan_timing.hpp>

namespace tandem::service {
namespace {

// A field added to one of these structs must be written and read below, or the service would
// silently drop it; the sizes (x86-64) make the compiler point here when one changes.
static_assert(sizeof(PlanResult) == 304, "PlanResult changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(PlanMetrics) == 128, "PlanMetrics changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(TrajectorySample) == 144, "TrajectorySample changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(ClearanceReport) == 128, "ClearanceReport changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(PairClearance) == 104, "PairClearance changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(RouteStatistics) == 112, "RouteStatistics changed: update encode/decode in outcome_spool.cpp");
static_assert(sizeof(timing::TimingReport) == 248, "TimingReport changed: update encode/decode in outcome_spool.cpp");

constexpr char kMagic[8] = {'T', 'N', 'D', 'M', 'W', 'R', '0', '2'};

class Writer {
 public:
  void raw(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  void vector(const Eigen::VectorXd& v) {
    u64(static_cast<std::uint64_t>(v.size()));
    raw(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  }
  void point(const Eigen::Vector3d& p) { raw(p.data(), sizeof(double) * 3); }
  void vectors(const std::vector<Eigen::VectorXd>& list) {
    u64(list.size());
    for (const Eigen::VectorXd& v : list) vector(v);
  }
  void numbers(const std::vector<double>& list) {
    u64(list.size());
    for (double v : list) f64(v);
  }
  void texts(const std::vector<std::string>& list) {
    u64(list.size());
    for (const std::string& s : list) text(s);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  void raw(void* data, std::size_t size) {
    if (size > bytes_.size() - at_) throw std::runtime_error("worker report: truncated");
    std::memcpy(data, bytes_.data() + at_, size);
    at_ += size;
  }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  std::int64_t i64() { return get<std::int64_t>(); }
  double f64() { return get<double>(); }
  /// A count of items of at least `item_bytes` each: never more than the bytes left.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (n > (bytes_.size() - at_) / std::max<std::size_t>(item_bytes, 1)) throw std::runtime_error("worker report: bad count");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    std::string s(count(1), '\0');
    raw(s.data(), s.size());
    return s;
  }
  Eigen::VectorXd vector() {
    Eigen::VectorXd v(static_cast<Eigen::Index>(count(sizeof(double))));
    raw(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
    return v;
  }
  Eigen::Vector3d point() {
    Eigen::Vector3d p;
    raw(p.data(), sizeof(double) * 3);
    return p;
  }
  std::vector<Eigen::VectorXd> vectors() {
    std::vector<Eigen::VectorXd> list(count(8));
    for (Eigen::VectorXd& v : list) v = vector();
    return list;
  }
  std::vector<double> numbers() {
    std::vector<double> list(count(sizeof(double)));
    for (double& v : list) v = f64();
    return list;
  }
  std::vector<std::string> texts() {
    std::vector<std::string> list(count(8));
    for (std::string& s : list) s = text();
    return list;
  }
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  template <typename T>
  T get() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

void write_sample(Writer& w, const TrajectorySample& s) {
  w.f64(s.t);
  for (const Eigen::VectorXd* v : {&s.q, &s.qd, &s.qdd, &s.u, &s.w}) w.vector(*v);
  w.f64(s.w_total);
  w.point(s.object_pose);
  w.point(s.reference_pose);
}

TrajectorySample read_sample(Reader& r) {
  TrajectorySample s;
  s.t = r.f64();
  for (Eigen::VectorXd* v : {&s.q, &s.qd, &s.qdd, &s.u, &s.w}) *v = r.vector();
  s.w_total = r.f64();
  s.object_pose = r.point();
  s.reference_pose = r.point();
  return s;
}

void write_metrics(Writer& w, const PlanMetrics& m) {
  w.vectors(m.max_abs_torque);
  w.vectors(m.torque_ratio);
  for (double v : {m.max_torque_ratio, m.closed_chain_residual_max_m, m.closed_chain_orientation_residual_max_rad,
                   m.initial_closed_chain_residual_m, m.nonholonomic_residual_max, m.joint_limit_use_max, m.cond_E_max,
                   m.cond_JR_max, m.hessian_floor_lift_max, m.min_distance_m})
    w.f64(v);
}

PlanMetrics read_metrics(Reader& r) {
  PlanMetrics m;
  m.max_abs_torque = r.vectors();
  m.torque_ratio = r.vectors();
  for (double* v : {&m.max_torque_ratio, &m.closed_chain_residual_max_m, &m.closed_chain_orientation_residual_max_rad,
                    &m.initial_closed_chain_residual_m, &m.nonholonomic_residual_max, &m.joint_limit_use_max, &m.cond_E_max,
                    &m.cond_JR_max, &m.hessian_floor_lift_max, &m.min_distance_m})
    *v = r.f64();
  return m;
}

void write_timing(Writer& w, const timing::TimingReport& t) {
  w.text(t.torque_split);
  for (double v : {t.path_time_s, t.duration_s, t.compute_time_s}) w.f64(v);
  w.i64(t.refinements);
  w.f64(t.max_interior_load);
  w.f64(t.max_velocity_ratio);
  for (const std::vector<double>* v : {&t.s, &t.t_s, &t.s_dot, &t.s_ddot}) w.numbers(*v);
  w.texts(t.binding);
  w.texts(t.binding_limit);
  w.numbers(t.load);
}

std::shared_ptr<const timing::TimingReport> read_timing(Reader& r) {
  auto t = std::make_shared<timing::TimingReport>();
  t->torque_split = r.text();
  for (double* v : {&t->path_time_s, &t->duration_s, &t->compute_time_s}) *v = r.f64();
  t->refinements = static_cast<int>(r.i64());
  t->max_interior_load = r.f64();
  t->max_velocity_ratio = r.f64();
  for (std::vector<double>* v : {&t->s, &t->t_s, &t->s_dot, &t->s_ddot}) *v = r.numbers();
  t->binding = r.texts();
  t->binding_limit = r.texts();
  t->load = r.numbers();
  return t;
}

// The route without its reference and footprint (summary.json does not show them).
void write_route(Writer& w, const RouteResult& route) {
  for (std::int64_t v : {static_cast<std::int64_t>(route.status), static_cast<std::int64_t>(route.mode),
                         static_cast<std::int64_t>(route.turn), static_cast<std::int64_t>(route.variant)})
    w.i64(v);
  w.text(route.message);
  w.point(route.start);
  w.point(route.goal);
  w.u64(route.waypoints.size());
  for (const Eigen::Vector3d& p : route.waypoints) w.point(p);
  const RouteStatistics& s = route.stats;
  for (double v : {s.planning_time_s, s.field_time_s, s.search_time_s, s.simplify_time_s, s.smoothing_time_s,
                   s.path_length_m, s.rotation_rad, s.min_clearance_m, s.max_deviation_m, s.reference_duration_s})
    w.f64(v);
  for (std::int64_t v : {std::int64_t{s.states_checked}, std::int64_t{s.iterations}, std::int64_t{s.tree_states},
                         std::int64_t{s.direct}, std::int64_t{s.time_budget_hit}, std::int64_t{s.smoothing_rounds}})
    w.i64(v);
}

std::shared_ptr<const RouteResult> read_route(Reader& r) {
  auto route = std::make_shared<RouteResult>();
  route->status = static_cast<RouteStatus>(r.i64());
  route->mode = static_cast<RouteSettings::Mode>(r.i64());
  route->turn = static_cast<int>(r.i64());
  route->variant = static_cast<int>(r.i64());
  route->message = r.text();
  route->start = r.point();
  route->goal = r.point();
  route->waypoints.resize(r.count(3 * 8));
  for (Eigen::Vector3d& p : route->waypoints) p = r.point();
  RouteStatistics& s = route->stats;
  for (double* v : {&s.planning_time_s, &s.field_time_s, &s.search_time_s, &s.simplify_time_s, &s.smoothing_time_s,
                    &s.path_length_m, &s.rotation_rad, &s.min_clearance_m, &s.max_deviation_m, &s.reference_duration_s})
    *v = r.f64();
  for (long* v : {&s.states_checked, &s.iterations, &s.tree_states}) *v = static_cast<long>(r.i64());
  s.direct = r.i64() != 0;
  s.time_budget_hit = r.i64() != 0;
  s.smoothing_rounds = static_cast<int>(r.i64());
  return route;
}

void write_result(Writer& w, const PlanResult& p) {
  w.i64(static_cast<std::int64_t>(p.status));
  w.text(p.message);
  w.u64(p.converged);
  w.f64(p.final_time_s);
  w.f64(p.lambda_L);
  w.u64(p.samples.size());
  for (const TrajectorySample& s : p.samples) write_sample(w, s);
  write_metrics(w, p.metrics);
  w.i64(p.steps);
  w.i64(p.rhs_evaluations);
  w.f64(p.compute_time_s);
  w.u64(p.gain_search.size());
  for (const auto& [lambda, ratio] : p.gain_search) {
    w.f64(lambda);
    w.f64(ratio);
  }
  w.u64(p.limits_satisfied);
  w.i64(p.clearance_ok ? (*p.clearance_ok ? 1 : 0) : -1);
  w.u64(p.timing != nullptr);
  if (p.timing) write_timing(w, *p.timing);
  w.u64(p.route != nullptr);
  if (p.route) write_route(w, *p.route);
}

PlanResult read_result(Reader& r) {
  PlanResult p;
  p.status = static_cast<PlanStatus>(r.i64());
  p.message = r.text();
  p.converged = r.u64() != 0;
  p.final_time_s = r.f64();
  p.lambda_L = r.f64();
  p.samples.resize(r.count(8 * 8));
  for (TrajectorySample& s : p.samples) s = read_sample(r);
  p.metrics = read_metrics(r);
  p.steps = r.i64();
  p.rhs_evaluations = r.i64();
  p.compute_time_s = r.f64();
  p.gain_search.resize(r.count(16));
  for (auto& [lambda, ratio] : p.gain_search) {
    lambda = r.f64();
    ratio = r.f64();
  }
  p.limits_satisfied = r.u64() != 0;
  if (const std::int64_t ok = r.i64(); ok >= 0) p.clearance_ok = ok == 1;
  if (r.u64() != 0) p.timing = read_timing(r);
  if (r.u64() != 0) p.route = read_route(r);
  return p;
}

void write_body(Writer& w, const BodyId& b) {
  w.i64(static_cast<std::int64_t>(b.kind));
  w.i64(b.robot);
  w.i64(b.index);
}

BodyId read_body(Reader& r) {
  BodyId b;
  b.kind = static_cast<BodyId::Kind>(r.i64());
  b.robot = static_cast<int>(r.i64());
  b.index = static_cast<int>(r.i64());
  return b;
}

void write_clearance(Writer& w, const ClearanceReport& c) {
  w.i64(static_cast<std::int64_t>(c.status));
  w.f64(c.delta_m);
  w.f64(c.epsilon_m);
  w.f64(c.min_clearance_m);
  w.u64(c.pairs.size());
  for (const PairClearance& p : c.pairs) {
    write_body(w, p.a);
    write_body(w, p.b);
    w.f64(p.min_distance_m);
    w.f64(p.t_min_s);
    w.point(p.witness_a);
    w.point(p.witness_b);
    w.f64(p.time_below_activation_s);
    w.i64(p.violations);
  }
  w.u64(c.t.size());
  for (double t : c.t) w.f64(t);
  w.u64(c.class_min.size());
  for (const auto& row : c.class_min) w.raw(row.data(), sizeof(double) * row.size());
  w.texts(c.warnings);
}

ClearanceReport read_clearance(Reader& r) {
  ClearanceReport c;
  c.status = static_cast<ClearanceStatus>(r.i64());
  c.delta_m = r.f64();
  c.epsilon_m = r.f64();
  c.min_clearance_m = r.f64();
  c.pairs.resize(r.count(13 * 8));
  for (PairClearance& p : c.pairs) {
    p.a = read_body(r);
    p.b = read_body(r);
    p.min_distance_m = r.f64();
    p.t_min_s = r.f64();
    p.witness_a = r.point();
    p.witness_b = r.point();
    p.time_below_activation_s = r.f64();
    p.violations = r.i64();
  }
  c.t.resize(r.count(8));
  for (double& t : c.t) t = r.f64();
  c.class_min.resize(r.count(5 * 8));
  for (auto& row : c.class_min) r.raw(row.data(), sizeof(double) * row.size());
  c.warnings = r.texts();
  return c;
}

}  // namespace

std::string encode_report(const WorkerReport& report) {
  Writer w;
  w.raw(kMagic, sizeof kMagic);
  w.i64(static_cast<std::int64_t>(report.end));
  if (report.end == WorkerReport::End::kError) {
    w.text(report.error_code);
    w.text(report.error_message);
  } else if (report.end == WorkerReport::End::kDone) {
    write_result(w, report.result);
    w.u64(report.clearance.has_value());
    if (report.clearance) write_clearance(w, *report.clearance);
  }
  return w.take();
}

WorkerReport decode_report(const std::string& bytes) {
  Reader r(bytes);
  char magic[sizeof kMagic];
  r.raw(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw std::runtime_error("worker report: not a report");
  WorkerReport report;
  const std::int64_t end = r.i64();
  if (end < 0 || end > static_cast<std::int64_t>(WorkerReport::End::kError)) throw std::runtime_error("worker report: bad end");
  report.end = static_cast<WorkerReport::End>(end);
  if (report.end == WorkerReport::End::kError) {
    report.error_code = r.text();
    report.error_message = r.text();
  } else if (report.end == WorkerReport::End::kDone) {
    report.result = read_result(r);
    if (r.u64() != 0) report.clearance = read_clearance(r);
  }
  if (!r.at_end()) throw std::runtime_error("worker report: trailing bytes");
  return report;
}

}  // namespace tandem::service
