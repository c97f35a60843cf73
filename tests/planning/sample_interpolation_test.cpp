// The 100 Hz samples' interpolated qdd (Integrator::acceleration_at and acceleration_from_ends,
// docs/design.md, "Output samples"): exact on accelerations of degree 3 (4 from the step ends),
// refused by their error estimates where the next term is large, close to the right-hand side on
// an oscillator, and, in paper case 1 and the meshed penalty scenes, close to the generator
// evaluated at each sample's own state, with the generator's diagnostics still reported.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "generator/generator.hpp"
#include "planning/integrator.hpp"
#include <tandem/io/scene.hpp>
#include <tandem/planning/clearance.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

planning::IntegratorSettings dopri5(double rel_tol, double max_step) {
  planning::IntegratorSettings s;
  s.rel_tol = rel_tol;
  s.abs_tol = 1e-2 * rel_tol;
  s.max_step = max_step;
  return s;
}

/// qdd = a(t), a polynomial in t with coefficients c (the state does not enter).
struct TimePolynomial {
  std::vector<double> c;
  double operator()(double t) const {
    double v = 0.0;
    for (auto it = c.rbegin(); it != c.rend(); ++it) v = v * t + *it;
    return v;
  }
};

/// Steps a 1-coordinate system qdd = a(t) to t_end and reads acceleration_at (with `from_ends`,
/// acceleration_from_ends, from the kEndNodes-th step on) at ten points of every step; returns the
/// largest error where it answered and counts the answers and refusals.
double interpolation_error(const TimePolynomial& a, double rel_tol, double max_step, int& answered, int& refused,
                           bool from_ends = false) {
  const auto rhs = [&](double t, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& qdd) {
    qdd = Eigen::VectorXd::Constant(1, a(t));
  };
  planning::Integrator integrator(1, rhs, dopri5(rel_tol, max_step));
  integrator.initialize(0.0, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  Eigen::VectorXd qdd;
  EXPECT_FALSE(integrator.acceleration_at(0.0, qdd, rhs)) << "no step yet";
  EXPECT_FALSE(integrator.acceleration_from_ends(0.0, qdd)) << "no step yet";
  double worst = 0.0;
  answered = refused = 0;
  int steps = 0;
  for (double t1 = 0.0; t1 < 2.0;) {
    const auto [t0, t_end] = integrator.step();
    t1 = t_end;
    ++steps;
    EXPECT_DOUBLE_EQ(integrator.step_end(), t_end);
    if (from_ends && steps < planning::Integrator::kEndNodes) {  // kEndNodes ends: the first step's start is not one
      EXPECT_FALSE(integrator.acceleration_from_ends(t1, qdd)) << "only " << steps << " step ends";
      continue;
    }
    for (int i = 1; i <= 10; ++i) {
      const double t = t0 + (t1 - t0) * i / 10.0;
      if (!(from_ends ? integrator.acceleration_from_ends(t, qdd) : integrator.acceleration_at(t, qdd, rhs))) {
        ++refused;
        continue;
      }
      ++answered;
      worst = std::max(worst, std::abs(qdd[0] - a(t)));
    }
  }
  return worst;
}

TEST(SampleInterpolation, ReproducesACubicAcceleration) {
  // The quartic through exact values reproduces any cubic to rounding; its estimate (the quartic's
  // own highest term) is then rounding too, so every point is answered. Bound: rounding of values
  // of size ~10 through the 5 x 5 Vandermonde inverse (condition ~2e3): 1e-11.
  int answered = 0, refused = 0;
  const double worst = interpolation_error({{1.0, -2.0, 3.0, -1.5}}, 1e-8, 0.2, answered, refused);
  EXPECT_LT(worst, 1e-11);
  EXPECT_EQ(refused, 0);
  EXPECT_GT(answered, 0);
}

TEST(SampleInterpolation, RefusesWhereTheQuarticTermIsLarge) {
  // a(t) = t^4 + t^5: in steps of up to 0.2 s the interpolant's quartic term, ~h^4 a^(4) / 4! times
  // the node product (~1e-2), is ~1e-4 against the bound 0.25 rel_tol max(1, |a|) = 2.5e-9: refused.
  // With the bound at rel_tol 1e-2 (2.5e-3) the same steps are answered, within the estimate.
  int answered = 0, refused = 0;
  interpolation_error({{0.0, 0.0, 0.0, 0.0, 1.0, 1.0}}, 1e-8, 0.2, answered, refused);
  EXPECT_GT(refused, 0);
  const double loose = interpolation_error({{0.0, 0.0, 0.0, 0.0, 1.0, 1.0}}, 1e-2, 0.2, answered, refused);
  EXPECT_GT(answered, 0);
  EXPECT_LT(loose, 2.5e-3 * 32.0);  // |a| <= 2^4 + 2^5 on [0, 2]
}

/// The largest error of the interpolated qdd of q'' = -omega^2 q, q(0) = 1, omega = 2 (so qdd =
/// -omega^2 cos(omega t)) at nine points inside each step over 2 s at rel_tol 1e-8: from the step's
/// own quartic (Integrator::acceleration_at), or from the step ends' (acceleration_from_ends).
/// `answered` counts the points the interpolant answered.
double oscillator_interpolation_error(bool from_ends, int& answered) {
  const double omega = 2.0;
  const auto rhs = [&](double, const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd& qdd) {
    qdd = -omega * omega * q;
  };
  planning::Integrator integrator(1, rhs, dopri5(1e-8, 0.1));
  integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  double worst = 0.0;
  answered = 0;
  Eigen::VectorXd qdd;
  for (double t1 = 0.0; t1 < 2.0;) {
    const auto [t0, t_end] = integrator.step();
    t1 = t_end;
    for (int i = 1; i < 10; ++i) {
      const double t = t0 + (t1 - t0) * i / 10.0;
      if (!(from_ends ? integrator.acceleration_from_ends(t, qdd) : integrator.acceleration_at(t, qdd, rhs))) continue;
      ++answered;
      worst = std::max(worst, std::abs(qdd[0] + omega * omega * std::cos(omega * t)));
    }
  }
  return worst;
}

TEST(SampleInterpolation, FollowsAnOscillatorsAcceleration) {
  // Where it answers, the interpolant is within its bound (0.25 rel_tol omega^2 = 1e-8) plus the
  // state's own global error times omega^2 (the evaluations inside are at the dense output's
  // states: ~1e-7 over 2 s at rel_tol 1e-8, the bound of BothSchemesFollowAnOscillatorInsideTheirSteps): 1e-6.
  int answered = 0;
  const double worst = oscillator_interpolation_error(false, answered);
  EXPECT_GT(answered, 0);
  EXPECT_LT(worst, 1e-6);
}

TEST(SampleInterpolation, TheEndsReproduceAQuarticAcceleration) {
  // The quartic through the last five step ends (exact right-hand sides) reproduces any quartic; its
  // estimate (the fifth divided difference over six ends, rounding here) lets every point through.
  // Bound: rounding of values of size ~10 through divided differences over steps of 1e-4 to 0.2 s,
  // then multiplied back by the node products (measured 3.6e-15): 1e-11.
  int answered = 0, refused = 0;
  const double worst = interpolation_error({{1.0, -2.0, 3.0, -1.5, 0.75}}, 1e-8, 0.2, answered, refused, true);
  std::printf("the ends' quartic: %d points, within %.2g\n", answered, worst);
  EXPECT_LT(worst, 1e-11);
  EXPECT_EQ(refused, 0);
  EXPECT_GT(answered, 0);
}

TEST(SampleInterpolation, TheEndsRefuseWhereTheQuinticTermIsLarge) {
  // a(t) = t^5: the fifth divided difference is 1 on any nodes, so the estimate is the quartic's
  // exact error, prod_k (t - e_k), up to ~1e-2 over five steps of 0.2 s against the bound 0.25
  // rel_tol max(1, |a|) <= 8e-8 at rel_tol 1e-8: refused. With the bound at rel_tol 1e-2 the same
  // points are answered, and their error is within the bound (the estimate being exact).
  int answered = 0, refused = 0;
  interpolation_error({{0.0, 0.0, 0.0, 0.0, 0.0, 1.0}}, 1e-8, 0.2, answered, refused, true);
  EXPECT_GT(refused, 0);
  const double loose = interpolation_error({{0.0, 0.0, 0.0, 0.0, 0.0, 1.0}}, 1e-2, 0.2, answered, refused, true);
  EXPECT_GT(answered, 0);
  EXPECT_LT(loose, 2.5e-3 * 32.0);  // |a| <= 2^5 on [0, 2]
}

TEST(SampleInterpolation, TheEndsFollowAnOscillatorsAcceleration) {
  // As FollowsAnOscillatorsAcceleration, from the step ends: within the bound (1e-8) plus the state's
  // global error times omega^2 (the ends are the accepted states): 1e-6.
  int answered = 0;
  const double worst = oscillator_interpolation_error(true, answered);
  EXPECT_GT(answered, 0);
  EXPECT_LT(worst, 1e-6);
}

class InterpolatedCase1 : public ::testing::TestWithParam<Method> {};

TEST_P(InterpolatedCase1, SamplesMatchTheGeneratorAtTheirStates) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  scene.generator.method = GetParam();
  const PlanResult r = plan(scene);
  ASSERT_TRUE(r.converged) << r.message;
  auto generator = gen::make_generator(scene, nullptr);
  double worst = 0.0, cond_E = 0.0, cond_JR = 0.0;
  Eigen::VectorXd qdd;
  for (const TrajectorySample& s : r.samples) {
    gen::GeneratorDiagnostics diag;
    generator->acceleration(s.t, s.q, s.qd, qdd, &diag);
    worst = std::max(worst, (qdd - s.qdd).cwiseAbs().maxCoeff());
    cond_E = std::max(cond_E, diag.condition_E);
    cond_JR = std::max(cond_JR, diag.condition_JR);
  }
  // The interpolant against an evaluation at the same state: measured 8.1e-10 (LF) and 6.2e-10
  // (C), below the evaluations' own error against a tight run (2.7e-7 and 2.3e-7,
  // docs/PERFORMANCE.md, "The 100 Hz samples"); the bound is 10x the measured.
  EXPECT_LT(worst, 1e-8);
  // The diagnostics are maxima over the step ends and the evaluations inside the steps (at most
  // h / 4 <= 0.05 s apart) instead of over the samples; 1e-4 relative bounds the maximum of a
  // smooth function missed on such a grid near its peak (measured: cond E 3.5e-8 LF, 3.5e-7 C; cond
  // JR equal).
  EXPECT_NEAR(r.metrics.cond_E_max, cond_E, 1e-4 * cond_E);
  EXPECT_NEAR(r.metrics.cond_JR_max, cond_JR, 1e-4 * cond_JR);
  std::printf("%s: qdd within %.2g of the generator; cond E %+.2g, cond JR %+.2g relative to the samples' maxima\n",
              method_name(GetParam()), worst, r.metrics.cond_E_max / cond_E - 1.0, r.metrics.cond_JR_max / cond_JR - 1.0);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, InterpolatedCase1,
                         ::testing::Values(Method::kLeaderFollower, Method::kCentralized));

