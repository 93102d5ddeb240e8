#pragma once
/// Text and JSON forms of an evaluation (scene/datasets/eval.hpp), and of a noise sweep.

#include <string>
#include <vector>

#include "scene/datasets/eval.hpp"

namespace ksmc::scene {

/// The table: per label truth, found, undecided, missed, false alarms, precision, recall; the
/// support edges; stability; correct scenes; time.
[[nodiscard]] std::string format_eval_table(const EvalSummary& summary);

/// Per scene with a mistake: each distinct mistake with the number of runs it occurred in, and
/// the evidence facts of the first such run.
[[nodiscard]] std::string format_eval_mistakes(const std::vector<SceneEval>& scenes);

/// Everything as JSON: options, summary, per scene the truth and per run the decisions.
[[nodiscard]] std::string eval_json(const std::vector<SceneEval>& scenes,
                                    const EvalSummary& summary, const EvalOptions& options);

/// One level of a sweep.
struct SweepPoint {
  double level = 0;
  EvalSummary summary;
  std::vector<SceneEval> scenes;
};

/// One row per level: recall and precision of hidden and false, undecided, edges, stability.
[[nodiscard]] std::string format_sweep_table(const std::string& key,
                                             const std::vector<SweepPoint>& points);
[[nodiscard]] std::string sweep_json(const std::string& key, const std::vector<SweepPoint>& points,
                                     const EvalOptions& options);

}  // namespace ksmc::scene
