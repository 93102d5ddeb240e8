#pragma once
/// The JSON report of `ksmc scene analyze --report`: options, poses and evidence before and
/// after, the marginals, the scene graph, acceptance rate, log posterior per iteration, timings.

#include <string>

#include "scene/analysis/analyze.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// The report as pretty-printed JSON text (2-space indent, trailing newline).
[[nodiscard]] std::string analysis_report_json(const Scene& scene, const SceneAnalysis& analysis,
                                               const AnalyzeOptions& options,
                                               const std::string& rules_path);

/// The evidence as JSON: {"stable": ["T", "1"], "contact": [["1", "2"]], ...} over constants;
/// symmetric relations list each pair once (a < b).
[[nodiscard]] std::string evidence_json(const Scene& scene, const SceneEvidence& evidence);

}  // namespace ksmc::scene
