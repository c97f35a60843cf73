#pragma once
// The acceleration-level trajectory generators (Sec. 4 and 5) as an ODE right-hand side
// qdd = g(q, qd) on the stacked coordinates of all robots. They know nothing of integration.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include <tandem/collision/collision_world.hpp>
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

struct GeneratorDiagnostics {
  double condition_E = 0.0;   // max over blocks of cond(EE)
  double condition_JR = 0.0;  // max over blocks of cond(JJ_R)
  long collision_pairs_active = 0;
  double min_distance_m = std::numeric_limits<double>::infinity();  // over reported pairs
};

class Generator {
 public:
  virtual ~Generator() = default;
  int coordinate_count() const { return n_; }
  /// qdd at (q, qd); fills `diag` when given.
  /// @throws SingularSystem, JointLimitReached, ContactReached (expected outcomes, turned into
  ///         statuses by the integrator).
  virtual void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                            GeneratorDiagnostics* diag = nullptr) = 0;
  /// The gain-linear form qdd = Acal Lambda + b with Lambda the scaled gains (eq. 43-48, 67).
  virtual void linear_form(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& Acal,
                           Eigen::VectorXd& b) = 0;
  /// Lambda: the gains the linear form multiplies (the leader's, or all of them).
  virtual Eigen::VectorXd scaled_gains() const = 0;

 protected:
  int n_ = 0;
};

/// Builds the generator the scene asks for. `world` may be null (no collision penalties); it
/// must outlive the generator.
std::unique_ptr<Generator> make_generator(const SceneModel& scene, CollisionWorld* world);

/// Lambda_L^I and Lambda_V^I of the scaled gains for an E^I of `size` rows, in the scene's reading.
void scaled_gain_vectors(const GeneratorSettings& settings, double lambda_L, int size, Eigen::VectorXd& V,
                         Eigen::VectorXd& L);

/// The column split of robot `robot` (free = its free joints), offset by `offset`.
void append_split(const RobotModel& robot, const GeneratorSettings& settings, int offset,
                  std::vector<int>& related, std::vector<int>& free);

}  // namespace tandem::gen
