#include "fido/bench/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fido::bench {

std::optional<std::size_t> iteration_quantile(std::span<const std::optional<std::size_t>> runs,
                                              double q) {
  if (!(q > 0.0 && q <= 1.0)) {
    throw std::invalid_argument("iteration_quantile: q must be in (0, 1], got " +
                                std::to_string(q));
  }
  if (runs.empty()) return std::nullopt;
  std::vector<std::size_t> solved;
  solved.reserve(runs.size());
  for (const auto& run : runs) {
    if (run) solved.push_back(*run);
  }
  // The small epsilon keeps 0.9 * 400 at rank 360 despite rounding.
  const auto rank = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(runs.size()) - 1e-9)));
  if (rank > solved.size()) return std::nullopt;  // the rank falls on an unsolved (+inf) run
  std::nth_element(solved.begin(), solved.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   solved.end());
  return solved[rank - 1];
}

std::size_t solved_count(std::span<const std::optional<std::size_t>> runs) {
  return static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [](const auto& run) { return run.has_value(); }));
}

std::vector<double> solved_share_curve(std::span<const std::optional<std::size_t>> runs,
                                       std::size_t cap) {
  std::vector<double> curve(cap, 0.0);
  if (runs.empty()) return curve;
  std::vector<std::size_t> solved_at(cap + 1, 0);  // runs solved exactly at iteration i
  for (const auto& run : runs) {
    if (run && *run >= 1 && *run <= cap) ++solved_at[*run];
  }
  std::size_t cumulative = 0;
  for (std::size_t i = 1; i <= cap; ++i) {
    cumulative += solved_at[i];
    curve[i - 1] = static_cast<double>(cumulative) / static_cast<double>(runs.size());
  }
  return curve;
}

}  // namespace fido::bench
