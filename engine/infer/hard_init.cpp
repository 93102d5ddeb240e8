#include "engine/infer/hard_init.hpp"

#include <algorithm>
#include <string>

#include "engine/infer/inference.hpp"

namespace ksmc::engine::infer_detail {

void init_hard_satisfying(SatState& sat, const GroundNetwork& net, Rng& rng,
                          std::span<const std::uint32_t> atoms,
                          std::span<const std::uint32_t> features, const HardInitOptions& options) {
  const std::uint64_t flips =
      options.flips > 0
          ? options.flips
          : std::max<std::uint64_t>(100'000, 100 * static_cast<std::uint64_t>(net.num_clauses()));
  for (std::uint32_t t = 0; t < options.tries; ++t) {
    sat.clear_active();
    sat.randomize_with_propagation(rng, atoms);
    for (std::uint32_t f : features) {
      if (net.feature(f).hard) sat.activate_feature(f);
    }
    if (sat.solve(rng, flips, options.noise)) {
      sat.clear_active();
      return;
    }
  }
  sat.clear_active();
  throw InferenceError("no state satisfying all hard formulas was found (" +
                       std::to_string(options.tries) + " tries of " + std::to_string(flips) +
                       " WalkSAT flips); the hard formulas may contradict each other or the "
                       "evidence");
}

}  // namespace ksmc::engine::infer_detail
