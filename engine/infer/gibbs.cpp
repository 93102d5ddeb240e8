// Gibbs sampling with block moves for mutex blocks, Rao-Blackwellized estimates, started from a
// state satisfying the hard features; states violating a hard feature are never entered.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "engine/infer/chains.hpp"
#include "engine/infer/hard_init.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/plan.hpp"
#include "engine/infer/variables.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine {
namespace {

using namespace infer_detail;

class GibbsChain final : public Chain {
 public:
  GibbsChain(const GroundNetwork& net, const SamplingPlan& plan, std::uint64_t seed)
      : net_(&net), state_(net), rng_(seed), cur_(net.num_atoms(), 0.0) {
    {
      SatState sat(net);
      init_hard_satisfying(sat, net, rng_, plan.atoms, plan.features, {});
      state_.assign(sat.values());
    }
    std::vector<std::uint8_t> block_seen(net.num_blocks(), 0);
    for (std::uint32_t a : plan.atoms) {
      std::uint32_t b = net.atom_block(make_id<AtomId>(a));
      if (b == GroundNetwork::kNoBlock) {
        vars_.push_back({a, false});
      } else if (block_seen[b] == 0) {
        block_seen[b] = 1;
        vars_.push_back({b, true});
      }
    }
  }

  void step() override {
    for (const Variable& v : vars_) {
      if (v.is_block) {
        block_update(v.id);
      } else {
        atom_update(v.id);
      }
    }
  }

  [[nodiscard]] std::span<const double> current() const override { return cur_; }

 private:
  void atom_update(std::uint32_t x) {
    const double s0 = state_.score();
    const std::uint64_t h0 = state_.hard_violations();
    state_.flip(x);
    double p_flip = 0;
    if (state_.hard_violations() <= h0) {
      p_flip = 1.0 / (1.0 + std::exp(s0 - state_.score()));
    }
    const bool flipped_value = state_.value(x);
    cur_[x] = flipped_value ? p_flip : 1.0 - p_flip;
    if (!rng_.chance(p_flip)) state_.flip(x);
  }

  // P(block's true atom = y) ∝ exp(score with y true), over the choices that keep hard features.
  void block_update(std::uint32_t b) {
    auto atoms = net_->block_atoms(b);
    const bool exactly_one = net_->block(b).exactly_one;
    const std::uint32_t t = state_.block_true(b);
    const double s0 = state_.score();
    const std::uint64_t h0 = state_.hard_violations();
    const std::size_t k = atoms.size();
    // Choice i < k: atom i true; choice k: none (at-most-one blocks only).
    const std::size_t nchoice = exactly_one ? k : k + 1;
    logw_.assign(nchoice, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < nchoice; ++i) {
      std::uint32_t y = i < k ? index(atoms[i]) : kNone;
      if (y == t) {
        logw_[i] = 0;
        continue;
      }
      if (t != kNone) state_.flip(t);
      if (y != kNone) state_.flip(y);
      if (state_.hard_violations() <= h0) logw_[i] = state_.score() - s0;
      if (y != kNone) state_.flip(y);
      if (t != kNone) state_.flip(t);
    }
    double mx = *std::max_element(logw_.begin(), logw_.end());
    double total = 0;
    for (double& w : logw_) {
      w = std::exp(w - mx);
      total += w;
    }
    double u = rng_.uniform() * total;
    std::size_t pick = nchoice - 1;
    for (std::size_t i = 0; i < nchoice; ++i) {
      if (u < logw_[i]) {
        pick = i;
        break;
      }
      u -= logw_[i];
    }
    if (logw_[pick] == 0) {
      // Rounding landed on an excluded choice: keep the current one (its weight is positive).
      pick = k;
      for (std::size_t i = 0; i < k; ++i) {
        if (index(atoms[i]) == t) pick = i;
      }
    }
    for (std::size_t i = 0; i < k; ++i) cur_[index(atoms[i])] = logw_[i] / total;
    std::uint32_t y = pick < k ? index(atoms[pick]) : kNone;
    if (y != t) {
      if (t != kNone) state_.flip(t);
      if (y != kNone) state_.flip(y);
    }
  }

  const GroundNetwork* net_;
  WorldState state_;
  Rng rng_;
  std::vector<double> cur_;
  std::vector<Variable> vars_;
  std::vector<double> logw_;
};

}  // namespace

InferenceResult infer_gibbs(const GroundNetwork& net, const GibbsOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid Gibbs options: " + err);
  }
  const auto t0 = std::chrono::steady_clock::now();
  SamplingPlan plan = make_plan(net, options.sampler.exact_below_bits);
  InferenceResult result;
  result.method = "gibbs";
  result.marginals = plan.exact_marginals;
  result.chains = options.sampler.chains;
  if (plan.atoms.empty()) {
    result.message = "every connected component solved exactly; no sampling needed";
  } else {
    SamplingOutcome out =
        run_chains(options.sampler, net.num_atoms(), plan.atoms, plan.query_atoms,
                   [&](std::uint32_t, std::uint64_t seed) -> std::unique_ptr<Chain> {
                     return std::make_unique<GibbsChain>(net, plan, seed);
                   });
    for (std::uint32_t a : plan.atoms) result.marginals[a] = out.mean[a];
    result.samples = out.samples;
    result.rhat = out.rhat;
    result.min_ess = out.min_ess;
    result.converged = std::isnan(out.rhat) || out.rhat < 1.1;
    result.stopped_early = out.stopped_early;
    result.message = std::to_string(out.samples) + " Gibbs sweeps in " +
                     std::to_string(out.chains) + " chain(s)" + plan_note(plan);
    if (out.stopped_early) result.message += "; stopped early (" + out.stop_reason + ")";
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace ksmc::engine
