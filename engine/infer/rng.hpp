#pragma once
/// Random numbers for the samplers: a 64-bit Mersenne Twister behind a small interface whose
/// outputs are defined bit for bit here (std distributions differ between standard libraries), so a
/// seed gives the same run everywhere.

#include <cstdint>
#include <random>

namespace ksmc::engine::infer_detail {

/// SplitMix64 finalizer (Steele, Lea & Flood 2014): decorrelates nearby seeds.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed of stream `stream` (a chain, a try) derived from a base seed.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return mix64(mix64(seed) ^ mix64(stream + 0x5851F42D4C957F2Dull));
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n), n >= 1 (multiply-shift on the high 32 bits).
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((gen_() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }

 private:
  std::mt19937_64 gen_;
};

}  // namespace ksmc::engine::infer_detail
