#include "scene/analysis/prior.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/ground/grounder.hpp"
#include "scene/analysis/numeric.hpp"

namespace ksmc::scene {

using detail::seconds_since;

std::optional<PriorMode> parse_prior_mode(const std::string& name) {
  if (name == "sum") return PriorMode::Sum;
  if (name == "max") return PriorMode::Max;
  if (name == "mean") return PriorMode::Mean;
  return std::nullopt;
}

std::string prior_mode_name(PriorMode m) {
  switch (m) {
    case PriorMode::Sum:
      return "sum";
    case PriorMode::Max:
      return "max";
    case PriorMode::Mean:
      return "mean";
  }
  return "?";
}

std::string MlnPriorOptions::validate() const {
  if (auto e = evidence.validate(); !e.empty()) return "evidence." + e;
  if (max_elimination_entries < 2) return "max_elimination_entries: must be at least 2";
  if (max_cache_entries < 1) return "max_cache_entries: must be at least 1";
  if (auto e = approx.validate(); !e.empty()) return "approx." + e;
  if (auto e = exact.validate(); !e.empty()) return "exact." + e;
  return {};
}

MlnScenePrior::MlnScenePrior(const Scene& scene, const SceneModel& model, MlnPriorOptions options)
    : scene_(scene), model_(model), options_(std::move(options)) {
  if (auto e = options_.validate(); !e.empty()) throw PriorError("scene prior options: " + e);
  for (engine::PredId p : model_.query_preds) query_.push_back(engine::QueryPattern{p, {}});
}

PriorEvaluation MlnScenePrior::evaluate(std::span<const Pose> poses) {
  const auto t0 = std::chrono::steady_clock::now();
  SceneEvidence ev = compute_evidence(scene_, poses, options_.evidence);
  stats_.seconds_evidence += seconds_since(t0);
  return evaluate_evidence(ev);
}

PriorEvaluation MlnScenePrior::evaluate_evidence(const SceneEvidence& evidence) {
  ++stats_.evaluations;
  PriorEvaluation out;
  std::string key = evidence_key(evidence);
  auto it = cache_.find(key);
  if (it != cache_.end()) {
    ++stats_.cache_hits;
    out.cache_hit = true;
  } else {
    Cached c = compute(evidence);
    if (cache_.size() >= options_.max_cache_entries) cache_.clear();
    it = cache_.emplace(std::move(key), std::move(c)).first;
  }
  out.evidence = evidence;
  out.log_prior = it->second.log_prior;
  out.violation = it->second.violation;
  return out;
}

MlnScenePrior::Cached MlnScenePrior::compute(const SceneEvidence& evidence) {
  ++stats_.groundings;
  auto t0 = std::chrono::steady_clock::now();
  const engine::Database db = evidence_database(model_, evidence);
  grammar::Diagnostics diags;
  engine::GroundOptions go;
  go.hard_violation_is_error = false;
  go.include_unconstrained_query_atoms = true;
  auto net = engine::ground(model_.model, db, query_, go, diags);
  stats_.seconds_ground += seconds_since(t0);
  if (!net) {
    std::string msg = "scene prior: grounding the rules failed";
    for (const auto& d : diags.sorted()) msg += ": " + d.message;
    throw PriorError(msg);
  }
  Cached c;
  if (net->evidence_violates_hard()) {
    c.log_prior = -std::numeric_limits<double>::infinity();
    c.violation = net->hard_violation();
    return c;
  }
  t0 = std::chrono::steady_clock::now();
  const PriorApproxOptions* approx = options_.approximate ? &options_.approx : nullptr;
  bool eliminated = false, approximated = false;
  auto note = [&](const QueryReduction& r) {
    if (r.approximated_components == 0) return;
    approximated = true;
    stats_.largest_approximated_atoms =
        std::max(stats_.largest_approximated_atoms, r.largest_approximated_atoms);
    stats_.max_approx_std_error = std::max(stats_.max_approx_std_error, r.std_error);
  };
  auto reduce = [&](ReduceKind kind) {
    QueryReduction r = reduce_query_atoms(*net, kind, options_.max_elimination_entries, approx);
    note(r);
    return r.log_value;
  };
  if (options_.mode == PriorMode::Max) {
    c.log_prior = reduce(ReduceKind::Max);
  } else {
    try {
      c.log_prior = engine::log_partition_exact(*net, options_.exact);
    } catch (const engine::InferenceError&) {
      // A component above the enumeration bound: variable elimination is still exact when the
      // component is tree-like (a table with many objects standing on it is a star).
      eliminated = true;
      c.log_prior = reduce(ReduceKind::Sum);
    }
    if (options_.mode == PriorMode::Mean && c.log_prior != -std::numeric_limits<double>::infinity())
      c.log_prior -= reduce(ReduceKind::CountHard);
  }
  if (eliminated && !approximated) ++stats_.eliminations;
  if (approximated) ++stats_.approximations;
  stats_.seconds_partition += seconds_since(t0);
  if (std::isinf(c.log_prior) && c.log_prior < 0)
    c.violation = "the hard rules cannot all be satisfied for this scene graph";
  return c;
}

}  // namespace ksmc::scene
