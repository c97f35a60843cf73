#pragma once
// Instantiates accumulate_jet_fixed for the supported sizes (kept short: each size compiles the
// terms once more).

#include <type_traits>

#include "core/check.hpp"
#include "generator/limits.hpp"

namespace tandem::gen {

/// Calls f(std::integral_constant<int, N>) with the smallest supported jet size N >= n (n >= 1).
template <class F>
void with_jet_size(int n, F&& f) {
  if (n <= 1) return f(std::integral_constant<int, 1>{});
  if (n <= 2) return f(std::integral_constant<int, 2>{});
  if (n <= 3) return f(std::integral_constant<int, 3>{});
  if (n <= 4) return f(std::integral_constant<int, 4>{});
  if (n <= 6) return f(std::integral_constant<int, 6>{});
  if (n <= 8) return f(std::integral_constant<int, 8>{});
  if (n <= 12) return f(std::integral_constant<int, 12>{});
  if (n <= 16) return f(std::integral_constant<int, 16>{});
  static_assert(kMaxJetVariables == 24, "instantiate the jet sizes up to kMaxJetVariables");
  TANDEM_CHECK(n <= kMaxJetVariables, "an index term over " + std::to_string(n) +
                                          " variables (check_generator_limits lets none through)");
  return f(std::integral_constant<int, 24>{});
}

template <class Term>
void accumulate_jet(std::span<const int> vars, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                    Term&& h, IndexJet& out) {
  if (vars.empty()) return;
  with_jet_size(static_cast<int>(vars.size()),
                [&](auto N) { accumulate_jet_fixed<decltype(N)::value>(vars, q, qdot, h, out); });
}

}  // namespace tandem::gen
