// Evaluation of the scene analysis against ground truth (scene/datasets/eval.hpp).
#include "scene/datasets/eval.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/infer/inference.hpp"

namespace ksmc::scene {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per object: its synth role as words and its true pose, from a `scene synth` provenance (left
/// empty otherwise).
void read_synth_provenance(const Scene& scene, SceneTruth& t) {
  std::vector<std::string>& notes = t.notes;
  notes.assign(scene.objects.size(), "");
  if (scene.provenance_json.empty()) return;
  const auto root = nlohmann::json::parse(scene.provenance_json, nullptr, false);
  if (!root.is_object() || !root.contains("objects") || !root["objects"].is_array()) return;
  std::map<std::string, std::string> by_id;
  std::map<std::string, Pose> poses;
  for (const auto& o : root["objects"]) {
    if (!o.is_object()) continue;
    const std::string id = o.value("id", ""), role = o.value("role", "");
    const std::string on = o.value("rests_on", "");
    if (role == "base") by_id[id] = "stands on the table";
    if (role == "stacked") by_id[id] = "rests on " + on;
    if (role == "board") by_id[id] = "board leaning on " + on + " and the table";
    if (role == "hover") by_id[id] = "rested on a removed box";
    if (role == "false")
      by_id[id] = "false estimate in " + (on == scene.table.id ? std::string("the table") : on);
    const auto& tp = o.value("true_pose", nlohmann::json());
    if (tp.is_object() && tp.value("R", nlohmann::json()).size() == 9 &&
        tp.value("t", nlohmann::json()).size() == 3) {
      Pose p = Pose::Identity();
      for (int k = 0; k < 9; ++k) p.linear()(k / 3, k % 3) = tp["R"][k].get<double>();
      for (int k = 0; k < 3; ++k) p.translation()(k) = tp["t"][k].get<double>();
      poses[id] = p;
    }
  }
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (auto it = by_id.find(scene.objects[i].id); it != by_id.end()) notes[i] = it->second;
  if (poses.size() != scene.objects.size()) return;
  for (const auto& o : scene.objects) {
    auto it = poses.find(o.id);
    if (it == poses.end()) {
      t.true_poses.clear();
      return;
    }
    t.true_poses.push_back(it->second);
  }
}

/// "; 6.1 mm from the true pose (+5.8 mm along the line of sight)".
std::string pose_error(const Scene& s, const SceneTruth& t, std::size_t i, const Pose& p) {
  if (i >= t.true_poses.size()) return {};
  const Eigen::Vector3d eye = s.table.T_sensor_table.inverse().translation();
  const Eigen::Vector3d truth = t.true_poses[i].translation();
  const Eigen::Vector3d e = p.translation() - truth;
  return fmt::format(", {:.1f} mm from the true pose ({:+.1f} mm along the line of sight)",
                     1000 * e.norm(), 1000 * e.dot((truth - eye).normalized()));
}

std::string body_name(const Scene& s, std::size_t b) {
  return b == 0 ? s.table.id : s.objects[b - 1].id;
}

/// "stable, contact T 3, intersect 5" for body b.
std::string facts(const Scene& s, const SceneEvidence& ev, std::size_t b) {
  if (ev.num_bodies == 0) return "-";
  std::string out = ev.stable[b] ? "stable" : "unstable";
  if (ev.hover[b]) out += ", hovers";
  std::string contact, intersect;
  for (std::size_t c = 0; c < ev.num_bodies; ++c) {
    if (ev.at(ev.contact, b, c)) contact += " " + body_name(s, c);
    if (ev.at(ev.intersect, b, c)) intersect += " " + body_name(s, c);
  }
  if (!contact.empty()) out += ", contact" + contact;
  if (!intersect.empty()) out += ", intersect" + intersect;
  return out;
}

std::string prob(double p) { return std::isnan(p) ? "?" : fmt::format("{:.2f}", p); }

}  // namespace

const char* eval_poses_name(EvalPoses p) {
  switch (p) {
    case EvalPoses::Best:
      return "best";
    case EvalPoses::Measured:
      return "measured";
    case EvalPoses::True:
      return "true";
  }
  return "?";
}

std::string EvalOptions::validate() const {
  if (repeats < 1 || repeats > 1000)
    return fmt::format("repeats: expected 1..1000, got {}", repeats);
  if (auto e = analyze.validate(); !e.empty()) return "analyze." + e;
  if (!(max_seconds_per_run >= 0) || !std::isfinite(max_seconds_per_run))
    return "max_seconds_per_run: must be a non-negative number";
  return {};
}

SceneTruth scene_truth(const Scene& scene) {
  if (!scene.ground_truth) throw std::invalid_argument("the scene has no ground_truth");
  SceneTruth t;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    t.ids.push_back(scene.objects[i].id);
    index[scene.objects[i].id] = i;
  }
  t.is_false.assign(t.ids.size(), false);
  t.is_hidden.assign(t.ids.size(), false);
  auto find = [&](const std::string& id, const char* where) {
    auto it = index.find(id);
    if (it == index.end())
      throw std::invalid_argument(
          fmt::format("ground_truth.{}: unknown object id '{}'", where, id));
    return it->second;
  };
  for (const auto& id : scene.ground_truth->false_ids) t.is_false[find(id, "false")] = true;
  for (const auto& id : scene.ground_truth->hidden_ids) t.is_hidden[find(id, "hidden")] = true;
  for (const auto& [a, b] : scene.ground_truth->support) {
    if (a != scene.table.id) (void)find(a, "support");
    (void)find(b, "support");
    t.support.emplace_back(a, b);
  }
  std::sort(t.support.begin(), t.support.end());
  read_synth_provenance(scene, t);
  return t;
}

