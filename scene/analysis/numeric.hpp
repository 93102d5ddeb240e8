#pragma once
// Small numeric helpers the analysis files share.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace ksmc::scene::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// log(e^a + e^b) without overflow; -inf when both are -inf.
[[nodiscard]] inline double log_add(double a, double b) {
  const double m = std::max(a, b);
  if (m == -kInf) return -kInf;
  return m + std::log1p(std::exp(-std::abs(a - b)));
}

/// Seconds since t0 on the steady clock.
[[nodiscard]] inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace ksmc::scene::detail
