// Voted perceptron for MLNs (Singla & Domingos 2005, "Discriminative training of Markov logic
// networks", section 3): the expected counts of the CLL gradient are replaced by the counts in the
// MAP state of the query atoms (MaxWalkSAT here), and the weights returned are the average of the
// weights over all epochs. Each formula's step is divided by its number of groundings (as
// Alchemy's per-weight learning rates), and the Gaussian prior's gradient is added.
#include <chrono>
#include <cmath>

#include "engine/infer/inference.hpp"
#include "engine/learn/learn_internal.hpp"
#include "engine/learn/methods.hpp"

namespace ksmc::engine::learn_detail {

std::optional<LearnResult> learn_perceptron(const Model& model,
                                            const std::vector<TrainingWorld>& worlds,
                                            const LearnOptions& options,
                                            grammar::Diagnostics& diags,
                                            const LearnProgress& progress) {
  const auto t_setup = std::chrono::steady_clock::now();
  auto cws = ground_cll_worlds(model, worlds, options, diags);
  if (!cws) return std::nullopt;
  const double setup =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  const std::vector<std::uint32_t> learned = learned_formulas(model);
  const std::size_t nf = model.formulas.size();
  std::vector<double> weights(nf, 0.0);
  for (std::size_t i = 0; i < nf; ++i) weights[i] = model.formulas[i].weight;
  for (std::uint32_t i : learned) weights[i] = options.prior_mean;
  std::vector<double> groundings(nf, 0.0);
  for (const CllWorld& cw : *cws) {
    for (std::size_t f = 0; f < cw.g.net.num_features(); ++f) {
      groundings[cw.g.feature_formula[f]] += 1.0;
    }
  }
  const double sd = options.effective_stddev();
  const double inv_var = std::isfinite(sd) ? 1.0 / (sd * sd) : 0.0;
  LearnResult r;
  r.setup_seconds = setup;
  r.learned.assign(nf, 0);
  for (std::uint32_t i : learned) r.learned[i] = 1;
  std::vector<double> sum(nf, 0.0), counts(nf, 0.0);
  std::uint32_t epochs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  r.message = "stopped at the epoch bound";
  for (std::uint32_t it = 0; it < options.effective_iterations(); ++it) {
    if (std::string why = stop_reason(options, t0); !why.empty()) {
      r.stopped_early = true;
      r.message = std::move(why);
      break;
    }
    std::fill(counts.begin(), counts.end(), 0.0);
    for (std::size_t k = 0; k < cws->size(); ++k) {
      CllWorld& cw = (*cws)[k];
      const GroundNetwork net = cw.nets->build(weights);
      MaxWalkSatOptions mo;
      mo.seed = derive_chain_seed(options.seed, it * 7919ull + k);
      mo.max_flips = std::max<std::uint64_t>(10000, 100 * net.num_atoms());
      // The plain MaxWalkSAT state, as the voted perceptron was tuned on (the polish that sets
      // unsupported true atoms false moves the expected counts of tied-cost states).
      mo.polish = false;
      try {
        MapResult map = infer_map(net, mo);
        cw.state = map.state;
      } catch (const InferenceError& e) {
        diags.error(worlds[k].db.loc, std::string("MaxWalkSAT: ") + e.what());
        return std::nullopt;
      }
      cw.nets->add_counts(cw.state, counts);
    }
    double gnorm2 = 0;
    for (std::uint32_t i : learned) {
      double data = 0;
      for (const CllWorld& cw : *cws) data += cw.data_counts[i];
      const double g = data - counts[i] - (weights[i] - options.prior_mean) * inv_var;
      gnorm2 += g * g;
      weights[i] += options.learning_rate * g / std::max(1.0, groundings[i]);
    }
    for (std::uint32_t i : learned) sum[i] += weights[i];
    ++epochs;
    r.iterations = epochs;
    r.gradient_norm = std::sqrt(gnorm2);
    if (progress) {
      progress(LearnIteration{epochs, std::numeric_limits<double>::quiet_NaN(), r.gradient_norm});
    }
    if (gnorm2 == 0) {  // the MAP state is the training world: nothing changes any more
      r.converged = true;
      r.message = "converged (the MAP states equal the training data)";
      break;
    }
  }
  if (epochs > 0) {
    for (std::uint32_t i : learned) weights[i] = sum[i] / epochs;  // the vote: the average
  }
  r.weights = weights;
  r.objective = std::numeric_limits<double>::quiet_NaN();
  r.data_objective = std::numeric_limits<double>::quiet_NaN();
  r.diverged.assign(nf, 0);
  return r;
}

}  // namespace ksmc::engine::learn_detail
