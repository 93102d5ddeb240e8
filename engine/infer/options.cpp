// Validation of the inference options: each names the first bad field.
#include <cmath>
#include <string>

#include "engine/infer/inference.hpp"
#include "engine/infer/rng.hpp"

namespace ksmc::engine {
namespace {
std::string prefixed(const std::string& prefix, const std::string& err) {
  return err.empty() ? err : prefix + err;
}
bool probability(double p) { return std::isfinite(p) && p >= 0 && p <= 1; }
}  // namespace

std::uint64_t derive_chain_seed(std::uint64_t seed, std::uint64_t stream) {
  return infer_detail::derive_seed(seed, stream);
}

std::string SamplerOptions::validate() const {
  if (samples == 0) {
    if (target_error <= 0) return "target_error: must be > 0";
    if (min_samples == 0) return "min_samples: must be at least 1";
    if (max_samples < min_samples) return "max_samples: must be at least min_samples";
  }
  if (!std::isfinite(target_error) || target_error < 0) return "target_error: must be >= 0";
  if (!(max_rhat > 1)) return "max_rhat: must be > 1";
  if (!std::isfinite(min_ess) || min_ess < 0) return "min_ess: must be >= 0";
  if (chains == 0) return "chains: must be at least 1";
  if (!std::isfinite(max_seconds) || max_seconds < 0) {
    return "max_seconds: must be >= 0 (0 = no bound)";
  }
  if (exact_below_bits > 30) return "exact_below_bits: must be at most 30";
  return {};
}

std::string McSatOptions::validate() const {
  if (std::string e = sampler.validate(); !e.empty()) return prefixed("sampler.", e);
  if (!probability(walksat_probability)) return "walksat_probability: must be in [0, 1]";
  if (!probability(walksat_noise)) return "walksat_noise: must be in [0, 1]";
  if (!std::isfinite(temperature) || temperature <= 0) return "temperature: must be > 0";
  if (!probability(pair_probability)) return "pair_probability: must be in [0, 1]";
  if (!std::isfinite(flips_per_atom) || flips_per_atom <= 0) return "flips_per_atom: must be > 0";
  return {};
}

std::string GibbsOptions::validate() const { return prefixed("sampler.", sampler.validate()); }

std::string MaxWalkSatOptions::validate() const {
  if (tries == 0) return "tries: must be at least 1";
  if (max_flips == 0) return "max_flips: must be at least 1";
  if (!probability(noise)) return "noise: must be in [0, 1]";
  if (!std::isfinite(max_seconds) || max_seconds < 0) {
    return "max_seconds: must be >= 0 (0 = no bound)";
  }
  return {};
}

}  // namespace ksmc::engine
