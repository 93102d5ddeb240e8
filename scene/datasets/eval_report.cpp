// Text and JSON forms of an evaluation and of a sweep (scene/datasets/eval_report.hpp).
#include "scene/datasets/eval_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace ksmc::scene {
namespace {

using nlohmann::json;

std::string ratio(double v) { return std::isnan(v) ? "-" : fmt::format("{:.3f}", v); }

json number_or_null(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

json counts_json(const LabelCounts& c) {
  return {{"truth", c.truth_yes},
          {"found", c.yes_on_yes},
          {"missed_undecided", c.undecided_on_yes},
          {"missed_no", c.no_on_yes},
          {"missed_unknown", c.unknown_on_yes},
          {"false_alarms", c.yes_on_no},
          {"undecided_unlabelled", c.undecided_on_no},
          {"no_unlabelled", c.no_on_no},
          {"unknown_unlabelled", c.unknown_on_no},
          {"precision", number_or_null(c.precision())},
          {"recall", number_or_null(c.recall())}};
}

json summary_json(const EvalSummary& s) {
  return {
      {"scenes", s.scenes},
      {"runs", s.runs},
      {"repeats", s.repeats},
      {"failed_runs", s.failed_runs},
      {"hidden", counts_json(s.hidden)},
      {"false", counts_json(s.false_estimate)},
      {"support",
       {{"truth", s.support_truth}, {"missing", s.support_missing}, {"extra", s.support_extra}}},
      {"stable_scenes", s.stable_scenes},
      {"stability", number_or_null(s.stability())},
      {"correct_runs", s.correct_runs},
      {"correct_scenes", s.correct_scenes},
      {"seconds", s.seconds}};
}

json options_json(const EvalOptions& o) {
  const auto& d = o.analyze.ddmcmc;
  return {{"poses", eval_poses_name(o.poses)},
          {"repeats", o.repeats},
          {"seed", o.seed},
          {"iterations", d.iterations},
          {"candidates", d.candidates},
          {"noise_scale", d.noise_scale},
          {"pnp_candidate", d.pnp_candidate}};
}

std::string decision_word(Decision d) { return decision_name(d); }

json scene_json(const SceneEval& s) {
  json objects = json::array();
  for (std::size_t i = 0; i < s.truth.ids.size(); ++i)
    objects.push_back({{"id", s.truth.ids[i]},
                       {"false", s.truth.is_false[i]},
                       {"hidden", s.truth.is_hidden[i]},
                       {"note", i < s.truth.notes.size() ? s.truth.notes[i] : ""}});
  json runs = json::array();
  for (const EvalRun& r : s.runs) {
    json decisions = json::array();
    for (std::size_t i = 0; i < r.objects.size(); ++i) {
      const ObjectDecision& d = r.objects[i];
      decisions.push_back({{"id", s.truth.ids[i]},
                           {"p_false", number_or_null(d.p_false)},
                           {"false", decision_word(d.false_estimate)},
                           {"p_hidden", number_or_null(d.p_hidden)},
                           {"hidden", decision_word(d.hidden_below)},
                           {"measured", d.measured},
                           {"best", d.best}});
    }
    runs.push_back({{"seed", r.seed},
                    {"correct", run_correct(s.truth, r)},
                    {"error", r.error},
                    {"objects", decisions},
                    {"support", r.support},
                    {"mistakes", run_mistakes(s, r)},
                    {"seconds", r.seconds}});
  }
  return {{"name", s.name},
          {"objects", objects},
          {"support", s.truth.support},
          {"stable", scene_stable(s)},
          {"runs", runs}};
}

}  // namespace

std::string format_eval_table(const EvalSummary& s) {
  std::string out = fmt::format("scenes {}, runs {} ({} repeat{} each), analysis {:.1f} s\n",
                                s.scenes, s.runs, s.repeats, s.repeats == 1 ? "" : "s", s.seconds);
  out += fmt::format("{:<8}{:>7}{:>7}{:>11}{:>8}{:>9}{:>8}{:>11}{:>11}{:>8}\n", "label", "truth",
                     "found", "undecided", "no", "unknown", "alarms", "undec.neg", "precision",
                     "recall");
  auto row = [&](const char* name, const LabelCounts& c) {
    out += fmt::format("{:<8}{:>7}{:>7}{:>11}{:>8}{:>9}{:>8}{:>11}{:>11}{:>8}\n", name, c.truth_yes,
                       c.yes_on_yes, c.undecided_on_yes, c.no_on_yes, c.unknown_on_yes, c.yes_on_no,
                       c.undecided_on_no, ratio(c.precision()), ratio(c.recall()));
  };
  row("hidden", s.hidden);
  row("false", s.false_estimate);
  out +=
      "  (truth..unknown: labelled objects and their decisions; alarms: yes on an unlabelled "
      "object; undec.neg: undecided on an unlabelled object)\n";
  out += fmt::format("support edges: labelled {}, missing {}, extra {}\n", s.support_truth,
                     s.support_missing, s.support_extra);
  out += fmt::format(
      "stability: {} of {} scenes ({}) with the same decisions and support edges in every "
      "repeat\n",
      s.stable_scenes, s.scenes, ratio(s.stability()));
  out += fmt::format("correct: {} of {} scenes in every repeat, {} of {} runs", s.correct_scenes,
                     s.scenes, s.correct_runs, s.runs);
  out += s.failed_runs > 0 ? fmt::format("; {} runs failed\n", s.failed_runs) : "\n";
  return out;
}

std::string format_eval_mistakes(const std::vector<SceneEval>& scenes) {
  std::string out;
  for (const SceneEval& s : scenes) {
    // Distinct mistakes by their head (without the evidence facts, which vary by run).
    std::map<std::string, std::pair<std::size_t, std::string>> seen;
    std::vector<std::string> order;
    for (const EvalRun& r : s.runs)
      for (const std::string& m : run_mistakes(s, r)) {
        const std::string head = m.substr(0, m.find(" ["));
        auto [it, fresh] = seen.try_emplace(head, 0, m);
        if (fresh) order.push_back(head);
        ++it->second.first;
      }
    if (order.empty()) continue;
    out += s.name + ":\n";
    for (const std::string& head : order) {
      const auto& [count, first] = seen[head];
      out += fmt::format("  {} of {} runs: {}\n", count, s.runs.size(), first);
    }
  }
  return out;
}

std::string eval_json(const std::vector<SceneEval>& scenes, const EvalSummary& summary,
                      const EvalOptions& options) {
  json per_scene = json::array();
  for (const SceneEval& s : scenes) per_scene.push_back(scene_json(s));
  const json root = {{"options", options_json(options)},
                     {"summary", summary_json(summary)},
                     {"scenes", per_scene}};
  return root.dump(2) + "\n";
}

std::string format_sweep_table(const std::string& key, const std::vector<SweepPoint>& points) {
  std::string out = fmt::format("{:<15}{:>7}{:>9}{:>9}{:>9}{:>9}{:>8}{:>8}{:>8}{:>8}{:>9}{:>9}\n",
                                key, "scenes", "hid.rec", "hid.prec", "fal.rec", "fal.prec",
                                "undec", "alarms", "e.miss", "e.extra", "stable", "correct");
  for (const SweepPoint& p : points) {
    const EvalSummary& s = p.summary;
    const std::size_t undecided = s.hidden.undecided_on_yes + s.false_estimate.undecided_on_yes;
    const std::size_t alarms = s.hidden.yes_on_no + s.false_estimate.yes_on_no;
    out += fmt::format("{:<15g}{:>7}{:>9}{:>9}{:>9}{:>9}{:>8}{:>8}{:>8}{:>8}{:>9}{:>9}\n", p.level,
                       s.scenes, ratio(s.hidden.recall()), ratio(s.hidden.precision()),
                       ratio(s.false_estimate.recall()), ratio(s.false_estimate.precision()),
                       undecided, alarms, s.support_missing, s.support_extra, ratio(s.stability()),
                       ratio(s.scenes ? static_cast<double>(s.correct_scenes) / s.scenes : NAN));
  }
  out +=
      "  (undec: labelled objects left undecided; alarms: yes on unlabelled objects; e.miss, "
      "e.extra: support edges; stable, correct: fractions of scenes)\n";
  return out;
}

std::string sweep_json(const std::string& key, const std::vector<SweepPoint>& points,
                       const EvalOptions& options) {
  json levels = json::array();
  for (const SweepPoint& p : points) {
    json mistakes = json::array();
    for (const SceneEval& s : p.scenes)
      for (const EvalRun& r : s.runs)
        for (const std::string& m : run_mistakes(s, r))
          mistakes.push_back({{"scene", s.name}, {"seed", r.seed}, {"mistake", m}});
    levels.push_back(
        {{"level", p.level}, {"summary", summary_json(p.summary)}, {"mistakes", mistakes}});
  }
  const json root = {{"sweep", key}, {"options", options_json(options)}, {"levels", levels}};
  return root.dump(2) + "\n";
}

}  // namespace ksmc::scene
