// Probability constraints `P(F) = p`: ProbCog's iterative proportional fitting of the
// constrained formulas' weights against the prior (see probability_fit.hpp).
#include "engine/learn/probability_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/ground/grounder.hpp"
#include "fmt/format.h"

namespace ksmc::engine {

namespace {

/// The ground atom a constraint is about, and whether F is its negation.
struct Target {
  QueryPattern pattern;
  bool negated = false;
};

std::optional<Target> target_of(const Model& model, const ProbabilityConstraint& c,
                                grammar::Diagnostics& diags) {
  const WeightedFormula& wf = model.formulas[c.formula];
  Target t;
  const Formula* atom = &wf.formula;
  if (atom->op == Formula::Op::Not) {
    t.negated = true;
    atom = &atom->children[0];
  }
  t.pattern.pred = atom->pred;
  for (const Term& term : atom->terms) {
    if (term.kind == Term::Kind::Constant) {
      t.pattern.args.emplace_back(make_id<ConstId>(term.id));
      continue;
    }
    // ProbCog grounds the formula at the first constant of each variable's domain.
    const Variable& v = wf.variables[term.id];
    const TypeInfo& type = model.type(v.type);
    if (type.domain.empty()) {
      diags.error(c.loc, fmt::format("probability constraint: type '{}' of variable '{}' has no "
                                     "constants to ground the formula with",
                                     type.name, v.name));
      return std::nullopt;
    }
    t.pattern.args.emplace_back(type.domain.front());
  }
  return t;
}

/// P(F) of every target in the prior (no evidence).
std::optional<std::vector<double>> prior_probabilities(const Model& model,
                                                       const std::vector<Target>& targets,
                                                       const ProbabilityFitOptions& options,
                                                       bool& sampled, grammar::Diagnostics& diags) {
  std::vector<QueryPattern> query;
  for (const Target& t : targets) query.push_back(t.pattern);
  GroundOptions ground_options;
  auto net = ground(model, Database{}, query, ground_options, diags);
  if (!net) return std::nullopt;
  InferenceResult result;
  try {
    result = infer_exact(*net, options.exact);
  } catch (const InferenceError&) {
    sampled = true;
    try {
      result = infer_mcsat(*net, options.mcsat);
    } catch (const InferenceError& e) {
      diags.error(grammar::SourceLoc{},
                  fmt::format("probability constraints: inference failed: {}", e.what()));
      return std::nullopt;
    }
  }
  std::vector<double> out;
  for (const Target& t : targets) {
    double q = -1;
    for (std::size_t a = 0; a < net->num_atoms(); ++a) {
      const AtomId id = make_id<AtomId>(a);
      if (net->atom_pred(id) == t.pattern.pred && t.pattern.matches(net->atom_args(id))) {
        q = result.marginals[a];
        break;
      }
    }
    if (q < 0) {
      // Not an unknown atom of the network: the hard formulas decide it (ProbCog treats 0 and 1
      // through its precision below).
      q = 0.5;
    }
    out.push_back(t.negated ? 1.0 - q : q);
  }
  return out;
}

}  // namespace

std::optional<ProbabilityFitResult> fit_probability_constraints(
    Model& model, const ProbabilityFitOptions& options, grammar::Diagnostics& diags) {
  ProbabilityFitResult out;
  const auto& constraints = model.probability_constraints;
  if (constraints.empty()) {
    out.converged = true;
    return out;
  }
  std::vector<Target> targets;
  for (const ProbabilityConstraint& c : constraints) {
    auto t = target_of(model, c, diags);
    if (!t) return std::nullopt;
    targets.push_back(std::move(*t));
  }
  const std::size_t n = constraints.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double want = constraints[i].probability;
    if (want <= 0.0 || want >= 1.0) {
      diags.error(constraints[i].loc,
                  fmt::format("probability constraint P = {} cannot be met by a finite weight; "
                              "write the formula as hard instead",
                              want));
      return std::nullopt;
    }
  }
  // Rounds over the constraints in turn (ProbCog). Within a round, each constraint's weight
  // is solved for on its own: ProbCog's step log(p (1 - q) / (q (1 - p))), kept inside the
  // bracket of weights known to give q < p and q > p, bisecting when it leaves it (ProbCog's
  // plain step alternates between q = 0.99 and q = 0.002 on autocorr.mln and never meets p).
  constexpr double kPrecision = 1e-3;  // ProbCog's clamp of q away from 0 and 1
  constexpr int kInnerSteps = 60;
  for (std::uint32_t round = 0;; ++round) {
    auto q = prior_probabilities(model, targets, options, out.sampled, diags);
    if (!q) return std::nullopt;
    out.max_deviation = 0;
    for (std::size_t i = 0; i < n; ++i) {
      out.max_deviation =
          std::max(out.max_deviation, std::abs((*q)[i] - constraints[i].probability));
    }
    if (out.max_deviation <= options.threshold) {
      out.converged = true;
      return out;
    }
    if (round == options.max_rounds) return out;
    for (std::size_t i = 0; i < n; ++i) {
      const double want = constraints[i].probability;
      double& w = model.formulas[constraints[i].formula].weight;
      double lo = -std::numeric_limits<double>::infinity();
      double hi = std::numeric_limits<double>::infinity();
      // The other constraints' weights moved since q was computed.
      auto now = i == 0 ? q : prior_probabilities(model, targets, options, out.sampled, diags);
      if (!now) return std::nullopt;
      double have = (*now)[i];
      for (int step = 0; step < kInnerSteps && std::abs(have - want) > options.threshold / 2;
           ++step) {
        // q grows with the weight of the formula it is the probability of.
        if (have < want) {
          lo = std::max(lo, w);
        } else {
          hi = std::min(hi, w);
        }
        const double clamped = std::clamp(have, kPrecision, 1.0 - kPrecision);
        double next = w + std::log(want * (1.0 - clamped) / (clamped * (1.0 - want)));
        if (!(next > lo && next < hi) && std::isfinite(lo) && std::isfinite(hi)) {
          next = (lo + hi) / 2;
        }
        w = next;
        ++out.updates;
        auto again = prior_probabilities(model, targets, options, out.sampled, diags);
        if (!again) return std::nullopt;
        have = (*again)[i];
      }
    }
  }
}

}  // namespace ksmc::engine
