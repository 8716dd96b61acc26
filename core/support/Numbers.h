#pragma once
// Numbers every layer shares.

#include <limits>

namespace maxload {

/// The unbounded side of a bound (a joint without limits, a free LP column, no distance yet).
constexpr double kInf = std::numeric_limits<double>::infinity();

} // namespace maxload
