#pragma once
// Output samples and the constraint measures taken over them.

#include "dynamics/reduced_dynamics.hpp"
#include "generator/generator.hpp"
#include <tandem/planning/plan.hpp>

namespace tandem::planning {

/// Evaluates the generator, the dynamics and the manipulability at one state.
TrajectorySample make_sample(const SceneModel& scene, gen::Generator& generator, double t, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& qd, gen::GeneratorDiagnostics& diag);

/// The same with qdd given (the integrator's dense output): the torques, the manipulability and
/// the object pose, without a generator evaluation.
TrajectorySample make_sample(const SceneModel& scene, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd);

/// Adds one sample's measures to `metrics` (maxima over samples): those of the state and the
/// torques, and those of the generator's evaluation (`accumulate_diagnostics`).
void accumulate_metrics(const SceneModel& scene, const TrajectorySample& s, const gen::GeneratorDiagnostics& diag,
                        PlanMetrics& metrics);

/// The state's and the torques' measures only (the samples whose qdd is the dense output's).
void accumulate_sample_metrics(const SceneModel& scene, const TrajectorySample& s, PlanMetrics& metrics);

/// The generator evaluation's measures: conditioning, the Hessian floor's lift, the closest pair.
void accumulate_diagnostics(const gen::GeneratorDiagnostics& diag, PlanMetrics& metrics);

/// The stop criterion of eq. (78).
bool stop_criterion_met(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

/// ||f_1(q_1) - p_f||.
double goal_distance(const SceneModel& scene, const Eigen::VectorXd& q);

}  // namespace tandem::planning
