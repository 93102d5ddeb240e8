#include "scene/analyze.hpp"

#include <chrono>
#include <stdexcept>

namespace ksmc::scene {

std::string AnalyzeOptions::validate() const {
  if (auto e = ddmcmc.validate(); !e.empty()) return "ddmcmc." + e;
  if (auto e = likelihood.validate(); !e.empty()) return "likelihood." + e;
  if (auto e = prior.validate(); !e.empty()) return "prior." + e;
  if (auto e = marginals.validate(); !e.empty()) return "marginals." + e;
  return {};
}

SceneAnalysis analyze_scene(const Scene& scene, const SceneModel& model,
                            const AnalyzeOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  const auto t0 = std::chrono::steady_clock::now();
  SceneAnalysis out;
  const Likelihood likelihood(scene, options.likelihood);
  MlnScenePrior prior(scene, model, options.prior);
  out.chain = run_ddmcmc(scene, likelihood, prior, options.ddmcmc);
  out.prior_stats = prior.stats();
  if (out.chain.best.log_prior == -std::numeric_limits<double>::infinity())
    throw PriorError("no pose hypothesis of the chain satisfies the hard rules: " +
                     out.chain.best.violation);
  out.marginals = infer_scene_marginals(model, out.chain.best.evidence, options.marginals);
  if (out.chain.initial.log_prior > -std::numeric_limits<double>::infinity())
    out.initial_marginals =
        infer_scene_marginals(model, out.chain.initial.evidence, options.marginals);
  out.graph = build_scene_graph(scene, out.chain.best.evidence, out.marginals);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ksmc::scene
