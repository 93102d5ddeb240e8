#pragma once
/// Evaluation of the scene analysis against labelled scenes (issue #7, `ksmc scene eval`): the
/// analysis (scene/analysis/analyze.hpp) runs on every scene R times with different seeds; its
/// decisions (the paper's thresholds: > 0.6 yes, < 0.4 no, else undecided) are compared with
/// `ground_truth`: precision and recall of `hidden` and `false`, undecided counts, wrong support
/// edges of the scene graph, and stability (the fraction of scenes whose decisions and support
/// edges are the same in every repeat, the paper's "20 repeats gave the same scene graphs").
/// Metrics are computed from plain structs (summarize), so they can be tested on hand-built runs.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/analysis/analyze.hpp"
#include "scene/analysis/scene_graph.hpp"
#include "scene/model/scene.hpp"

namespace ksmc::scene {

/// Which poses the decisions are taken at.
enum class EvalPoses : std::uint8_t {
  Best,      ///< the analysis' answer: the best DDMCMC state (default)
  Measured,  ///< the measured poses of the scene file (the rules on the input, no chain)
  True,      ///< the true poses of a `scene synth` scene (the rules on perfect geometry)
};
[[nodiscard]] const char* eval_poses_name(EvalPoses p);

struct EvalOptions {
  AnalyzeOptions analyze;             ///< the analysis; its seeds are replaced per repeat
  EvalPoses poses = EvalPoses::Best;  ///< where decisions are taken (default: the analysis)
  std::uint32_t repeats = 1;          ///< runs per scene (default 1), seeds seed, seed + 1, ...
  std::uint64_t seed = 1;             ///< seed of the first repeat (DDMCMC and samplers; default 1)
  /// Time bound of each run's analysis in seconds, as `scene analyze --max-seconds` for one
  /// scene: the chain stops at it and the final marginals get what is left. 0 (default): none.
  double max_seconds_per_run = 0;
  [[nodiscard]] std::string validate() const;
};

using Edge = std::pair<std::string, std::string>;  ///< (supporter id, supported id)

/// The labels of one scene, per object in scene order.
struct SceneTruth {
  std::vector<std::string> ids;
  std::vector<bool> is_false, is_hidden;
  std::vector<Edge> support;  ///< sorted
  /// What each object is, when the scene came from `scene synth` (its provenance role and what
  /// it rests on, e.g. "hover over a removed box"); empty otherwise.
  std::vector<std::string> notes;
  /// The true poses (table frame) from a `scene synth` provenance; empty otherwise.
  std::vector<Pose> true_poses;
};
/// The labels of a scene (ground_truth; objects not listed are negatives). Throws
/// std::invalid_argument when the scene has no ground_truth or it names an unknown id.
SceneTruth scene_truth(const Scene& scene);

struct ObjectDecision {
  double p_false = 0, p_hidden = 0;
  Decision false_estimate = Decision::Unknown;
  Decision hidden_below = Decision::Unknown;
  std::string measured;  ///< evidence facts of the object at the measured poses
  std::string best;      ///< same at the analysis' best state, with its distance from the
                         ///< true pose when the truth has one (total and along the line of sight)
};

struct EvalRun {
  std::uint64_t seed = 0;
  std::vector<ObjectDecision> objects;  ///< per scene object
  std::vector<Edge> support;            ///< support edges of the scene graph, sorted
  std::string error;                    ///< the analysis failed (decisions Unknown)
  double seconds = 0;
};

struct SceneEval {
  std::string name;
  SceneTruth truth;
  std::vector<EvalRun> runs;  ///< one per repeat
};

/// Runs the analysis options.repeats times on one scene. Analysis errors (PriorError,
/// InferenceError) are recorded in EvalRun::error; invalid options, or EvalPoses::True for a
/// scene without true poses, throw std::invalid_argument. EvalPoses::True runs no chain: the
/// marginals of the evidence of the true poses.
SceneEval evaluate_scene(const std::string& name, const Scene& scene, const SceneModel& model,
                         const EvalOptions& options);

/// Decisions of one label (hidden or false) against the truth, over objects and runs.
struct LabelCounts {
  std::size_t truth_yes = 0;         ///< labelled objects (times runs)
  std::size_t yes_on_yes = 0;        ///< found
  std::size_t undecided_on_yes = 0;  ///< missed: undecided
  std::size_t no_on_yes = 0;         ///< missed: decided no
  std::size_t unknown_on_yes = 0;    ///< missed: no decision (analysis failed)
  std::size_t yes_on_no = 0;         ///< false alarms
  std::size_t undecided_on_no = 0;   ///< not an alarm, not a decision
  std::size_t no_on_no = 0;
  std::size_t unknown_on_no = 0;
  /// yes_on_yes / (yes_on_yes + yes_on_no); NaN when nothing was decided yes.
  [[nodiscard]] double precision() const;
  /// yes_on_yes / truth_yes; NaN without labelled objects.
  [[nodiscard]] double recall() const;
  void add(bool truth, Decision d);
};

struct EvalSummary {
  std::size_t scenes = 0;
  std::size_t runs = 0;         ///< scenes x repeats
  std::size_t failed_runs = 0;  ///< the analysis threw
  std::uint32_t repeats = 0;    ///< most runs of any scene
  LabelCounts hidden, false_estimate;
  std::size_t support_truth = 0;           ///< labelled support edges, summed over runs
  std::size_t support_missing = 0;         ///< labelled, not in the scene graph
  std::size_t support_extra = 0;           ///< in the scene graph, not labelled
  std::size_t stable_scenes = 0;           ///< same decisions and support edges in every repeat
  std::size_t correct_runs = 0;            ///< every label found, no false alarm, support exact
  std::size_t correct_scenes = 0;          ///< correct in every repeat
  double seconds = 0;                      ///< analysis time, summed
  [[nodiscard]] double stability() const;  ///< stable_scenes / scenes
};

/// True when the run found every labelled object, raised no false alarm (undecided on an
/// unlabelled object is not one) and its support edges equal the labelled ones.
[[nodiscard]] bool run_correct(const SceneTruth& truth, const EvalRun& run);
/// True when every run has the same decisions and support edges as the first.
[[nodiscard]] bool scene_stable(const SceneEval& scene);
[[nodiscard]] EvalSummary summarize(const std::vector<SceneEval>& scenes);

/// The mistakes of one run, one line each: a labelled object not found, a false alarm, a missing
/// or extra support edge, an analysis error; with the object's note and evidence facts.
[[nodiscard]] std::vector<std::string> run_mistakes(const SceneEval& scene, const EvalRun& run);

}  // namespace ksmc::scene
