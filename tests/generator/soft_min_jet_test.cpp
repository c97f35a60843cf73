// The soft minimum's jet (generator/soft_min_jet.hpp) against finite differences of its own
// lower orders, on seeded random cubic terms d_i(q) = a_i + b_i . q + q^T C_i q / 2 + e_i (c_i . q)^3,
// whose jets are exact: the gradient against central differences of the value, the Hessian
// against central differences of the gradient, D^3 D[qd, qd, .] against central differences of
// qd^T Hess D qd. Step h = 1e-5 (central differences' truncation ~h^2 |D'''| ~ 1e-9 with these
// O(1) coefficients and k = 0.05, the terms' weights moving by exp(O(h / k))), tolerance 1e-6
// relative to max(1, |value|) (the 1 / k^2 terms make D''' up to a few hundred here).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "generator/chain_linear_form.hpp"
#include "generator/soft_min_jet.hpp"

namespace tandem::gen {
namespace {

struct CubicTerm {
  double a, e;
  Eigen::VectorXd b, c;
  Eigen::MatrixXd C;
  void jet(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, IndexJet& out) const {
    const int n = static_cast<int>(q.size());
    out.reset(n);
    const double cq = c.dot(q), cqd = c.dot(qd);
    out.value = a + b.dot(q) + 0.5 * q.dot(C * q) + e * cq * cq * cq;
    out.grad = b + C * q + 3.0 * e * cq * cq * c;
    out.hess = C + 6.0 * e * cq * c * c.transpose();
    out.third = 6.0 * e * cqd * cqd * c;
  }
};

struct SoftMinCase {
  std::vector<CubicTerm> terms;
  double k;
  Eigen::VectorXd qd;
  IndexJet at(const Eigen::VectorXd& q) const {
    std::vector<IndexJet> jets(terms.size());
    for (std::size_t i = 0; i < terms.size(); ++i) terms[i].jet(q, qd, jets[i]);
    IndexJet out;
    SoftMinWorkspace ws;
    soft_min_jet(jets, k, qd, out, ws);
    // The mixing part is -(1/k) sum w_i delta_i delta_i^T: symmetric and negative semi-definite.
    EXPECT_LT((ws.mixing - ws.mixing.transpose()).norm(), 1e-12);
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ws.mixing).eigenvalues().maxCoeff(), 1e-10);
    return out;
  }
};

TEST(SoftMinJet, DerivativesAgreeWithFiniteDifferences) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kN = 5;
  constexpr double kH = 1e-5, kTol = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    SoftMinCase c;
    c.k = 0.05;
    c.qd = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
    const int terms = 1 + trial % 5;
    for (int i = 0; i < terms; ++i) {
      CubicTerm t;
      t.a = 0.3 + 0.05 * u(rng);  // within a few k of each other: every weight matters
      t.e = u(rng);
      t.b = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
      t.c = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
      const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(kN, kN, [&] { return u(rng); });
      t.C = M + M.transpose();
      c.terms.push_back(t);
    }
    const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(kN, [&] { return 0.2 * u(rng); });
    const IndexJet j = c.at(q);
    // The value is the soft minimum itself, below the minimum by at most k ln(n).
    double lowest = 1e9, sum = 0.0;
    for (const CubicTerm& t : c.terms) {
      IndexJet d;
      t.jet(q, c.qd, d);
      lowest = std::min(lowest, d.value);
      sum += std::exp(-d.value / c.k);
    }
    EXPECT_NEAR(j.value, -c.k * std::log(sum), 1e-12);
    EXPECT_LE(j.value, lowest + 1e-15);
    EXPECT_GE(j.value, lowest - c.k * std::log(static_cast<double>(terms)) - 1e-12);
    for (int v = 0; v < kN; ++v) {
      Eigen::VectorXd qp = q, qm = q;
      qp[v] += kH;
      qm[v] -= kH;
      const IndexJet jp = c.at(qp), jm = c.at(qm);
      EXPECT_NEAR(j.grad[v], (jp.value - jm.value) / (2 * kH), kTol) << "trial " << trial << " var " << v;
      for (int w = 0; w < kN; ++w)
        EXPECT_NEAR(j.hess(w, v), (jp.grad[w] - jm.grad[w]) / (2 * kH), kTol * std::max(1.0, std::abs(j.hess(w, v)))) << "trial " << trial;
      const double Qp = c.qd.dot(jp.hess * c.qd), Qm = c.qd.dot(jm.hess * c.qd);
      EXPECT_NEAR(j.third[v], (Qp - Qm) / (2 * kH), kTol * std::max(1.0, std::abs(j.third[v]))) << "trial " << trial << " var " << v;
    }
    EXPECT_LT((j.hess - j.hess.transpose()).norm(), 1e-12);
  }
}

