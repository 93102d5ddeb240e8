#pragma once
/// The whole scene analysis of the paper: DDMCMC over the poses with the MLN prior and the
/// keypoint likelihood, then the query marginals and the scene graph of the best state.

#include <string>

#include "scene/analysis/ddmcmc.hpp"
#include "scene/analysis/likelihood.hpp"
#include "scene/analysis/marginals.hpp"
#include "scene/analysis/prior.hpp"
#include "scene/analysis/scene_graph.hpp"
#include "scene/analysis/soft_evidence.hpp"
#include "scene/evidence/rules.hpp"

namespace ksmc::scene {

struct AnalyzeOptions {
  DdmcmcOptions ddmcmc;
  LikelihoodOptions likelihood;
  MlnPriorOptions prior;  ///< also holds the evidence tolerances
  MarginalOptions marginals;
  /// Soft evidence (soft_evidence.hpp): when samples > 0, the marginals and the graph are the
  /// average over pose draws around the best state instead of the best state's evidence alone.
  SoftEvidenceOptions soft;
  /// Returns the name of the first invalid field with a reason (prefixed by the struct), or empty.
  [[nodiscard]] std::string validate() const;
};

struct SceneAnalysis {
  DdmcmcResult chain;
  SceneMarginals marginals;          ///< of chain.best
  SceneGraph graph;                  ///< of chain.best
  SceneMarginals initial_marginals;  ///< of the measured poses (for comparison)
  PriorStats prior_stats;
  std::optional<SoftSceneResult> soft;  ///< when AnalyzeOptions::soft.samples > 0
  double seconds = 0;                   ///< everything
};

/// Runs the analysis. Throws std::invalid_argument (options, camera), PriorError,
/// engine::InferenceError.
SceneAnalysis analyze_scene(const Scene& scene, const SceneModel& model,
                            const AnalyzeOptions& options);

}  // namespace ksmc::scene
