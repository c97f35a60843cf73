#pragma once
// Instantiates accumulate_jet_fixed for the supported sizes (kept short: each size compiles the
// terms once more).

#include "core/check.hpp"
#include "generator/limits.hpp"

namespace tandem::gen {

template <class Term>
void accumulate_jet(const std::vector<int>& vars, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                    Term&& h, IndexJet& out) {
  const int n = static_cast<int>(vars.size());
  if (n == 0) return;
  if (n <= 1) return accumulate_jet_fixed<1>(vars, q, qdot, h, out);
  if (n <= 2) return accumulate_jet_fixed<2>(vars, q, qdot, h, out);
  if (n <= 3) return accumulate_jet_fixed<3>(vars, q, qdot, h, out);
  if (n <= 4) return accumulate_jet_fixed<4>(vars, q, qdot, h, out);
  if (n <= 6) return accumulate_jet_fixed<6>(vars, q, qdot, h, out);
  if (n <= 8) return accumulate_jet_fixed<8>(vars, q, qdot, h, out);
  if (n <= 12) return accumulate_jet_fixed<12>(vars, q, qdot, h, out);
  if (n <= 16) return accumulate_jet_fixed<16>(vars, q, qdot, h, out);
  static_assert(kMaxJetVariables == 24, "instantiate accumulate_jet_fixed up to kMaxJetVariables");
  TANDEM_CHECK(n <= kMaxJetVariables, "an index term over " + std::to_string(n) +
                                          " variables (check_generator_limits lets none through)");
  return accumulate_jet_fixed<24>(vars, q, qdot, h, out);
}

}  // namespace tandem::gen
