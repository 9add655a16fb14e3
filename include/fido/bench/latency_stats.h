// Wall-time statistics of one call site (choose_action or reward) over many calls, in
// microseconds: exact count, sum, min and max, and a log-binned histogram for quantiles.
//
// The histogram has 64 bins per octave from about 1 ns to about 18 minutes, so a quantile is
// exact to within 0.6 % (half a bin), clamped to the observed [min, max]. It has a fixed size
// whatever the number of calls, and merging is exact, so per-run statistics fold into per-task
// ones without keeping every sample.
#pragma once

#include <cstdint>
#include <vector>

namespace fido::bench {

class LatencyStats {
 public:
  // Records one call's duration. Negative or non-finite values count as 0.
  void add(double microseconds);
  // Adds all of `other`'s calls to this.
  void merge(const LatencyStats& other);

  std::uint64_t count() const { return count_; }
  double sum_us() const { return sum_; }
  double min_us() const { return count_ == 0 ? 0.0 : min_; }
  double max_us() const { return count_ == 0 ? 0.0 : max_; }
  // 0 when empty.
  double mean_us() const;
  // Nearest-rank quantile, q in [0, 1]: the bin holding the ceil(q * count)-th smallest call
  // (exactly the minimum or maximum for the first and last rank).
  // 0 when empty. Throws std::invalid_argument for q outside [0, 1].
  double quantile_us(double q) const;

 private:
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
  std::vector<std::uint64_t> bins_;  // empty until the first add()
};

}  // namespace fido::bench
