// Gibbs sampling with block moves for mutex blocks, Rao-Blackwellized estimates, started from a
// state satisfying the hard features; states violating a hard feature are never entered.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "engine/infer/chains.hpp"
#include "engine/infer/conditionals.hpp"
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
  GibbsChain(const GroundNetwork& net, const SamplingPlan& plan, std::uint64_t seed,
             const HardInitOptions& init)
      : net_(&net),
        ties_(&plan.ties),
        soft_ties_(&plan.soft_ties),
        soft_pairs_(&plan.soft_pairs),
        vars_(&plan.variables),
        state_(net),
        rng_(seed),
        cur_(net.num_atoms(), 0.0) {
    {
      SatState sat(net);
      init_hard_satisfying(sat, net, rng_, plan.atoms, plan.features, plan.propagation, init);
      state_.assign(sat.values());
    }
    // Atoms fixed by propagation keep their value; the others are sampling variables.
    for (std::uint32_t a : plan.atoms) cur_[a] = state_.value(a) ? 1.0 : 0.0;
  }

  void step() override {
    for (const Variable& v : *vars_) {
      if (v.is_block) {
        block_update(v.id);
      } else if (v.is_group) {
        group_update(ties_->group(v.id));
      } else {
        atom_update(v.id);
      }
    }
    // Block moves over the soft-tied groups (engine/infer/tie_groups.hpp); the estimates come
    // from the sweep above.
    for (std::uint32_t g = 0; g < soft_ties_->size(); ++g) {
      auto group = soft_ties_->group(g);
      if (rng_.chance(group_flip_probability(state_, group))) {
        for (std::uint32_t a : group) state_.flip(a);
      }
    }
    for (const auto& [g1, g2] : *soft_pairs_) {
      pair_group_move(state_, soft_ties_->group(g1), soft_ties_->group(g2), rng_,
                      [this](std::uint32_t a) { state_.flip(a); });
    }
  }

  [[nodiscard]] std::span<const double> current() const override { return cur_; }

 private:
  void atom_update(std::uint32_t x) {
    const double p_flip = flip_probability(state_, x);
    cur_[x] = state_.value(x) ? 1.0 - p_flip : p_flip;
    if (rng_.chance(p_flip)) state_.flip(x);
  }

  // The atoms of a tie group flip together (engine/infer/tie_groups.hpp).
  void group_update(std::span<const std::uint32_t> group) {
    const double p_flip = group_flip_probability(state_, group);
    for (std::uint32_t a : group) cur_[a] = state_.value(a) ? 1.0 - p_flip : p_flip;
    if (rng_.chance(p_flip)) {
      for (std::uint32_t a : group) state_.flip(a);
    }
  }

  // P(block's true atom = y) ∝ exp(score with y true), over the choices that keep the hard
  // features (the move Alchemy gets wrong: it weighs atoms by their own flip probabilities).
  void block_update(std::uint32_t b) {
    const std::size_t current = block_distribution(state_, b, weights_);
    auto atoms = net_->block_atoms(b);
    for (std::size_t i = 0; i < atoms.size(); ++i) cur_[index(atoms[i])] = weights_[i];
    double u = rng_.uniform();
    std::size_t pick = current;
    for (std::size_t i = 0; i < weights_.size(); ++i) {
      if (u < weights_[i]) {
        pick = i;
        break;
      }
      u -= weights_[i];
    }
    if (weights_[pick] == 0) pick = current;  // rounding landed on an excluded choice
    set_block_choice(state_, b, pick);
  }

  const GroundNetwork* net_;
  const TieGroups* ties_;
  const TieGroups* soft_ties_;
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>* soft_pairs_;
  const std::vector<Variable>* vars_;
  WorldState state_;
  Rng rng_;
  std::vector<double> cur_;
  std::vector<double> weights_;
};

}  // namespace

InferenceResult infer_gibbs(const GroundNetwork& net, const GibbsOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid Gibbs options: " + err);
  }
  HardInitOptions init;
  init.cancel = options.sampler.cancel;
  init.max_seconds = options.sampler.max_seconds;
  return run_sampler(net, options.sampler, "gibbs", "Gibbs sweeps",
                     [&](const SamplingPlan& plan, std::uint64_t seed) -> std::unique_ptr<Chain> {
                       return std::make_unique<GibbsChain>(net, plan, seed, init);
                     });
}

}  // namespace ksmc::engine
