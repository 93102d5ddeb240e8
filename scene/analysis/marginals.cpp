#include "scene/analysis/marginals.hpp"

#include <chrono>
#include <unordered_map>

#include "engine/ground/grounder.hpp"
#include "scene/analysis/prior.hpp"

namespace ksmc::scene {

std::optional<QueryMethod> parse_query_method(const std::string& name) {
  if (name == "auto") return QueryMethod::Auto;
  if (name == "exact") return QueryMethod::Exact;
  if (name == "mcsat") return QueryMethod::McSat;
  if (name == "gibbs") return QueryMethod::Gibbs;
  return std::nullopt;
}

std::string query_method_name(QueryMethod m) {
  switch (m) {
    case QueryMethod::Auto:
      return "auto";
    case QueryMethod::Exact:
      return "exact";
    case QueryMethod::McSat:
      return "mcsat";
    case QueryMethod::Gibbs:
      return "gibbs";
  }
  return "?";
}

std::string MarginalOptions::validate() const {
  if (auto e = mcsat.validate(); !e.empty()) return "mcsat." + e;
  if (auto e = gibbs.validate(); !e.empty()) return "gibbs." + e;
  return {};
}

double SceneMarginals::get(std::size_t body, const std::string& predicate) const {
  for (std::size_t k = 0; k < predicates.size(); ++k)
    if (predicates[k] == predicate && body < p.size()) return p[body][k];
  return std::numeric_limits<double>::quiet_NaN();
}

SceneMarginals infer_scene_marginals(const SceneModel& sm, const SceneEvidence& evidence,
                                     const MarginalOptions& options) {
  if (auto e = options.validate(); !e.empty()) throw PriorError("marginal options: " + e);
  std::vector<engine::QueryPattern> query;
  for (engine::PredId p : sm.query_preds) query.push_back(engine::QueryPattern{p, {}});
  grammar::Diagnostics diags;
  engine::GroundOptions go;
  go.hard_violation_is_error = true;
  go.include_unconstrained_query_atoms = true;
  auto net = engine::ground(sm.model, evidence_database(sm, evidence), query, go, diags);
  if (!net) {
    std::string msg = "scene marginals: grounding the rules failed";
    for (const auto& d : diags.sorted()) msg += ": " + d.message;
    throw PriorError(msg);
  }

  SceneMarginals out;
  engine::InferenceResult r;
  switch (options.method) {
    case QueryMethod::Auto:
      try {
        r = engine::infer_exact(*net, options.exact);
      } catch (const engine::InferenceError& e) {
        // Too large to enumerate: variable elimination (exact), else MC-SAT.
        const auto t0 = std::chrono::steady_clock::now();
        if (auto p = marginals_elimination(*net, options.max_elimination_entries)) {
          r = engine::InferenceResult{};
          r.method = "exact";
          r.marginals = std::move(*p);
          r.converged = true;
          r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          out.message = "exact by variable elimination (components above the enumeration bound)";
        } else {
          r = engine::infer_mcsat(*net, options.mcsat);
          out.message = std::string("exact inference refused (") + e.what() + "); used MC-SAT";
        }
      }
      break;
    case QueryMethod::Exact:
      r = engine::infer_exact(*net, options.exact);
      break;
    case QueryMethod::McSat:
      r = engine::infer_mcsat(*net, options.mcsat);
      break;
    case QueryMethod::Gibbs:
      r = engine::infer_gibbs(*net, options.gibbs);
      break;
  }
  out.method = r.method;
  out.samples = r.samples;
  out.seconds = r.seconds;
  out.converged = r.converged;
  if (!r.message.empty()) out.message += (out.message.empty() ? "" : "; ") + r.message;

  std::unordered_map<std::uint32_t, std::size_t> body_of;  // ConstId index -> body
  for (std::size_t b = 0; b < sm.body_constants.size(); ++b)
    body_of[engine::index(sm.body_constants[b])] = b;
  std::unordered_map<std::uint32_t, std::size_t> column;  // PredId index -> column
  for (engine::PredId p : sm.query_preds) {
    if (sm.model.predicate(p).arity() != 1) continue;
    column[engine::index(p)] = out.predicates.size();
    out.predicates.push_back(sm.model.predicate(p).name);
  }
  out.p.assign(
      sm.body_constants.size(),
      std::vector<double>(out.predicates.size(), std::numeric_limits<double>::quiet_NaN()));
  for (std::uint32_t a = 0; a < net->num_atoms(); ++a) {
    const auto atom = engine::make_id<engine::AtomId>(a);
    if (!net->is_query(atom) || a >= r.marginals.size()) continue;
    const auto args = net->atom_args(atom);
    auto col = column.find(engine::index(net->atom_pred(atom)));
    if (col != column.end() && args.size() == 1) {
      auto b = body_of.find(engine::index(args[0]));
      if (b != body_of.end()) {
        out.p[b->second][col->second] = r.marginals[a];
        continue;
      }
    }
    out.other_atoms.emplace_back(engine::atom_name(sm.model, *net, atom), r.marginals[a]);
  }
  return out;
}

}  // namespace ksmc::scene
