#include <chrono>
#include <cmath>
#include <sstream>

#include "generator/collision_penalty.hpp"
#include "generator/error_measure.hpp"
#include "generator/index_terms.hpp"
#include "generator/limits.hpp"
#include "generator/singularity.hpp"
#include "planning/divergence.hpp"
#include "planning/integrator.hpp"
#include "planning/sampling.hpp"
#include <tandem/core/error.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {

namespace {

using Clock = std::chrono::steady_clock;

/// Checks the start: a singular EE or a contact at t = 0 is invalid input.
void check_start(const SceneModel& scene, gen::Generator& generator, const Eigen::VectorXd& q0) {
  Eigen::VectorXd qdd;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q0.size());
  try {
    generator.acceleration(0.0, q0, zero, qdd);
  } catch (const PlanStop& stop) {
    std::ostringstream s;
    if (stop.status() == PlanStatus::kSingular || stop.status() == PlanStatus::kJointLimitReached) {
      s << scene.source_file << ": singular start: " << stop.what() << " at q = [" << q0.transpose()
        << "] (a singular arm posture or a poor generator.free_joints split)";
      throw Error(s.str());
    }
    if (stop.status() == PlanStatus::kContact) throw Error(scene.source_file + ": start in collision: " + stop.what());
    throw;
  }
  throw_unless(qdd.allFinite(), scene.source_file + ": the generator gives non-finite accelerations at the start");
}

