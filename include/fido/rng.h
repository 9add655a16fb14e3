// Seeded pseudo-random numbers for everything the library draws.
//
// The library never uses a global generator, rand() or a time-based seed: every learner owns an
// Rng seeded from its config, so the same seed gives the same run on every platform. The
// generator is xoshiro256** (Blackman & Vigna 2018), seeded through SplitMix64. Its whole state is
// four 64-bit words, which makes it cheap to save with a model. The distributions are written out
// here rather than taken from <random>, whose distributions differ between standard libraries.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fido {

class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : state_) word = split_mix64(x);
  }

  // Uniform 64-bit integer.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n); n must be > 0. Scales 53 random bits, which is unbiased to within
  // n / 2^53 and needs no 128-bit arithmetic (32-bit ARM targets have none).
  std::size_t below(std::size_t n) {
    const auto i = static_cast<std::size_t>(uniform() * static_cast<double>(n));
    return i < n ? i : n - 1;
  }

  // Standard normal by Box-Muller (no cached second value, so the state stays four words).
  double normal() { return normal_in<double>(); }

  // The same draw with Box-Muller's log, sqrt and cos computed in T (double or float): float
  // builds use it so that a single-precision FPU does not emulate double log and cos (thousands
  // of instructions each on a Cortex-M4F). normal_in<double>() is normal(), bit for bit.
  template <class T>
  T normal_in() {
    T u1 = static_cast<T>(uniform());
    const T smallest = sizeof(T) == sizeof(float) ? T(1e-30f) : T(1e-300);
    if (u1 < smallest) u1 = smallest;
    const T u2 = static_cast<T>(uniform());
    return std::sqrt(T(-2) * std::log(u1)) * std::cos(static_cast<T>(6.283185307179586) * u2);
  }

  bool coin() { return (next_u64() >> 63) != 0; }

  const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

  friend bool operator==(const Rng&, const Rng&) = default;

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t split_mix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  State state_{};
};

}  // namespace fido
