// The Fehlberg 7(8) option (generator.integrator.method: rkf78) against the default
// Dormand-Prince 5(4): its quintic Hermite dense output on polynomials and a smooth function,
// the integrator on an oscillator with a closed form, and case 1 planned with both.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planning/integrator.hpp"
#include "planning/quintic_hermite.hpp"
#include <tandem/io/scene.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

using planning::HermiteEnd;

/// q = sum_k c_k t^k (degree 5) with its first two derivatives, in every coordinate.
struct Quintic {
  Eigen::MatrixXd c;  // n x 6
  HermiteEnd at(double t) const {
    HermiteEnd e;
    e.t = t;
    e.q = e.qd = e.qdd = Eigen::VectorXd::Zero(c.rows());
    for (int k = 0; k < 6; ++k) {
      e.q += c.col(k) * std::pow(t, k);
      if (k >= 1) e.qd += c.col(k) * (k * std::pow(t, k - 1));
      if (k >= 2) e.qdd += c.col(k) * (k * (k - 1) * std::pow(t, k - 2));
    }
    return e;
  }
};

TEST(QuinticHermite, ReproducesEveryQuinticInsideTheStep) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Quintic p{Eigen::MatrixXd::NullaryExpr(4, 6, [&] { return u(rng); })};
    const double t0 = u(rng), h = 0.01 + 0.5 * (u(rng) + 1.0);
    const HermiteEnd a = p.at(t0), b = p.at(t0 + h);
    Eigen::VectorXd q, qd;
    for (double s : {0.0, 0.1, 0.37, 0.5, 0.81, 1.0}) {
      quintic_hermite(a, b, t0 + s * h, q, qd);
      const HermiteEnd exact = p.at(t0 + s * h);
      // Exact in exact arithmetic: the bound is rounding (coefficients and values below ~10,
      // divided by h >= 0.01 for qd).
      EXPECT_LT((q - exact.q).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial << " s " << s;
      EXPECT_LT((qd - exact.qd).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial << " s " << s;
    }
  }
}

TEST(QuinticHermite, ErrorOnASmoothFunctionFallsWithTheSixthAndFifthPowerOfTheStep) {
  auto end = [](double t) {
    HermiteEnd e;
    e.t = t;
    e.q = Eigen::VectorXd::Constant(1, std::sin(3.0 * t));
    e.qd = Eigen::VectorXd::Constant(1, 3.0 * std::cos(3.0 * t));
    e.qdd = Eigen::VectorXd::Constant(1, -9.0 * std::sin(3.0 * t));
    return e;
  };
  auto errors = [&](double h) {
    double eq = 0.0, eqd = 0.0;
    Eigen::VectorXd q, qd;
    for (int i = 1; i < 20; ++i) {
      const double t = 0.2 + h * i / 20.0;
      quintic_hermite(end(0.2), end(0.2 + h), t, q, qd);
      eq = std::max(eq, std::abs(q[0] - std::sin(3.0 * t)));
      eqd = std::max(eqd, std::abs(qd[0] - 3.0 * std::cos(3.0 * t)));
    }
    return std::pair{eq, eqd};
  };
  const auto [q1, qd1] = errors(0.2);
  const auto [q2, qd2] = errors(0.1);
  // Halving h divides the error by 2^6 = 64 in q and 2^5 = 32 in qd (asymptotically; 45 and 22
  // leave room for the higher-order terms at these step sizes).
  EXPECT_GT(q1 / q2, 45.0) << q1 << " " << q2;
  EXPECT_GT(qd1 / qd2, 22.0) << qd1 << " " << qd2;
  EXPECT_LT(q1, 1e-5);
}

/// qdd = -omega^2 q: q = cos(omega t), qd = -omega sin(omega t) from q = 1, qd = 0.
void expect_oscillator(IntegratorMethod scheme, double rel_tol, double max_step, double bound) {
  const double omega = 2.0;
  planning::IntegratorSettings settings;
  settings.scheme = scheme;
  settings.rel_tol = rel_tol;
  settings.abs_tol = 1e-3 * rel_tol;
  settings.max_step = max_step;
  planning::Integrator integrator(
      1, [&](double, const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd& qdd) { qdd = -omega * omega * q; },
      settings);
  integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  double worst = 0.0;
  Eigen::VectorXd q, qd;
  for (double t1 = 0.0; t1 < 5.0;) {
    const auto [a, b] = integrator.step();
    t1 = b;
    for (int i = 0; i <= 10; ++i) {  // inside the step through the dense output
      const double t = a + (b - a) * i / 10.0;
      integrator.state_at(t, q, qd);
      worst = std::max({worst, std::abs(q[0] - std::cos(omega * t)), std::abs(qd[0] + omega * std::sin(omega * t))});
    }
  }
  EXPECT_LT(worst, bound) << "scheme " << static_cast<int>(scheme) << " max step " << max_step;
  EXPECT_GT(integrator.rhs_evaluations(), 0);
}