SceneEval evaluate_scene(const std::string& name, const Scene& scene, const SceneModel& model,
                         const EvalOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  SceneEval out;
  out.name = name;
  out.truth = scene_truth(scene);
  if (options.poses == EvalPoses::True && out.truth.true_poses.size() != scene.objects.size())
    throw std::invalid_argument("--poses true needs the true poses of a `scene synth` scene");
  for (std::uint32_t r = 0; r < options.repeats; ++r) {
    EvalRun run;
    run.seed = options.seed + r;
    AnalyzeOptions a = options.analyze;
    a.ddmcmc.seed = run.seed;
    a.soft.seed = run.seed;
    a.marginals.mcsat.sampler.seed = run.seed;
    a.marginals.gibbs.sampler.seed = run.seed;
    run.objects.assign(scene.objects.size(), ObjectDecision{kNaN, kNaN});
    const auto t0 = std::chrono::steady_clock::now();
    if (options.max_seconds_per_run > 0)
      a.ddmcmc.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double>(options.max_seconds_per_run));
    try {
      SceneAnalysis res;
      if (options.poses == EvalPoses::True) {
        res.chain.best.poses = out.truth.true_poses;
        res.chain.best.evidence = compute_evidence(scene, out.truth.true_poses, a.prior.evidence);
        res.chain.initial.evidence = compute_evidence(scene, a.prior.evidence);
        res.marginals = infer_scene_marginals(model, res.chain.best.evidence, a.marginals);
      } else {
        res = analyze_scene(scene, model, a);
        if (options.poses == EvalPoses::Measured) {
          if (res.chain.initial.log_prior == -std::numeric_limits<double>::infinity())
            throw PriorError("the measured poses break a hard rule: " +
                             res.chain.initial.violation);
          res.chain.best = res.chain.initial;
          res.marginals = res.initial_marginals;
        }
      }
      // The analysis' own graph for its answer (soft evidence draws its support edges); the
      // graph of the given poses otherwise.
      if (options.poses != EvalPoses::Best || !res.soft)
        res.graph = build_scene_graph(scene, res.chain.best.evidence, res.marginals);
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const SceneGraphNode& node = res.graph.nodes.at(i + 1);
        ObjectDecision& d = run.objects[i];
        d.p_false = node.p_false;
        d.p_hidden = node.p_hidden;
        d.false_estimate = node.false_estimate;
        d.hidden_below = node.hidden_below;
        d.measured = facts(scene, res.chain.initial.evidence, i + 1) +
                     pose_error(scene, out.truth, i, scene.objects[i].pose_table);
        d.best = facts(scene, res.chain.best.evidence, i + 1) +
                 pose_error(scene, out.truth, i, res.chain.best.poses.at(i));
      }
      for (const SceneGraphEdge& e : res.graph.edges)
        if (e.kind == SceneGraphEdge::Kind::Support)
          run.support.emplace_back(res.graph.nodes[e.from].id, res.graph.nodes[e.to].id);
      std::sort(run.support.begin(), run.support.end());
    } catch (const PriorError& e) {
      run.error = e.what();
    } catch (const engine::InferenceError& e) {
      run.error = std::string("inference failed: ") + e.what();
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.runs.push_back(std::move(run));
  }
  return out;
}

double LabelCounts::precision() const {
  const std::size_t yes = yes_on_yes + yes_on_no;
  return yes == 0 ? kNaN : static_cast<double>(yes_on_yes) / static_cast<double>(yes);
}

double LabelCounts::recall() const {
  return truth_yes == 0 ? kNaN : static_cast<double>(yes_on_yes) / static_cast<double>(truth_yes);
}

void LabelCounts::add(bool truth, Decision d) {
  if (truth) {
    ++truth_yes;
    if (d == Decision::Yes) ++yes_on_yes;
    if (d == Decision::Undecided) ++undecided_on_yes;
    if (d == Decision::No) ++no_on_yes;
    if (d == Decision::Unknown) ++unknown_on_yes;
  } else {
    if (d == Decision::Yes) ++yes_on_no;
    if (d == Decision::Undecided) ++undecided_on_no;
    if (d == Decision::No) ++no_on_no;
    if (d == Decision::Unknown) ++unknown_on_no;
  }
}