// add_soft_min_chain_jet (the penalties' closed form) is the same function as soft_min_jet over
// the terms' add_chain_form_jet jets: seeded random forms on two robots of a 16-coordinate block,
// both sides on one robot (a self pair) and one side static; agreement to rounding (1e-9
// relative: the two sum the same terms in other orders). The closed form with the sides' chain
// headings given (as CollisionPenalty passes them; often more than the terms use) and a
// workspace kept across trials of other term counts gives the same bits.
TEST(SoftMinJet, ClosedFormOfChainTermsMatchesTheGenericJet) {
  SoftMinWorkspace ws_kept;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr int kN = 16;
  const std::array<std::array<int, 2>, 3> layouts = {{{0, 8}, {8, 8}, {-1, 0}}};
  for (int trial = 0; trial < 30; ++trial) {
    const std::array<int, 2> offsets = layouts[trial % 3];
    const Eigen::VectorXd q = Eigen::VectorXd::NullaryExpr(kN, [&] { return 2.0 * u(rng); });
    const Eigen::VectorXd qd = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
    std::vector<SoftMinTerm> terms(1 + trial % 6);
    std::vector<IndexJet> jets(terms.size());
    for (std::size_t i = 0; i < terms.size(); ++i) {
      terms[i].constant = 0.3 + 0.02 * u(rng);
      jets[i].reset(kN);
      jets[i].value = terms[i].constant;
      for (int side = 0; side < 2; ++side) {
        if (offsets[side] < 0) continue;
        ChainLinearForm& f = terms[i].forms[side];
        f.n_x = 0.1 * u(rng);
        f.n_y = 0.1 * u(rng);
        for (int m = 0; m < 1 + (trial + static_cast<int>(i)) % 4; ++m) f.add_turned(m, f.n_x, f.n_y, 0.3 * u(rng), 0.3 * u(rng));
        add_chain_form_jet(f, offsets[side], q.data() + offsets[side], qd.data() + offsets[side], jets[i]);
      }
    }
    const double k = 0.01;
    IndexJet generic, closed;
    SoftMinWorkspace ws_generic, ws_closed;
    soft_min_jet(jets, k, qd, generic, ws_generic);
    add_soft_min_chain_jet(terms, offsets, k, q, qd, closed, ws_closed);
    const auto close = [](const auto& a, const auto& b) { return (a - b).norm() <= 1e-9 * (1.0 + a.norm()); };
    EXPECT_NEAR(closed.value, generic.value, 1e-12) << "trial " << trial;
    EXPECT_TRUE(close(closed.grad, generic.grad)) << "trial " << trial;
    EXPECT_TRUE(close(closed.hess, generic.hess)) << "trial " << trial;
    EXPECT_TRUE(close(closed.third, generic.third)) << "trial " << trial;
    EXPECT_TRUE(close(ws_closed.mixing, ws_generic.mixing)) << "trial " << trial;
    if (terms.size() > 1) EXPECT_GT(ws_closed.mixing.norm(), 0.0);  // (one term: D is that term)
    std::array<ChainHeadings, 2> given_headings;
    std::array<const ChainHeadings*, 2> given{nullptr, nullptr};
    for (int side = 0; side < 2; ++side)
      if (offsets[side] >= 0) {
        // 4 headings: the most the terms use.
        given_headings[side] = ChainHeadings(q.data() + offsets[side], qd.data() + offsets[side], 4);
        given[side] = &given_headings[side];
      }
    // The active columns: of each side with a form, x, y and the variables of the headings its
    // terms use; the jet and the mixing part are exactly zero in every other row and column (the
    // penalties compose over the active ones only).
    std::array<int, 2> used{0, 0};
    for (const SoftMinTerm& t : terms)
      for (int side = 0; side < 2; ++side) used[side] = std::max(used[side], t.forms[side].headings);
    const ActiveColumns active = add_soft_min_chain_jet(terms, offsets, k, q, qd, closed, ws_closed);
    std::vector<bool> is_active(kN, false);
    for (int a = 0; a < active.count; ++a) {
      if (a > 0) EXPECT_LT(active.index[a - 1], active.index[a]) << "trial " << trial;  // ascending
      is_active[active.index[a]] = true;
    }
    int expected = 0;
    for (int v = 0; v < kN; ++v) {
      bool touched = false;
      for (int side = 0; side < 2; ++side) {
        const int o = offsets[side];
        if (o < 0 || v < o || v >= o + 8) continue;
        const int local = v - o;  // x, y, theta, two wheels, three joints
        touched = touched || local <= 2 || (local >= 5 && local - 4 < used[side]);
      }
      expected += touched;
      EXPECT_EQ(is_active[v], touched) << "trial " << trial << " coordinate " << v;
      if (is_active[v]) continue;
      EXPECT_EQ(closed.grad[v], 0.0) << "trial " << trial;
      EXPECT_EQ(closed.third[v], 0.0) << "trial " << trial;
      EXPECT_TRUE((closed.hess.row(v).array() == 0.0).all() && (closed.hess.col(v).array() == 0.0).all() &&
                  (ws_closed.mixing.row(v).array() == 0.0).all() && (ws_closed.mixing.col(v).array() == 0.0).all())
          << "trial " << trial << " coordinate " << v;
    }
    EXPECT_EQ(active.count, expected) << "trial " << trial;
    IndexJet kept;
    add_soft_min_chain_jet(terms, offsets, k, q, qd, kept, ws_kept, given);
    EXPECT_EQ(kept.value, closed.value) << "trial " << trial;
    EXPECT_TRUE(kept.grad == closed.grad && kept.hess == closed.hess && kept.third == closed.third &&
                ws_kept.mixing == ws_closed.mixing)
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace tandem::gen
