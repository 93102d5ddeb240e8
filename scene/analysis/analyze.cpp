#include "scene/analysis/analyze.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "scene/analysis/pose_uncertainty.hpp"

namespace ksmc::scene {

std::string AnalyzeOptions::validate() const {
  if (auto e = ddmcmc.validate(); !e.empty()) return "ddmcmc." + e;
  if (auto e = likelihood.validate(); !e.empty()) return "likelihood." + e;
  if (auto e = prior.validate(); !e.empty()) return "prior." + e;
  if (auto e = marginals.validate(); !e.empty()) return "marginals." + e;
  if (auto e = soft.validate(); !e.empty()) return "soft." + e;
  return {};
}

SceneAnalysis analyze_scene(const Scene& scene, const SceneModel& model,
                            const AnalyzeOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  const auto t0 = std::chrono::steady_clock::now();
  SceneAnalysis out;
  const Likelihood likelihood(scene, options.likelihood);
  MlnPriorOptions prior_options = options.prior;
  std::vector<PoseFactor> factors;
  if (prior_options.evidence.uncertainty_k > 0 || options.soft.samples > 0) {
    // Evidence under pose uncertainty: the tolerances follow each object's Laplace covariance,
    // and the soft evidence draws poses from it.
    const bool scaled = prior_options.evidence.uncertainty_k > 0;
    prior_options.evidence.position_covariance.clear();
    prior_options.evidence.tilt_sigma_rad.clear();
    for (const PoseUncertainty& u : pose_uncertainty(scene, likelihood)) {
      if (scaled) {
        prior_options.evidence.position_covariance.push_back(u.position_covariance);
        prior_options.evidence.tilt_sigma_rad.push_back(u.tilt_sigma_rad);
      }
      factors.push_back(u.factor);
    }
  }
  MlnScenePrior prior(scene, model, prior_options);
  DdmcmcOptions chain_options = options.ddmcmc;
  chain_options.evidence = prior_options.evidence;
  out.chain = run_ddmcmc(scene, likelihood, prior, chain_options);
  out.prior_stats = prior.stats();
  if (out.chain.cancelled) return out;  // Ctrl-C: the caller writes nothing
  MarginalOptions marginals = options.marginals;
  if (options.ddmcmc.deadline != std::chrono::steady_clock::time_point::max()) {
    // The samplers of the final marginals get what is left of the time bound (at least 1 ms).
    const double left = std::max(
        1e-3,
        std::chrono::duration<double>(options.ddmcmc.deadline - std::chrono::steady_clock::now())
            .count());
    marginals.mcsat.sampler.max_seconds = left;
    marginals.gibbs.sampler.max_seconds = left;
  }
  if (out.chain.best.log_prior == -std::numeric_limits<double>::infinity())
    throw PriorError("no pose hypothesis of the chain satisfies the hard rules: " +
                     out.chain.best.violation);
  if (options.soft.samples > 0) {
    out.soft =
        soft_scene_marginals(scene, model, out.chain.best.poses, factors, prior_options.evidence,
                             prior, options.soft, marginals, options.ddmcmc.deadline);
    out.marginals = out.soft->marginals;
    out.graph = build_soft_scene_graph(scene, out.chain.best.evidence, *out.soft);
  } else {
    out.marginals = infer_scene_marginals(model, out.chain.best.evidence, marginals);
    out.graph = build_scene_graph(scene, out.chain.best.evidence, out.marginals);
  }
  if (out.chain.initial.log_prior > -std::numeric_limits<double>::infinity())
    out.initial_marginals = infer_scene_marginals(model, out.chain.initial.evidence, marginals);
  out.prior_stats = prior.stats();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ksmc::scene
