// Alchemy's `*` (all sign combinations of the starred atoms) and `+x` (one formula, with its own
// weight, per constant of x's type) expansions, done after all evidence has grown the domains.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

void expand_plain(BuildContext& ctx, PendingFormula&& pending, std::vector<WeightedFormula>& out);

namespace {

Formula& at_path(Formula& f, const std::vector<std::uint32_t>& path) {
  Formula* node = &f;
  for (std::uint32_t i : path) node = &node->children.at(i);
  return *node;
}

void substitute(Formula& f, std::uint32_t var, ConstId c) {
  for (Term& t : f.terms) {
    if (t.kind == Term::Kind::Variable && t.id == var) t = Term::constant(c);
  }
  for (Formula& child : f.children) substitute(child, var, c);
}

void renumber(Formula& f, const std::vector<std::uint32_t>& map) {
  for (Term& t : f.terms) {
    if (t.kind == Term::Kind::Variable) t.id = map[t.id];
  }
  for (std::uint32_t& v : f.bound) v = map[v];
  for (Formula& child : f.children) renumber(child, map);
}

/// Removes the variables in `gone` (already substituted) and renumbers the rest in order.
void drop_variables(WeightedFormula& wf, const std::vector<std::uint32_t>& gone) {
  std::vector<bool> removed(wf.variables.size(), false);
  for (std::uint32_t v : gone) removed[v] = true;
  std::vector<std::uint32_t> map(wf.variables.size(), 0);
  std::vector<Variable> kept;
  for (std::size_t v = 0; v < wf.variables.size(); ++v) {
    if (removed[v]) continue;
    map[v] = static_cast<std::uint32_t>(kept.size());
    kept.push_back(wf.variables[v]);
  }
  wf.variables = std::move(kept);
  renumber(wf.formula, map);
}

void append_expansion(std::string& s, const std::string& part) {
  if (!s.empty()) s += ' ';
  s += part;
}

bool mentions_fuzzy(const Model& m, const Formula& f) {
  if (f.op == Formula::Op::Atom && m.predicate(f.pred).fuzzy) return true;
  for (const Formula& c : f.children) {
    if (mentions_fuzzy(m, c)) return true;
  }
  return false;
}

/// pracmln `#fuzzy` (FuzzyLogic: a conjunction's truth is the minimum of its children's): the
/// copies of `wf`, one per binding of its fuzzy atoms to evidence atoms of degree > 0, each
/// weighted by wf's weight times the smallest degree, the fuzzy atoms removed. Errors for what
/// is not supported yet (a fuzzy atom other than a positive literal of a top-level
/// conjunction, a hard formula).
void expand_fuzzy(BuildContext& ctx, WeightedFormula&& wf, std::vector<WeightedFormula>& out) {
  const Model& m = ctx.model;
  std::vector<Formula> literals;
  if (wf.formula.op == Formula::Op::And) {
    literals = wf.formula.children;
  } else {
    literals.push_back(wf.formula);
  }
  std::vector<const Formula*> fuzzy;
  std::vector<Formula> rest;
  for (const Formula& l : literals) {
    if (l.op == Formula::Op::Atom && m.predicate(l.pred).fuzzy) {
      fuzzy.push_back(&l);
    } else if (mentions_fuzzy(m, l)) {
      ctx.diags().error(l.loc,
                        "a fuzzy atom (pracmln #fuzzy) other than a positive literal of a "
                        "conjunction is not supported yet");
      return;
    } else {
      rest.push_back(l);
    }
  }
  if (wf.hard) {
    ctx.diags().error(wf.loc,
                      "a hard formula with fuzzy atoms (pracmln #fuzzy) is not "
                      "supported yet");
    return;
  }
  struct Partial {
    std::vector<std::optional<ConstId>> value;  ///< per variable
    double degree = 1.0;
  };
  std::vector<Partial> partials{
      Partial{std::vector<std::optional<ConstId>>(wf.variables.size()), 1.0}};
  static const std::vector<std::pair<std::vector<ConstId>, double>> kNone;
  for (const Formula* atom : fuzzy) {
    auto it = ctx.fuzzy_degrees.find(index(atom->pred));
    const auto& given = it == ctx.fuzzy_degrees.end() ? kNone : it->second;
    std::vector<Partial> next;
    for (const Partial& p : partials) {
      for (const auto& [args, degree] : given) {
        if (degree <= 0.0) continue;  // min(0, ...) = 0: the grounding contributes nothing
        Partial q = p;
        bool match = true;
        for (std::size_t i = 0; i < args.size() && match; ++i) {
          const Term& t = atom->terms[i];
          if (t.kind == Term::Kind::Constant) {
            match = make_id<ConstId>(t.id) == args[i];
          } else if (q.value[t.id]) {
            match = *q.value[t.id] == args[i];
          } else {
            q.value[t.id] = args[i];
          }
        }
        if (!match) continue;
        q.degree = std::min(q.degree, degree);
        next.push_back(std::move(q));
      }
    }
    partials = std::move(next);
  }
  for (const Partial& p : partials) {
    if (rest.empty()) break;  // only fuzzy atoms: a constant feature, no effect on any world
    WeightedFormula copy = wf;
    copy.formula = rest.size() == 1 ? rest[0] : wf.formula;
    if (rest.size() > 1) copy.formula.children = rest;
    std::vector<std::uint32_t> bound;
    std::vector<std::string> parts;
    for (std::uint32_t v = 0; v < p.value.size(); ++v) {
      if (!p.value[v]) continue;
      substitute(copy.formula, v, *p.value[v]);
      bound.push_back(v);
      parts.push_back(fmt::format("{}={}", wf.variables[v].name, m.constants.name(*p.value[v])));
    }
    copy.weight = wf.weight * p.degree;
    append_expansion(copy.expansion, fmt::format("fuzzy({})={}", fmt::join(parts, ","), p.degree));
    drop_variables(copy, bound);
    out.push_back(std::move(copy));
  }
}

}  // namespace

