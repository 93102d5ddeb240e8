#pragma once
/// The query marginals of a scene graph (supportive, supported, hidden, false, or whatever query
/// predicates the rules declare), inferred on the network grounded from the scene's evidence.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/infer/inference.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/evidence/rules.hpp"

namespace ksmc::scene {

enum class QueryMethod {
  Auto,   ///< exact: enumeration or variable elimination; MC-SAT past both bounds
  Exact,  ///< enumeration per component (fails on a component above the bound)
  McSat,  ///< MC-SAT with mcsat.sampler.samples samples
  Gibbs,  ///< Gibbs sampling
};

/// Parses "auto", "exact", "mcsat", "gibbs"; nullopt otherwise.
[[nodiscard]] std::optional<QueryMethod> parse_query_method(const std::string& name);
[[nodiscard]] std::string query_method_name(QueryMethod m);

struct MarginalOptions {
  /// Default Auto: exact values are deterministic and, for the table-top rules, take well under
  /// a millisecond for scenes up to a dozen objects; MC-SAT is used past the bound.
  QueryMethod method = QueryMethod::Auto;
  /// Enumeration bound of Auto and Exact (default 16 atoms a component); Auto reduces larger
  /// components by variable elimination (marginals_elimination, exact) while its tables stay
  /// within max_elimination_entries, and falls back to MC-SAT past that.
  engine::ExactOptions exact = [] {
    engine::ExactOptions e;
    e.max_component_atoms = 16;
    return e;
  }();
  std::uint64_t max_elimination_entries = std::uint64_t{1} << 20;
  /// MC-SAT defaults here: 20000 samples after 500 burn-in, which keeps the marginals of the
  /// example scenes within about +-0.01 of exact across seeds.
  engine::McSatOptions mcsat = [] {
    engine::McSatOptions o;
    o.sampler.samples = 20000;
    o.sampler.burn_in = 500;
    return o;
  }();
  engine::GibbsOptions gibbs = [] {
    engine::GibbsOptions o;
    o.sampler.samples = 20000;
    o.sampler.burn_in = 500;
    return o;
  }();
  [[nodiscard]] std::string validate() const;
};

/// Marginals of the query atoms, per body for unary query predicates.
struct SceneMarginals {
  std::vector<std::string> predicates;  ///< unary query predicates, in declaration order
  std::vector<std::vector<double>> p;   ///< [body][predicate]; NaN when the atom is not reported
  /// Query atoms of predicates of other arity: "pred(A,B)" and probability.
  std::vector<std::pair<std::string, double>> other_atoms;
  std::string method;  ///< the method used ("exact", "mcsat", "gibbs")
  std::uint64_t samples = 0;
  double seconds = 0;
  bool converged = true;
  std::string message;  ///< e.g. why Auto fell back to MC-SAT
  /// Probability of `predicate` for `body`, NaN when unknown.
  [[nodiscard]] double get(std::size_t body, const std::string& predicate) const;
};

/// Grounds the rules against the evidence and infers the query marginals. Throws PriorError
/// (scene/analysis/prior.hpp) when the evidence breaks a hard rule or grounding fails, and passes
/// on engine::InferenceError.
SceneMarginals infer_scene_marginals(const SceneModel& model, const SceneEvidence& evidence,
                                     const MarginalOptions& options);

}  // namespace ksmc::scene
