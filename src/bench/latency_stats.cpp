#include "fido/bench/latency_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fido::bench {
namespace {

constexpr int kBinsPerOctave = 64;
constexpr int kMinExponent = -10;  // 2^-10 µs ≈ 1 ns
constexpr int kOctaves = 40;       // up to 2^30 µs ≈ 18 min
constexpr std::size_t kBins = static_cast<std::size_t>(kBinsPerOctave) * kOctaves;

std::size_t bin_of(double us) {
  if (!(us > 0.0)) return 0;
  const double position = (std::log2(us) - kMinExponent) * kBinsPerOctave;
  if (position <= 0.0) return 0;
  if (position >= static_cast<double>(kBins - 1)) return kBins - 1;
  return static_cast<std::size_t>(position);
}

// The geometric middle of a bin.
double bin_value(std::size_t bin) {
  return std::exp2(kMinExponent + (static_cast<double>(bin) + 0.5) / kBinsPerOctave);
}

}  // namespace

void LatencyStats::add(double microseconds) {
  const double us = std::isfinite(microseconds) && microseconds > 0.0 ? microseconds : 0.0;
  if (bins_.empty()) bins_.assign(kBins, 0);
  min_ = count_ == 0 ? us : std::min(min_, us);
  max_ = count_ == 0 ? us : std::max(max_, us);
  ++count_;
  sum_ += us;
  ++bins_[bin_of(us)];
}

void LatencyStats::merge(const LatencyStats& other) {
  if (other.count_ == 0) return;
  if (bins_.empty()) bins_.assign(kBins, 0);
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  count_ += other.count_;
  sum_ += other.sum_;
  for (std::size_t i = 0; i < kBins; ++i) bins_[i] += other.bins_[i];
}

double LatencyStats::mean_us() const {
  return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_);
}

double LatencyStats::quantile_us(double q) const {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("LatencyStats::quantile_us: q must be in [0, 1], got " +
                                std::to_string(q));
  }
  if (count_ == 0) return 0.0;
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_) - 1e-9)));
  // The extreme ranks are known exactly.
  if (rank >= count_) return max_;
  if (rank == 1) return min_;
  std::uint64_t seen = 0;
  for (std::size_t bin = 0; bin < kBins; ++bin) {
    seen += bins_[bin];
    if (seen >= rank) return std::clamp(bin_value(bin), min_, max_);
  }
  return max_;
}

}  // namespace fido::bench
