#pragma once
/// The model as `.mln` text that ksmc reads back: declarations, then one formula per line, fully
/// parenthesized (so it means the same in both dialects). Used by `ksmc check --print` and by
/// anything that writes a model (e.g. learned weights).

#include <string>

#include "engine/model/model.hpp"

namespace ksmc::engine {

/// The weight with 15 significant digits, trailing zeros dropped ("1.5", "-0.25",
/// "2.19722457733622"): within 1e-15 (relative) of w, and stable under re-reading.
std::string format_weight(double w);

/// One formula line: `WEIGHT FORMULA` (`@WEIGHT` when fixed), `FORMULA.` (hard) or `FORMULA`
/// (no weight given).
std::string print_formula_line(const Model& model, const WeightedFormula& wf);

/// The whole model: `type = {c1, c2}` for every type with a non-empty domain, every predicate
/// declaration (with `!`/`?` markers and Tuffy `*`), then every formula line (after `+`/`*`
/// expansion). Re-reading it gives the same model.
std::string print_model(const Model& model);

}  // namespace ksmc::engine