/// The object must fit at the goal: with the robots still at their start, the object placed at
/// p_f must keep delta from every static obstacle (its path there is the straight line of the
/// task rows, so nothing else can bring it elsewhere).
void check_goal(const SceneModel& scene, CollisionWorld* world, const Eigen::VectorXd& q0) {
  if (!world) return;
  BodyPoses poses = gen::compute_body_poses(scene, q0, 0);
  poses.X_WO.linear() = Eigen::AngleAxisd(scene.task.goal[2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  poses.X_WO.translation() << scene.task.goal[0], scene.task.goal[1], scene.object.plane_height_m;
  DistanceRequest request;
  request.activation_distance_m = scene.collision.delta_m;
  DistanceResult result;
  world->distances(poses, request, result);
  for (const PairDistance& p : result.pairs) {
    const bool object_static = (p.a.kind == BodyId::Kind::kObject && p.b.is_static()) ||
                               (p.b.kind == BodyId::Kind::kObject && p.a.is_static());
    if (!object_static || p.distance_m >= scene.collision.delta_m) continue;
    std::ostringstream s;
    s << scene.source_file << ": task.goal: the object at the goal (" << scene.task.goal.transpose() << ") is "
      << p.distance_m << " m from " << body_name(scene, p.a.is_static() ? p.a : p.b) << ", closer than delta = "
      << scene.collision.delta_m << " m: the goal cannot be reached";
    throw Error(s.str());
  }
}

/// The integrator the scene asks for (initial step 1e-4 s); with the penalties on, a step after a
/// rejection does not grow (`hold_after_rejection`), a second rejection shrinks by the error's
/// observed order (`shrink_by_observed_order`) and the samples' quartic is checked against the
/// previous step's start too (`check_with_previous_end`); the scenes without keep theirs bit for bit.
planning::IntegratorSettings integrator_settings(const GeneratorSettings& g, bool penalties) {
  return {g.integrator, g.rel_tol, g.abs_tol, g.max_step_s, 1e-4, penalties, penalties, penalties};
}

/// The status and message of an outcome raised inside the right-hand side.
PlanStatus classify_failure(std::exception_ptr error, double t, std::string& message) {
  std::ostringstream s;
  try {
    std::rethrow_exception(error);
  } catch (const PlanStop& stop) {
    s << stop.what() << " near t = " << t << " s";
    message = s.str();
    return stop.status();
  } catch (const Error&) {
    throw;  // invalid input found late stays invalid input
  } catch (const InternalError&) {
    throw;
  } catch (const std::exception& e) {
    s << "integration failed near t = " << t << " s: " << e.what();
    message = s.str();
    return PlanStatus::kIntegratorFailure;
  }
}

struct Run {
  const SceneModel& scene;
  const PlanOptions& options;
  gen::Generator& generator;
  planning::Integrator integrator;
  PlanResult result;
  double next_sample = 0.0;
  double dt_sample;
  double arrival_s;  // the stop criterion counts from here (the reference's arrival)
  Eigen::VectorXd q, qd;
  planning::TermHistory history;  // the generator's term sizes over the last second of samples
  /// Samples may interpolate qdd (Dormand-Prince 5(4)).
  bool interpolate_samples;
  /// With the penalties on, samples first try the quartic through the last step ends (no
  /// evaluation). Scenes without penalties keep the samples of docs/PERFORMANCE.md, "The 100 Hz
  /// samples" (the paper scenes' trajectory.csv byte for byte).
  bool interpolate_from_ends;
  Eigen::VectorXd qdd_sample;
  double recorded_step_end = 0.0;  // the last step end whose diagnostics the metrics hold
  double samples_end = 0.0;        // the current sample_step's last instant
  planning::Integrator::Acceleration evaluate_node;

  Run(const SceneModel& s, const PlanOptions& o, gen::Generator& g)
      : scene(s), options(o), generator(g),
        integrator(g.coordinate_count(),
                   [&g](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
                     g.acceleration(t, q, qd, qdd);
                   },
                   integrator_settings(s.generator, o.world != nullptr)),
        dt_sample(1.0 / s.output.rate_hz), arrival_s(o.reference ? o.reference->arrival_time_s() : 0.0),
        interpolate_samples(s.generator.integrator == IntegratorMethod::kDormandPrince54),
        interpolate_from_ends(interpolate_samples && o.world != nullptr),
        evaluate_node([this](double t, const Eigen::VectorXd& qs, const Eigen::VectorXd& qds, Eigen::VectorXd& qdd) {
          evaluate_interior_node(t, qs, qds, qdd);
        }) {}

  /// One output sample; qdd and the generator's diagnostics from an evaluation of the generator
  /// at the sample, or, with `interpolated`, qdd from the integrator's quartic through exact
  /// values (`Integrator::acceleration_at`, docs/design.md, "Output samples"); with `from_ends`,
  /// first from the quartic through the last step ends (`Integrator::acceleration_from_ends`).
  void sample(double t, const Eigen::VectorXd& qs, const Eigen::VectorXd& qds, bool interpolated = false,
              bool from_ends = false) {
    if (options.screen) return;
    if ((from_ends && integrator.acceleration_from_ends(t, qdd_sample)) ||
        (interpolated && integrator.acceleration_at(t, qdd_sample, evaluate_node))) {
      TrajectorySample s = planning::make_sample(scene, t, qs, qds, qdd_sample);
      planning::accumulate_sample_metrics(scene, s, result.metrics);
      if (options.sample_output) result.samples.push_back(std::move(s));
      return;
    }
    gen::GeneratorDiagnostics diag;
    TrajectorySample s = planning::make_sample(scene, generator, t, qs, qds, diag);
    history.record(planning::term_sizes(t, generator.blocks(), diag));
    planning::accumulate_metrics(scene, s, diag, result.metrics);
    if (options.sample_output) result.samples.push_back(std::move(s));
  }

  /// The generator at an interior node of the interpolated qdd: a state of the motion (the dense
  /// output), so its diagnostics count as a sample's, where it lies before the samples' end.
  void evaluate_interior_node(double t, const Eigen::VectorXd& qs, const Eigen::VectorXd& qds, Eigen::VectorXd& qdd) {
    gen::GeneratorDiagnostics diag;
    generator.acceleration(t, qs, qds, qdd, &diag);
    if (t > samples_end + 1e-12) return;
    history.record(planning::term_sizes(t, generator.blocks(), diag));
    planning::accumulate_diagnostics(diag, result.metrics);
  }

  /// Samples the fixed-rate instants in (t0, t1]. A step with more samples than the quartic's
  /// interior nodes interpolates their qdd (three generator evaluations instead of one per
  /// sample), and the generator's diagnostics at the step's end, which the integrator evaluated
  /// (its last right-hand side: the blocks and the collision pairs as it left them), count as a
  /// sample's. So the closest pair (`min_distance_m`, which route decisions read) is taken over
  /// the step ends, the interior nodes and the samples that evaluate the generator.
  void sample_step(double t1) {
    if (options.screen) return;
    samples_end = t1;
    const double step_end = integrator.step_end();
    const bool end_counts = interpolate_samples && step_end > recorded_step_end && step_end <= t1 + 1e-12;
    gen::GeneratorDiagnostics end_diag;
    planning::TermSizes end_sizes;
    if (end_counts) {
      end_diag = generator.last_diagnostics();
      end_sizes = planning::term_sizes(step_end, generator.blocks(), end_diag);
      recorded_step_end = step_end;
    }
    int count = 0;
    for (double s = next_sample; s <= t1 + 1e-12; s = dt_sample * std::round(s / dt_sample + 1.0)) ++count;
    const bool interpolated = interpolate_samples && count > planning::Integrator::kInteriorEvaluations;
    while (next_sample <= t1 + 1e-12) {
      integrator.state_at(next_sample, q, qd);
      sample(next_sample, q, qd, interpolated, interpolate_from_ends);
      next_sample = dt_sample * std::round(next_sample / dt_sample + 1.0);
    }
    if (end_counts) {
      history.record(end_sizes);
      planning::accumulate_diagnostics(end_diag, result.metrics);
    }
  }

  /// First instant in [t0, t1] where the stop criterion holds (bisection on the dense output).
  double stop_time(double t0, double t1) {
    for (int i = 0; i < 60 && t1 - t0 > 1e-9; ++i) {
      const double tm = 0.5 * (t0 + t1);
      integrator.state_at(tm, q, qd);
      (planning::stop_criterion_met(scene, q, qd) ? t1 : t0) = tm;
    }
    return t1;
  }

  /// Stops with kDiverged when a rate of the state passes kDivergedRate, naming the terms that grew.
  void check_divergence(double t) {
    double rate = 0.0;
    const std::string coordinate = planning::fastest_rate(scene, qd, rate);
    if (rate < planning::kDivergedRate) return;
    std::ostringstream s;
    s << coordinate << " reached " << rate << " per s (the bound of a divergence: " << planning::kDivergedRate << ")";
    try {
      gen::GeneratorDiagnostics diag;
      Eigen::VectorXd qdd;
      generator.acceleration(t, q, qd, qdd, &diag);
      s << "; " << history.growth(planning::term_sizes(t, generator.blocks(), diag));
    } catch (const PlanStop& stop) {
      s << "; the generator there: " << stop.what();
    }
    // An arm pinned at its limit is the cause, not the runaway rate that follows (issue 10, item 2).
    const std::string pinned = gen::pinned_joint_description(scene, q);
    if (!pinned.empty()) throw PlanStop(PlanStatus::kJointLimitReached, pinned + "; then " + s.str());
    throw PlanStop(PlanStatus::kDiverged, s.str());
  }

  std::string non_finite_message() const {
    const planning::TermSizes* last = history.last();
    return last ? "non-finite state; up to the last sample, " + history.growth(*last) : "non-finite state";
  }

  void execute(const Eigen::VectorXd& q0) {
    const auto start = Clock::now();
    const Eigen::VectorXd qd0 = Eigen::VectorXd::Zero(q0.size());
    integrator.initialize(0.0, q0, qd0);
    double t_last = 0.0;
    try {
      sample(0.0, q0, qd0);
      next_sample = dt_sample;
      for (;;) {
        const auto [t0, t1] = integrator.step();
        ++result.steps;
        t_last = t1;
        integrator.state_at(t1, q, qd);
        if (!q.allFinite() || !qd.allFinite()) throw std::runtime_error(non_finite_message());
        check_divergence(t1);
        if (t1 >= arrival_s && planning::stop_criterion_met(scene, q, qd)) {
          const double T = stop_time(std::max(t0, arrival_s), t1);
          sample_step(T - 1e-12);
          integrator.state_at(T, q, qd);
          if (result.samples.empty() || result.samples.back().t < T - 1e-9 || !options.sample_output) sample(T, q, qd);
          finish(PlanStatus::kConverged, T, "stop criterion (eq. 78) met");
          break;
        }
        sample_step(t1);
        if (t1 >= scene.generator.time_limit_s) {
          finish(PlanStatus::kNotConverged, t1, "no convergence within the motion time limit of " +
                                                    std::to_string(scene.generator.time_limit_s) + " s");
          break;
        }
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        if (wall > scene.generator.wall_time_limit_s) {
          finish(PlanStatus::kComputeTimeLimit, t1, "compute time limit reached");
          break;
        }
        if (options.progress && !options.progress(t1, planning::goal_distance(scene, q))) {
          finish(PlanStatus::kCancelled, t1, "cancelled by the caller");
          break;
        }
      }
    } catch (...) {
      std::string message;
      const PlanStatus status = classify_failure(std::current_exception(), t_last, message);
      finish(status, t_last, message);
    }
    result.rhs_evaluations = integrator.rhs_evaluations();
    result.compute_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  }

  void finish(PlanStatus status, double t, const std::string& message) {
    result.status = status;
    result.converged = status == PlanStatus::kConverged;
    result.final_time_s = t;
    result.message = message;
    result.limits_satisfied = result.metrics.max_torque_ratio <= 1.0 + 1e-9;
  }
};

}  // namespace

PlanResult plan_once(const SceneModel& scene, const PlanOptions& options) {
  gen::check_generator_limits(scene);
  double residual = 0.0;
  const Eigen::VectorXd q0 = consistent_start(scene, &residual);
  auto generator = gen::make_generator(scene, options.world, options.reference);
  check_start(scene, *generator, q0);
  check_goal(scene, options.world, q0);
  Run run(scene, options, *generator);
  run.execute(q0);
  run.result.metrics.initial_closed_chain_residual_m = residual;
  run.result.lambda_L = scene.generator.lambda_L;
  return run.result;
}

}  // namespace tandem
