#pragma once
// Numeric constants shared by the modules.

#include <limits>

namespace tandem {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace tandem
