#pragma once
/// The random stream of the scene generator: SplitMix64 (Steele, Lea and Flood, 2014) with
/// uniform and Box-Muller normal draws written out, so that a seed gives the same scenes with any
/// standard library (std:: distributions are implementation-defined).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace ksmc::scene {

class SynthRng {
 public:
  explicit SynthRng(std::uint64_t seed) : state_(seed) {}
  /// A stream derived from a seed and a stream number (independent for different numbers).
  static SynthRng stream(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
    SynthRng a(seed);
    SynthRng b(a.next() ^ (index * 0x9E3779B97F4A7C15ULL));
    SynthRng c(b.next() ^ (stream * 0xD1B54A32D192ED03ULL));
    return SynthRng(c.next());
  }
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int integer(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller; one draw per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace ksmc::scene