double EvalSummary::stability() const {
  return scenes == 0 ? kNaN : static_cast<double>(stable_scenes) / static_cast<double>(scenes);
}

bool run_correct(const SceneTruth& t, const EvalRun& run) {
  if (!run.error.empty() || run.objects.size() != t.ids.size()) return false;
  for (std::size_t i = 0; i < t.ids.size(); ++i) {
    const ObjectDecision& d = run.objects[i];
    if (t.is_false[i] != (d.false_estimate == Decision::Yes)) return false;
    if (t.is_hidden[i] != (d.hidden_below == Decision::Yes)) return false;
  }
  return run.support == t.support;
}

bool scene_stable(const SceneEval& s) {
  for (const EvalRun& r : s.runs) {
    const EvalRun& first = s.runs.front();
    if (r.error != first.error || r.support != first.support) return false;
    for (std::size_t i = 0; i < r.objects.size(); ++i)
      if (r.objects[i].false_estimate != first.objects[i].false_estimate ||
          r.objects[i].hidden_below != first.objects[i].hidden_below)
        return false;
  }
  return true;
}

EvalSummary summarize(const std::vector<SceneEval>& scenes) {
  EvalSummary sum;
  sum.scenes = scenes.size();
  for (const SceneEval& s : scenes) {
    sum.repeats = std::max<std::uint32_t>(sum.repeats, static_cast<std::uint32_t>(s.runs.size()));
    bool all_correct = !s.runs.empty();
    for (const EvalRun& r : s.runs) {
      ++sum.runs;
      sum.seconds += r.seconds;
      if (!r.error.empty()) ++sum.failed_runs;
      for (std::size_t i = 0; i < s.truth.ids.size(); ++i) {
        const bool ok = i < r.objects.size();
        sum.hidden.add(s.truth.is_hidden[i], ok ? r.objects[i].hidden_below : Decision::Unknown);
        sum.false_estimate.add(s.truth.is_false[i],
                               ok ? r.objects[i].false_estimate : Decision::Unknown);
      }
      sum.support_truth += s.truth.support.size();
      for (const Edge& e : s.truth.support)
        if (!std::binary_search(r.support.begin(), r.support.end(), e)) ++sum.support_missing;
      for (const Edge& e : r.support)
        if (!std::binary_search(s.truth.support.begin(), s.truth.support.end(), e))
          ++sum.support_extra;
      const bool correct = run_correct(s.truth, r);
      sum.correct_runs += correct ? 1 : 0;
      all_correct = all_correct && correct;
    }
    sum.correct_scenes += all_correct ? 1 : 0;
    sum.stable_scenes += !s.runs.empty() && scene_stable(s) ? 1 : 0;
  }
  return sum;
}

std::vector<std::string> run_mistakes(const SceneEval& s, const EvalRun& r) {
  std::vector<std::string> out;
  if (!r.error.empty()) {
    out.push_back("analysis failed: " + r.error);
    return out;
  }
  const SceneTruth& t = s.truth;
  auto detail = [&](std::size_t i) {
    const std::string note = i < t.notes.size() && !t.notes[i].empty() ? t.notes[i] + "; " : "";
    return fmt::format("[{}measured: {}; best: {}]", note, r.objects[i].measured,
                       r.objects[i].best);
  };
  for (std::size_t i = 0; i < t.ids.size() && i < r.objects.size(); ++i) {
    const ObjectDecision& d = r.objects[i];
    const std::pair<const char*, std::pair<bool, std::pair<Decision, double>>> labels[] = {
        {"hidden", {t.is_hidden[i], {d.hidden_below, d.p_hidden}}},
        {"false", {t.is_false[i], {d.false_estimate, d.p_false}}}};
    for (const auto& [pred, v] : labels) {
      const auto [truth, dp] = v;
      const auto [dec, p] = dp;
      if (truth && dec != Decision::Yes)
        out.push_back(fmt::format("{}({}) = {} {}, truth yes (missed) {}", pred, t.ids[i], prob(p),
                                  decision_name(dec), detail(i)));
      if (!truth && dec == Decision::Yes)
        out.push_back(fmt::format("{}({}) = {} yes, truth no (false alarm) {}", pred, t.ids[i],
                                  prob(p), detail(i)));
    }
  }
  for (const Edge& e : t.support)
    if (!std::binary_search(r.support.begin(), r.support.end(), e))
      out.push_back(fmt::format("support {} -> {} missing", e.first, e.second));
  for (const Edge& e : r.support)
    if (!std::binary_search(t.support.begin(), t.support.end(), e))
      out.push_back(fmt::format("support {} -> {} extra", e.first, e.second));
  return out;
}

}  // namespace ksmc::scene
