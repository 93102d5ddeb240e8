#include "engine/model/model_text.hpp"

#include <cmath>

#include "engine/model/normal_form.hpp"
#include "fmt/format.h"

namespace ksmc::engine {

std::string format_weight(double w) {
  if (w == 0.0) return "0";  // also -0
  // 15 significant digits: text -> double -> text is then stable even when a reader's decimal
  // conversion is off by an ulp (Spirit's double parser is), at a relative cost below 1e-15.
  return fmt::format("{:.15g}", w);
}

std::string print_formula_line(const Model& model, const WeightedFormula& wf) {
  std::string f = print_formula(model, wf);
  if (wf.hard) return f + ".";
  if (!wf.has_weight) return f;
  // Tuffy's `@w`: a weight that learning keeps fixed.
  return (wf.fixed ? "@" : "") + format_weight(wf.weight) + " " + f;
}

std::string print_model(const Model& model) {
  std::string out;
  for (const TypeInfo& t : model.types) {
    if (t.domain.empty()) continue;
    out += t.name + " = {";
    for (std::size_t i = 0; i < t.domain.size(); ++i) {
      if (i > 0) out += ", ";
      out += print_constant(model.constants.name(t.domain[i]));
    }
    out += "}\n";
  }
  if (!out.empty()) out += '\n';
  for (const PredicateInfo& p : model.predicates) {
    if (p.closed_world_decl) out += '*';
    out += p.name + '(';
    for (std::size_t i = 0; i < p.arity(); ++i) {
      if (i > 0) out += ", ";
      out += model.type(p.arg_types[i]).name;
      if (p.arg_constraints[i] == ArgConstraint::ExactlyOne) out += '!';
      if (p.arg_constraints[i] == ArgConstraint::AtMostOne) out += '?';
    }
    out += ")\n";
  }
  if (!model.predicates.empty() && !model.formulas.empty()) out += '\n';
  for (const WeightedFormula& wf : model.formulas) {
    out += print_formula_line(model, wf);
    out += '\n';
  }
  return out;
}

}  // namespace ksmc::engine
