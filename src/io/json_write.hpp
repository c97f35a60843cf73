#pragma once
// Numbers as tandem's JSON files write them (summary.json, clearance.json, sweep summaries).

#include <cmath>

#include <nlohmann/json.hpp>

namespace tandem::io_detail {

/// `value`, or null where it is infinite or NaN (JSON has neither).
template <class Json>
Json finite_or_null(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

}  // namespace tandem::io_detail
