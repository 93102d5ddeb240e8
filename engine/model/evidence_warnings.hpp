#pragma once
/// Warnings that need the evidence to mean something (`ksmc check -e` and the language server
/// run them after build_model; nothing is reported without evidence):
///  - `undetermined-predicate`: a predicate used in formulas that no evidence mentions, that is
///    the conclusion of no formula and not a query: nothing makes its atoms true or false (e.g. a
///    scene predicate the backend does not compute);
///  - `implication-not-definition`: `a => p` where p is concluded by no other formula and has no
///    evidence: p is only pushed towards true where a holds and stays open elsewhere, which shifts
///    every marginal of p; a definition is written `a <=> p`.
/// A formula's conclusions are the atoms right of `=>`, both sides of `<=>`, and every atom of a
/// formula that is no implication or equivalence (a clause concludes each of its literals).

#include <string>
#include <vector>

#include "engine/model/builder.hpp"

namespace ksmc::engine {

/// Whether the warning of that name is one of the above (its meaning depends on the evidence).
inline bool depends_on_evidence(const std::string& warning_name) {
  return warning_name == "undetermined-predicate" || warning_name == "implication-not-definition";
}

/// `queries`: predicates that will be queried (they are computed, so both warnings skip them).
void evidence_warnings(const grammar::ast::MlnFile& mln, const BuiltModel& built,
                       const std::vector<std::string>& queries, grammar::Diagnostics& diags);

}  // namespace ksmc::engine