void expand_formula(BuildContext& ctx, PendingFormula&& pending,
                    std::vector<WeightedFormula>& out) {
  if (mentions_fuzzy(ctx.model, pending.wf.formula)) {
    std::vector<WeightedFormula> copies;
    expand_plain(ctx, std::move(pending), copies);
    for (WeightedFormula& wf : copies) expand_fuzzy(ctx, std::move(wf), out);
    return;
  }
  expand_plain(ctx, std::move(pending), out);
}

void expand_plain(BuildContext& ctx, PendingFormula&& pending, std::vector<WeightedFormula>& out) {
  if (pending.weight_var && std::find(pending.plus_vars.begin(), pending.plus_vars.end(),
                                      *pending.weight_var) == pending.plus_vars.end()) {
    pending.plus_vars.push_back(*pending.weight_var);
  }
  if (pending.star_paths.empty() && pending.plus_vars.empty()) {
    out.push_back(std::move(pending.wf));
    return;
  }
  // `*`: 2^k copies; sign '+' keeps the atom as written, '-' negates it.
  std::vector<WeightedFormula> signed_copies;
  const std::size_t k = pending.star_paths.size();
  if (k == 0) {
    signed_copies.push_back(pending.wf);
  } else {
    for (std::size_t mask = 0; mask < (std::size_t{1} << k); ++mask) {
      WeightedFormula copy = pending.wf;
      std::string signs;
      for (std::size_t i = 0; i < k; ++i) {
        const bool negated = (mask >> (k - 1 - i)) & 1U;
        signs += negated ? '-' : '+';
        if (!negated) continue;
        Formula& atom = at_path(copy.formula, pending.star_paths[i]);
        Formula neg;
        neg.op = Formula::Op::Not;
        neg.loc = atom.loc;
        neg.children.push_back(std::move(atom));
        atom = std::move(neg);
      }
      append_expansion(copy.expansion, "*signs=" + signs);
      signed_copies.push_back(std::move(copy));
    }
  }
  if (pending.plus_vars.empty()) {
    for (WeightedFormula& wf : signed_copies) out.push_back(std::move(wf));
    return;
  }
  // `+`: the cross product of the domains of the `+` variables, first variable slowest.
  std::vector<const std::vector<ConstId>*> domains;
  for (std::uint32_t v : pending.plus_vars) {
    domains.push_back(&ctx.model.type(pending.wf.variables[v].type).domain);
    if (domains.back()->empty()) {
      const Variable& var = pending.wf.variables[v];
      ctx.diags().warning("empty-expansion", pending.wf.loc,
                          fmt::format("'+{}' ranges over the empty domain of type '{}': the "
                                      "formula has no copies",
                                      var.name, ctx.model.type(var.type).name));
      return;
    }
  }
  // `#unique`: positions (in pending.plus_vars) of the unique variables, in the listed order.
  std::vector<std::size_t> unique_pos;
  for (std::uint32_t u : pending.unique_vars) {
    auto it = std::find(pending.plus_vars.begin(), pending.plus_vars.end(), u);
    if (it != pending.plus_vars.end()) {
      unique_pos.push_back(static_cast<std::size_t>(it - pending.plus_vars.begin()));
    }
  }
  const auto admissible = [&](const std::vector<std::size_t>& pos) {
    // Unique variables of one type take strictly increasing domain positions.
    for (std::size_t a = 0; a < unique_pos.size(); ++a) {
      for (std::size_t b = a + 1; b < unique_pos.size(); ++b) {
        const std::size_t i = unique_pos[a], j = unique_pos[b];
        if (domains[i] == domains[j] && pos[i] >= pos[j]) return false;
      }
    }
    return true;
  };
  for (const WeightedFormula& base : signed_copies) {
    std::vector<std::size_t> pos(domains.size(), 0);
    while (true) {
      WeightedFormula copy = base;
      std::vector<std::string> parts;
      bool weight_ok = admissible(pos);
      for (std::size_t i = 0; i < domains.size() && weight_ok; ++i) {
        ConstId c = (*domains[i])[pos[i]];
        std::uint32_t v = pending.plus_vars[i];
        substitute(copy.formula, v, c);
        const std::string& name = ctx.model.constants.name(c);
        if (pending.weight_var && v == *pending.weight_var) {
          // `conf:`: the constant is the weight.
          char* end = nullptr;
          const double w = std::strtod(name.c_str(), &end);
          if (name.empty() || end != name.c_str() + name.size() || !std::isfinite(w)) {
            ctx.diags().error(pending.wf.loc,
                              fmt::format("the weight variable '{}' takes the value '{}', which "
                                          "is not a number",
                                          base.variables[v].name, name));
            return;
          }
          copy.weight = w;
          parts.push_back(fmt::format("{}:={}", base.variables[v].name, name));
          continue;
        }
        parts.push_back(fmt::format("+{}={}", base.variables[v].name, name));
      }
      if (weight_ok) {
        append_expansion(copy.expansion, fmt::format("{}", fmt::join(parts, ",")));
        drop_variables(copy, pending.plus_vars);
        out.push_back(std::move(copy));
      }
      // Odometer step; done when the first (slowest) position wraps around.
      std::size_t i = domains.size();
      bool done = true;
      while (i > 0) {
        --i;
        if (++pos[i] < domains[i]->size()) {
          done = false;
          break;
        }
        pos[i] = 0;
      }
      if (done) break;
    }
  }
}

}  // namespace ksmc::engine::detail