TEST(IntegratorScheme, BothSchemesFollowAnOscillatorInsideTheirSteps) {
  // Global error over 5 s (1.6 periods) within a few hundred times the relative tolerance.
  // Steps of 0.1 s keep the quintic's own error, (omega h)^6 / 46080 = 1.4e-9 here, below it.
  expect_oscillator(IntegratorMethod::kDormandPrince54, 1e-8, 0.1, 1e-6);
  expect_oscillator(IntegratorMethod::kFehlberg78, 1e-8, 0.1, 1e-6);
}

// A PlanStop raised at a trial stage rejects the step (docs/design.md, "Outcomes at trial
// stages"). The oscillator q'' = -omega^2 q (omega = 10, q(0) = 1) never has |q| above 1 nor |qd|
// above omega, but the first step of 0.5 s predicts stage states of q = -7, qd = 160: a right-hand
// side that stops the plan for |q| > 1.5 or |qd| > 2 omega must not end it there. The same
// right-hand side stops for q < -0.5, which the solution reaches at t* = acos(-0.5) / omega: that
// outcome is the plan's, raised once the steps have shrunk to it (the last accepted step ends
// within 1e-6 s before t*; the smallest retried step is 1e-9 s).
void expect_stage_outcomes_retried(IntegratorMethod scheme) {
  const double omega = 10.0;
  bool stage_stopped = false;
  planning::Integrator integrator(
      1,
      [&](double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& qdd) {
        if (std::abs(q[0]) > 1.5 || std::abs(qd[0]) > 2.0 * omega) {
          stage_stopped = true;
          throw PlanStop(PlanStatus::kJointLimitReached, "a stage beyond the motion");
        }
        if (q[0] < -0.5) throw PlanStop(PlanStatus::kContact, "the solution itself");
        qdd.resize(1);
        qdd[0] = -omega * omega * q[0];
      },
      {scheme, 1e-8, 1e-10, 0.5, 0.5});
  integrator.initialize(0.0, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1));
  const double t_star = std::acos(-0.5) / omega;
  double t_end = 0.0;
  try {
    for (;;) t_end = integrator.step().second;
  } catch (const PlanStop& stop) {
    EXPECT_EQ(stop.status(), PlanStatus::kContact) << "scheme " << static_cast<int>(scheme);
  }
  EXPECT_TRUE(stage_stopped) << "the first step's stages went beyond the motion";
  EXPECT_LE(t_end, t_star);
  EXPECT_GT(t_end, t_star - 1e-6) << "scheme " << static_cast<int>(scheme);
}

TEST(IntegratorScheme, AnOutcomeAtATrialStageRejectsTheStep) {
  expect_stage_outcomes_retried(IntegratorMethod::kDormandPrince54);
  expect_stage_outcomes_retried(IntegratorMethod::kFehlberg78);
}

double max_difference(const PlanResult& a, const PlanResult& b, bool velocities) {
  double worst = 0.0;
  const std::size_t n = std::min(a.samples.size(), b.samples.size()) - 1;  // the last is the stop time
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(a.samples[i].t, b.samples[i].t, 1e-12);
    const auto& x = velocities ? a.samples[i].qd : a.samples[i].q;
    const auto& y = velocities ? b.samples[i].qd : b.samples[i].q;
    worst = std::max(worst, (x - y).cwiseAbs().maxCoeff());
  }
  return worst;
}

class Fehlberg78Plan : public ::testing::TestWithParam<Method> {};

TEST_P(Fehlberg78Plan, Case1MatchesTheDefaultIntegrator) {
  SceneModel scene = load_scene(std::string(TANDEM_SOURCE_DIR) + "/scenes/paper-case1.yaml");
  scene.generator.method = GetParam();
  const PlanResult reference = plan(scene);
  // The settings docs/PERFORMANCE.md measures: rtol 1e-11 brings its position error to the
  // default's (~1.3e-8 rad against a 1e-12 Dormand-Prince run); steps up to 0.2 s.
  scene.generator.integrator = IntegratorMethod::kFehlberg78;
  scene.generator.rel_tol = 1e-11;
  scene.generator.abs_tol = 1e-12;
  scene.generator.max_step_s = 0.2;
  const PlanResult r = plan(scene);
  ASSERT_TRUE(reference.converged && r.converged) << r.message;
  // Final times: the done-when bound of issue 12 (measured: 1e-8 s apart).
  EXPECT_NEAR(r.final_time_s, reference.final_time_s, 1e-4);
  ASSERT_EQ(r.samples.size(), reference.samples.size());
  // States at the 100 Hz samples: measured 1.1e-8 (q) and 1.2e-6 (qd, the Hermite output's
  // derivative); the bounds leave 10x.
  EXPECT_LT(max_difference(r, reference, false), 1e-7);
  EXPECT_LT(max_difference(r, reference, true), 1e-5);
  std::printf("%s: T %.9f s against %.9f s; %ld against %ld right-hand sides\n", method_name(GetParam()),
              r.final_time_s, reference.final_time_s, r.rhs_evaluations, reference.rhs_evaluations);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, Fehlberg78Plan, ::testing::Values(Method::kLeaderFollower, Method::kCentralized));

}  // namespace
}  // namespace tandem
