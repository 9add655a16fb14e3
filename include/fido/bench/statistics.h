// Figures over a set of runs (docs/benchmark.md): quantiles of iterations with unsolved runs
// counted as +infinity, and the share of runs solved by each iteration.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace fido::bench {

// Nearest-rank quantile of the runs' iterations, unsolved runs (nullopt) counting as +infinity:
// the smallest x such that at least ceil(q * N) of the N runs took x iterations or fewer. It is
// nullopt when that rank falls on an unsolved run, i.e. the median (q = 0.5) is undefined exactly
// when more than half of the runs are unsolved, the 90th percentile when more than 10 % are.
// nullopt for no runs. Throws std::invalid_argument for q outside (0, 1].
std::optional<std::size_t> iteration_quantile(std::span<const std::optional<std::size_t>> runs,
                                              double q);

std::size_t solved_count(std::span<const std::optional<std::size_t>> runs);

// Element i - 1 is the share of runs solved by iteration i, for i = 1..cap. All zeros for no runs.
std::vector<double> solved_share_curve(std::span<const std::optional<std::size_t>> runs,
                                       std::size_t cap);

}  // namespace fido::bench
