#pragma once
/// Warnings that need the evidence to mean something (build_model runs them when
/// BuildOptions::evidence_warnings is set and evidence was given):
///  - `undetermined-predicate`: a predicate used in formulas that no evidence mentions, that is
///    the conclusion of no formula and not a query: nothing makes its atoms true or false (e.g. a
///    scene predicate the backend does not compute);
///  - `implication-not-definition`: `a => p` where p is concluded by no other formula and has no
///    evidence: p is only pushed towards true where a holds and stays open elsewhere, which shifts
///    every marginal of p; a definition is written `a <=> p`.
/// A formula's conclusions are the atoms right of `=>`, both sides of `<=>`, and every atom of a
/// formula that is no implication or equivalence (a clause concludes each of its literals).

#include <vector>

#include "engine/model/builder.hpp"

namespace ksmc::engine::detail {

void evidence_warnings(const grammar::ast::MlnFile& mln, const Model& model,
                       const std::vector<Database>& databases, const BuildOptions& options,
                       grammar::Diagnostics& diags);

}  // namespace ksmc::engine::detail
