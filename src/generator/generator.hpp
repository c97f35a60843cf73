#pragma once
// The acceleration-level trajectory generators (Sec. 4 and 5) as an ODE right-hand side
// qdd = g(t, q, qd) on the stacked coordinates of all robots; t enters only through the object's
// reference p_d(t) (none: the goal at rest, the paper's task). They know nothing of integration.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <tandem/collision/collision_world.hpp>
#include <tandem/model/system_model.hpp>
#include <tandem/planning/reference.hpp>

namespace tandem::gen {

class GeneratorBlock;

struct GeneratorDiagnostics {
  double condition_E = 0.0;   // max over blocks of cond(EE)
  double condition_JR = 0.0;  // max over blocks of cond(JJ_R)
  double floor_lift = 0.0;    // max over blocks of the reduced Hessian's lift (generator.hessian_floor)
  long collision_pairs_active = 0;
  double min_distance_m = std::numeric_limits<double>::infinity();  // over reported pairs
};

class Generator {
 public:
  virtual ~Generator() = default;
  int coordinate_count() const { return n_; }
  /// qdd at (t, q, qd); fills `diag` when given.
  /// @throws PlanStop for expected outcomes (singular EE, a joint limit, a contact), which the
  ///         planner turns into statuses.
  virtual void acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                            GeneratorDiagnostics* diag = nullptr) = 0;
  /// The gain-linear form qdd = Acal Lambda + b with Lambda the scaled gains (eq. 43-48, 67).
  virtual void linear_form(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                           Eigen::VectorXd& b) = 0;
  /// Lambda: the gains the linear form multiplies (the leader's, or all of them).
  virtual Eigen::VectorXd scaled_gains() const = 0;
  /// The blocks, as left by the last evaluation (their error measures, conditioning, ...).
  virtual std::span<const GeneratorBlock> blocks() const = 0;
  /// The diagnostics `acceleration` would have filled at its last evaluation: the blocks'
  /// conditioning and the collision pairs the penalty reported there.
  virtual GeneratorDiagnostics last_diagnostics() const = 0;

 protected:
  int n_ = 0;
};

/// Builds the generator the scene asks for. `world` may be null (no collision penalties) and
/// `reference` null (the goal at rest); both must outlive the generator.
std::unique_ptr<Generator> make_generator(const SceneModel& scene, CollisionWorld* world,
                                          const ObjectReference* reference = nullptr);

}  // namespace tandem::gen
