#pragma once
/// ProbCog/pracmln probability constraints `P(F) = p` (docs/dialects.md): the weights of the
/// constrained formulas are fitted so that the model's prior probability of each F meets its p,
/// as ProbCog's MRF._fitProbabilityConstraints does: F is grounded at the first constant of each
/// variable's type; in turn, each constraint's weight moves by log(p (1 - q) / (q (1 - p))),
/// q the current probability from inference without evidence (the model's final domains), until
/// every |q - p| is at most the threshold or the rounds are used up. Unlike ProbCog, each
/// constraint's weight is solved for within a round (ProbCog's step kept inside a bracket of
/// weights, bisection when it leaves it): ProbCog's plain step oscillates on coupled formulas.

#include <cstdint>
#include <optional>

#include "engine/infer/inference.hpp"
#include "engine/model/model.hpp"
#include "grammar/diagnostics.hpp"

namespace ksmc::engine {

struct ProbabilityFitOptions {
  double threshold = 0.002;  ///< ProbCog's probabilityFittingThreshold
  /// Rounds over all constraints (ProbCog: probabilityFittingMaxSteps = 20 single steps; the
  /// coordinate solve needs more rounds when constrained formulas are strongly coupled).
  std::uint32_t max_rounds = 200;
  ExactOptions exact;  ///< used while the prior network is small enough
  /// Used when exact enumeration refuses the network (ProbCog: fittingMethod MC-SAT).
  McSatOptions mcsat;
};

struct ProbabilityFitResult {
  std::uint32_t updates = 0;  ///< weight updates made
  double max_deviation = 0;   ///< max |q - p| at the last inference
  bool converged = false;     ///< max_deviation <= threshold
  bool sampled = false;       ///< MC-SAT was used (the network was too large for exact)
};

/// Fits model.formulas[c.formula].weight for every c in model.probability_constraints (each
/// constrained formula is a soft atom or negated atom, checked by the builder). Returns nullopt
/// after a located error (a variable's type without constants, a hard formula contradicting
/// the constraint, an inference failure).
std::optional<ProbabilityFitResult> fit_probability_constraints(
    Model& model, const ProbabilityFitOptions& options, grammar::Diagnostics& diags);

}  // namespace ksmc::engine