/// The penalty scenes' samples (the step ends' quartic first, then the quartic with evaluations
/// inside the step, then an evaluation) against the generator evaluated at each sample's state.
class InterpolatedPenaltyScene : public ::testing::TestWithParam<std::tuple<const char*, Method>> {};

TEST_P(InterpolatedPenaltyScene, SamplesMatchTheGeneratorAtTheirStates) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/" + std::get<0>(GetParam()));
  scene.generator.method = std::get<1>(GetParam());
  const std::unique_ptr<CollisionWorld> world = make_planning_world(scene);
  PlanOptions options;
  options.world = world.get();
  const PlanResult r = plan(scene, options);
  ASSERT_TRUE(r.converged) << r.message;
  auto generator = gen::make_generator(scene, world.get());
  double worst = 0.0, worst_relative = 0.0;
  std::vector<double> relative;
  Eigen::VectorXd qdd;
  for (const TrajectorySample& s : r.samples) {
    generator->acceleration(s.t, s.q, s.qd, qdd);
    const double error = (qdd - s.qdd).cwiseAbs().maxCoeff();
    worst = std::max(worst, error);
    relative.push_back(error / std::max(1.0, qdd.cwiseAbs().maxCoeff()));
    worst_relative = std::max(worst_relative, relative.back());
  }
  // The estimates are bounded by 0.25 rel_tol max(1, |qdd|), but with the penalties on qdd has
  // kinks (a pair entering the band, a cover's closest sphere changing) that the node values do not
  // show, and there a few samples are further off; largest relative errors measured (rel_tol 1e-6
  // in both scenes), this branch / f356dc9 (the step's own quartic only, odeint's steps):
  // paper-meshes 3.8e-6 / 1.1e-5 LF, 7.8e-6 / 8.1e-6 C; static-meshes 2.1e-6 / 3.0e-6 LF,
  // 1.2e-5 / 7.0e-6 C (without the check against the previous step's start, static-meshes LF gave
  // 1.6e-4; docs/PERFORMANCE.md, "Static meshes at 3x: the samples"). The bound, 50 rel_tol, is 4x
  // the largest; the median sample (measured 4e-9 to 5e-9) is within the estimates' bound.
  EXPECT_LT(worst_relative, 50.0 * scene.generator.rel_tol);
  std::sort(relative.begin(), relative.end());
  EXPECT_LT(relative[relative.size() / 2], 0.25 * scene.generator.rel_tol);
  std::printf("%s %s: qdd within %.2g (%.2g relative, median %.2g) of the generator\n", std::get<0>(GetParam()),
              method_name(std::get<1>(GetParam())), worst, worst_relative, relative[relative.size() / 2]);
}

INSTANTIATE_TEST_SUITE_P(
    MeshedScenes, InterpolatedPenaltyScene,
    ::testing::Combine(::testing::Values("scenes/paper-meshes.yaml", "tools/bench/scenes/static-meshes.yaml"),
                       ::testing::Values(Method::kLeaderFollower, Method::kCentralized)));

}  // namespace
}  // namespace tandem
