// From an AST formula statement to a typed model formula: scoped variables, type inference,
// constants into domains, weights (DESIGN.md "Language" and "Semantics").
#include <algorithm>
#include <cmath>

#include "engine/model/builder_internal.hpp"
#include "engine/model/normal_form.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

namespace {

using Op = Formula::Op;

struct VarInfo {
  std::optional<TypeId> type;
  SourceLoc typed_at;   ///< the use that fixed the type
  SourceLoc first_use;  ///< first occurrence in an atom or equality
  int uses = 0;
  bool bound = false;
  bool plus = false;
};

/// A term of an equality, kept until all atoms have typed the variables.
struct EqSide {
  Term term;
  SourceLoc loc;
  std::string name;
};
struct PendingEquality {
  EqSide lhs, rhs;
  SourceLoc loc;
};

class Converter {
 public:
  Converter(BuildContext& ctx, WeightedFormula& wf, PendingFormula& pending)
      : ctx_(ctx), wf_(wf), pending_(pending) {
    scopes_.emplace_back();
  }

  bool failed() const { return failed_; }
  /// Indices into BuildContext::arithmetic of the `[expr]` terms of this formula.
  const std::vector<std::size_t>& arithmetic() const { return arithmetic_; }

  Formula convert(const ast::Formula& f) {
    using Kind = ast::Formula::Kind;
    Formula out;
    out.loc = f.loc;
    switch (f.kind) {
      case Kind::Atom:
        return convert_atom(f);
      case Kind::Equal:
      case Kind::NotEqual: {
        out.op = Op::Equal;
        if (f.args.size() != 2) {
          fail(f.loc, "an equality needs exactly two terms");
          return out;
        }
        const std::size_t first_local = local_functions_.size();
        EqSide sides[2];
        for (int i = 0; i < 2; ++i) {
          const ast::Term& t = f.args[i];
          sides[i] = EqSide{term_of(t, std::nullopt), t.loc, t.name};
          out.terms.push_back(sides[i].term);
        }
        equalities_.push_back(PendingEquality{sides[0], sides[1], f.loc});
        ++literals_;
        if (f.kind == Kind::NotEqual) {
          Formula n;
          n.op = Op::Not;
          n.loc = f.loc;
          n.children.push_back(std::move(out));
          return wrap_local(std::move(n), first_local);
        }
        return wrap_local(std::move(out), first_local);
      }
      case Kind::Not:
      case Kind::And:
      case Kind::Or:
      case Kind::Implies:
      case Kind::Iff: {
        out.op = f.kind == Kind::Not       ? Op::Not
                 : f.kind == Kind::And     ? Op::And
                 : f.kind == Kind::Or      ? Op::Or
                 : f.kind == Kind::Implies ? Op::Implies
                                           : Op::Iff;
        for (std::size_t i = 0; i < f.children.size(); ++i) {
          path_.push_back(static_cast<std::uint32_t>(i));
          out.children.push_back(convert(f.children[i]));
          path_.pop_back();
        }
        return out;
      }
      case Kind::Exists:
      case Kind::Forall: {
        out.op = f.kind == Kind::Exists ? Op::Exists : Op::Forall;
        scopes_.emplace_back();
        for (const ast::Term& v : f.variables) {
          if (v.kind != ast::Term::Kind::Variable) {
            fail(v.loc, fmt::format("'{}' after {} is not a variable", v.name,
                                    f.kind == Kind::Exists ? "EXIST" : "FORALL"));
            continue;
          }
          std::uint32_t id = new_variable(v.name);
          info_[id].bound = true;
          scopes_.back().emplace_back(v.name, id);
          out.bound.push_back(id);
        }
        path_.push_back(0);
        out.children.push_back(convert(f.children.at(0)));
        path_.pop_back();
        scopes_.pop_back();
        return out;
      }
    }
    fail(f.loc, "malformed formula");
    return out;
  }

  /// After the whole formula: types through equalities, untyped variables, single uses.
  void finish() {
    // Equalities pass types between variables until nothing changes.
    for (bool changed = true; changed;) {
      changed = false;
      for (const PendingEquality& eq : equalities_) {
        auto* l = var_info(eq.lhs.term);
        auto* r = var_info(eq.rhs.term);
        if (l && r && l->type.has_value() != r->type.has_value()) {
          VarInfo* from = l->type ? l : r;
          VarInfo* to = l->type ? r : l;
          to->type = from->type;
          to->typed_at = eq.loc;
          changed = true;
        }
      }
    }
    for (const PendingEquality& eq : equalities_) {
      auto* l = var_info(eq.lhs.term);
      auto* r = var_info(eq.rhs.term);
      if (l && r && l->type && r->type && *l->type != *r->type) {
        Diagnostic& d = ctx_.diags().error(
            eq.loc, fmt::format("the two sides of '=' have different types: '{}' is '{}', '{}' is "
                                "'{}'",
                                eq.lhs.name, ctx_.model.type(*l->type).name, eq.rhs.name,
                                ctx_.model.type(*r->type).name));
        d.notes.push_back({l->typed_at, fmt::format("'{}' gets type '{}' here", eq.lhs.name,
                                                    ctx_.model.type(*l->type).name)});
        d.notes.push_back({r->typed_at, fmt::format("'{}' gets type '{}' here", eq.rhs.name,
                                                    ctx_.model.type(*r->type).name)});
        failed_ = true;
      }
      // A constant compared with a typed variable belongs to that type's domain.
      for (auto [var_side, const_side] :
           {std::pair{&eq.lhs, &eq.rhs}, std::pair{&eq.rhs, &eq.lhs}}) {
        auto* v = var_info(var_side->term);
        if (v && v->type && const_side->term.kind == Term::Kind::Constant) {
          if (!ctx_.add_constant(*v->type, make_id<ConstId>(const_side->term.id), const_side->loc))
            failed_ = true;
        }
      }
    }
    for (std::size_t i = 0; i < info_.size(); ++i) {
      VarInfo& v = info_[i];
      if (!v.type) {
        fail(v.first_use.valid() ? v.first_use : wf_.loc,
             fmt::format("cannot infer the type of variable '{}' (it is not an argument of any "
                         "predicate)",
                         wf_.variables[i].name));
        continue;
      }
      wf_.variables[i].type = *v.type;
      // A unit formula (`w P(x)`, a prior) naturally mentions its variables once.
      // No warnings for a formula with errors (its uses may not all have been counted).
      if (!failed_ && literals_ > 1 && !v.bound && !v.plus && v.uses == 1) {
        ctx_.diags().warning(
            "single-variable", v.first_use,
            fmt::format("variable '{}' occurs only once in this formula", wf_.variables[i].name));
      }
    }
  }

 private:
  void fail(SourceLoc loc, std::string msg) {
    ctx_.diags().error(loc, std::move(msg));
    failed_ = true;
  }

  VarInfo* var_info(const Term& t) {
    return t.kind == Term::Kind::Variable ? &info_[t.id] : nullptr;
  }

  std::uint32_t new_variable(const std::string& name) {
    std::uint32_t id = static_cast<std::uint32_t>(wf_.variables.size());
    wf_.variables.push_back(Variable{name, TypeId{}});
    info_.emplace_back();
    return id;
  }

  /// Resolves a term; `type` is the argument type when the term is an atom argument.
  Term term_of(const ast::Term& t, std::optional<TypeId> type) {
    switch (t.kind) {
      case ast::Term::Kind::Function:
        // LoMRF `t++` / `t--`, Alchemy's internal `succ(t)` (unless the model declares its own
        // `succ`): the successor / predecessor in an integer domain.
        if (t.name == "++" || t.name == "--")
          return successor_term(t, type, t.name == "++" ? 1 : -1);
        if (t.name == "[]") return arithmetic_term(t, type);
        if (t.name == "succ" && !ctx_.model.find_predicate(t.name)) {
          return successor_term(t, type, 1);
        }
        return function_term(t, type);
      case ast::Term::Kind::Constant: {
        ConstId c = ctx_.model.constants.intern(t.name);
        if (type && !ctx_.add_constant(*type, c, t.loc)) failed_ = true;
        return Term::constant(c);
      }
      case ast::Term::Kind::Variable:
        break;
    }
    // pracmln's PRAC grammar: `?x` is a variable (grammar/ turns the file's other lower-case
    // names into constants).
    if (t.exist_unique && ctx_.options().dialect != grammar::Dialect::Pracmln) {
      fail(t.loc, fmt::format("pracmln variable '?{}' (PRAC grammar): read with --dialect pracmln",
                              t.name));
    }
    std::optional<std::uint32_t> id;
    // Innermost binding first; formulas have few variables, so a linear scan is fastest.
    for (auto s = scopes_.rbegin(); s != scopes_.rend() && !id; ++s) {
      for (const auto& [name, var] : *s) {
        if (name == t.name) id = var;
      }
    }
    if (!id) {
      id = new_variable(t.name);
      scopes_.front().emplace_back(t.name, *id);
    }
    VarInfo& v = info_[*id];
    ++v.uses;
    if (!v.first_use.valid()) v.first_use = t.loc;
    if (t.plus) {
      if (v.bound) {
        fail(t.loc, fmt::format("'+' on the quantified variable '{}' is not supported", t.name));
      } else if (!v.plus) {
        v.plus = true;
        pending_.plus_vars.push_back(*id);
      }
    }
    if (type) {
      if (!v.type) {
        v.type = type;
        v.typed_at = t.loc;
      } else if (*v.type != *type) {
        Diagnostic& d = ctx_.diags().error(
            t.loc, fmt::format("variable '{}' is used here as type '{}' but as type '{}' before",
                               t.name, ctx_.model.type(*type).name, ctx_.model.type(*v.type).name));
        d.notes.push_back({v.typed_at, fmt::format("'{}' is used as type '{}' here", t.name,
                                                   ctx_.model.type(*v.type).name)});
        failed_ = true;
      }
    }
    return Term::var(*id);
  }

  /// A function term f(a...) is a fresh variable v of f's return type with the literal
  /// f(v, a...) as an antecedent: of the whole formula (Alchemy's funcVar replacement), or, when
  /// an argument is a quantified variable, of the atom inside the quantifier
  /// (`FORALL v (f(v, a) => atom)`, see wrap_local).
  Term function_term(const ast::Term& t, std::optional<TypeId> type) {
    auto p = ctx_.model.find_predicate(t.name);
    if (!p || !ctx_.model.predicate(*p).function) {
      if (p) {
        Diagnostic& d = ctx_.diags().error(
            t.loc,
            fmt::format("'{}' is a predicate, not a function, so it cannot be a term", t.name));
        d.notes.push_back({ctx_.model.predicate(*p).decl, "declared here"});
        failed_ = true;
      } else if (t.name == "succ" || t.name == "plus" || t.name == "minus" || t.name == "times" ||
                 t.name == "dividedBy" || t.name == "mod" || t.name == "concat") {
        fail(t.loc, fmt::format("Alchemy internal function '{}' is not supported yet", t.name));
      } else {
        fail(t.loc, fmt::format("undeclared function '{}' (declare it as 'type {}(types)')", t.name,
                                t.name));
      }
      return Term::constant(ctx_.model.constants.intern(t.name));
    }
    return function_literal(t, type, *p);
  }

  /// `t++`, `t--`, `succ(t)`: a function term of the built-in function n -> n + delta over the
  /// integer constants of the argument's type (BuildContext::successor_predicate); the last
  /// (first) point has no successor (predecessor), so such groundings are dropped, as for a
  /// function without a mapping.
  Term successor_term(const ast::Term& t, std::optional<TypeId> type, int delta) {
    const std::string shown = t.name == "succ"
                                  ? std::string("succ(...)")
                                  : (t.args.empty() ? std::string() : t.args[0].name) + t.name;
    if (t.args.size() != 1) {
      fail(t.loc, fmt::format("'{}' takes 1 argument but is given {}", t.name, t.args.size()));
      return Term::constant(ctx_.model.constants.intern(t.name));
    }
    if (!type) {
      fail(t.loc, fmt::format("the type of '{}' is not known here; use it as an argument of a "
                              "predicate",
                              shown));
      return Term::constant(ctx_.model.constants.intern(t.name));
    }
    return function_literal(t, type, ctx_.successor_predicate(*type, delta, t.loc));
  }

  /// RockIt `[expr]`: a fresh variable v of the argument's type with the antecedent
  /// `arith__n(v, vars...)`, a built-in function whose mappings add_numeric_atoms computes
  /// (its argument types are the variables' types, set once the formula is typed). Without
  /// variables, the value itself.
  Term arithmetic_term(const ast::Term& t, std::optional<TypeId> type) {
    const std::string shown = "[" + t.expression + "]";
    grammar::numeric::ParseError error;
    auto expr = grammar::numeric::parse(t.expression, error);
    if (!expr) {
      SourceLoc at = t.loc;
      at.col += static_cast<std::uint32_t>(1 + error.offset);
      fail(at, fmt::format("{} (in the arithmetic term '{}')", error.message, shown));
      return Term::constant(ctx_.model.constants.intern(shown));
    }
    if (!type) {
      fail(t.loc, fmt::format("the type of '{}' is not known here; use it as an argument of a "
                              "predicate",
                              shown));
      return Term::constant(ctx_.model.constants.intern(shown));
    }
    if (expr->variables.empty()) {
      auto v = grammar::numeric::evaluate(*expr, {});
      if (!v) {
        fail(t.loc, fmt::format("'{}' has no value (a division by zero, or a square root or "
                                "logarithm out of its domain)",
                                shown));
        return Term::constant(ctx_.model.constants.intern(shown));
      }
      ConstId c = ctx_.model.constants.intern(grammar::numeric::java_double_string(*v));
      if (!ctx_.add_constant(*type, c, t.loc)) failed_ = true;
      return Term::constant(c);
    }
    PredicateInfo info;
    info.name = fmt::format("arith__{}", ctx_.arithmetic.size() + 1);
    while (ctx_.model.find_predicate(info.name)) info.name += '_';
    info.function = true;
    info.closed_world_decl = true;
    info.decl = t.loc;
    info.arg_types.assign(expr->variables.size() + 1, *type);  // set after typing
    info.arg_constraints.assign(expr->variables.size() + 1, ArgConstraint::None);
    info.arg_constraints[0] = ArgConstraint::AtMostOne;
    const PredId id = make_id<PredId>(ctx_.model.predicates.size());
    ctx_.model.predicate_index.emplace(info.name, id);
    ctx_.model.predicates.push_back(std::move(info));
    ctx_.pred_used.push_back(true);

    Formula lit;
    lit.op = Op::Atom;
    lit.pred = id;
    lit.loc = t.loc;
    lit.terms.push_back(Term::var(0));  // the value, set below
    bool local = false;
    BuildContext::Arithmetic a;
    for (const std::string& name : expr->variables) {
      ast::Term v;
      v.kind = ast::Term::Kind::Variable;
      v.name = name;
      v.loc = t.loc;
      Term term = term_of(v, std::nullopt);
      if (info_[term.id].bound) local = true;
      a.formula_vars.push_back(term.id);
      lit.terms.push_back(term);
    }
    const std::uint32_t value = new_variable(fmt::format("fv{}_arith", ++function_vars_));
    VarInfo& vi = info_[value];
    vi.type = *type;
    vi.typed_at = t.loc;
    vi.first_use = t.loc;
    vi.uses = 2;
    vi.bound = local;
    lit.terms[0] = Term::var(value);
    a.pred = id;
    a.expr = std::move(*expr);
    a.text = shown;
    a.loc = t.loc;
    a.result = *type;
    arithmetic_.push_back(ctx_.arithmetic.size());
    ctx_.arithmetic.push_back(std::move(a));
    (local ? local_functions_ : top_functions_).push_back(std::move(lit));
    return Term::var(value);
  }

  Term function_literal(const ast::Term& t, std::optional<TypeId> type, PredId pred) {
    const std::optional<PredId> p = pred;
    const PredicateInfo info = ctx_.model.predicate(*p);
    if (info.arity() != t.args.size() + 1) {
      Diagnostic& d = ctx_.diags().error(
          t.loc, fmt::format("function '{}' takes {} argument{} but is given {}", t.name,
                             info.arity() - 1, info.arity() == 2 ? "" : "s", t.args.size()));
      d.notes.push_back({info.decl, fmt::format("'{}' is declared here", t.name)});
      failed_ = true;
      return Term::constant(ctx_.model.constants.intern(t.name));
    }
    Formula lit;
    lit.op = Op::Atom;
    lit.pred = *p;
    lit.loc = t.loc;
    lit.terms.push_back(Term::var(0));  // the value, set below
    bool local = false;
    for (std::size_t i = 0; i < t.args.size(); ++i) {
      Term a = term_of(t.args[i], info.arg_types[i + 1]);
      if (a.kind == Term::Kind::Variable && info_[a.id].bound) local = true;
      lit.terms.push_back(a);
    }
    const std::string fname = t.name == "++" ? "succ" : t.name == "--" ? "pred" : t.name;
    const std::uint32_t v = new_variable(fmt::format("fv{}_{}", ++function_vars_, fname));
    VarInfo& vi = info_[v];
    vi.type = info.arg_types[0];
    vi.typed_at = t.loc;
    vi.first_use = t.loc;
    vi.uses = 2;
    vi.bound = local;
    lit.terms[0] = Term::var(v);
    if (type && *type != info.arg_types[0]) {
      fail(t.loc,
           fmt::format("function '{}' returns type '{}' but type '{}' is needed here", t.name,
                       ctx_.model.type(info.arg_types[0]).name, ctx_.model.type(*type).name));
    }
    ctx_.pred_used[index(*p)] = true;
    (local ? local_functions_ : top_functions_).push_back(std::move(lit));
    return Term::var(v);
  }

  /// `FORALL v... (f(v, ...) ^ ... => lit)` for the function literals from `first` on.
  Formula wrap_local(Formula lit, std::size_t first) {
    if (local_functions_.size() == first) return lit;
    Formula q;
    q.op = Op::Forall;
    q.loc = lit.loc;
    Formula imp;
    imp.op = Op::Implies;
    imp.loc = lit.loc;
    imp.children.push_back(conjunction(local_functions_, first));
    for (std::size_t i = first; i < local_functions_.size(); ++i) {
      q.bound.push_back(local_functions_[i].terms[0].id);
    }
    local_functions_.resize(first);
    imp.children.push_back(std::move(lit));
    q.children.push_back(std::move(imp));
    return q;
  }

 public:
  /// The formula with the top-level function antecedents (`f(v, x) => formula`); `*` paths
  /// move one level down.
  Formula with_functions(Formula f) {
    if (top_functions_.empty()) return f;
    Formula imp;
    imp.op = Op::Implies;
    imp.loc = f.loc;
    imp.children.push_back(conjunction(top_functions_, 0));
    imp.children.push_back(std::move(f));
    for (auto& path : pending_.star_paths) path.insert(path.begin(), 1);
    return imp;
  }

 private:
  static Formula conjunction(const std::vector<Formula>& lits, std::size_t first) {
    if (lits.size() == first + 1) return lits[first];
    Formula a;
    a.op = Op::And;
    a.loc = lits[first].loc;
    a.children.assign(lits.begin() + static_cast<std::ptrdiff_t>(first), lits.end());
    return a;
  }

  Formula convert_atom(const ast::Formula& f) {
    const std::size_t first_local = local_functions_.size();
    Formula out = convert_plain_atom(f);
    if (local_functions_.size() > first_local && f.star) {
      fail(f.loc, "'*' on an atom with a function of a quantified variable is not supported");
    }
    return wrap_local(std::move(out), first_local);
  }

  Formula convert_plain_atom(const ast::Formula& f) {
    ++literals_;
    Formula out;
    out.op = Op::Atom;
    out.loc = f.loc;
    auto p = ctx_.lookup_predicate(f.predicate, f.loc, "");
    if (!p || !ctx_.check_arity(*p, f.args.size(), f.loc, "")) {
      failed_ = true;
      out.op = Op::True;
      return out;
    }
    ctx_.pred_used[index(*p)] = true;
    out.pred = *p;
    const PredicateInfo& info = ctx_.model.predicate(*p);
    if (info.function) {
      fail(f.loc, fmt::format("'{}' is a function, not a predicate; use it as a term, e.g. "
                              "'x = {}(...)'",
                              f.predicate, f.predicate));
      out.op = Op::True;
      return out;
    }
    // A copy: term_of may add predicates (an `[expr]` term's function), which can move `info`.
    const std::vector<TypeId> arg_types = info.arg_types;
    for (std::size_t i = 0; i < f.args.size(); ++i) {
      out.terms.push_back(term_of(f.args[i], arg_types[i]));
    }
    if (f.star) pending_.star_paths.push_back(path_);
    return out;
  }

  BuildContext& ctx_;
  WeightedFormula& wf_;
  PendingFormula& pending_;
  std::vector<VarInfo> info_;
  std::vector<std::vector<std::pair<std::string, std::uint32_t>>> scopes_;
  std::vector<PendingEquality> equalities_;
  std::vector<std::uint32_t> path_;
  std::vector<Formula> top_functions_;    ///< antecedents of the whole formula
  std::vector<Formula> local_functions_;  ///< antecedents of the atom being converted
  std::vector<std::size_t> arithmetic_;
  int function_vars_ = 0;
  int literals_ = 0;  ///< atoms and equalities
  bool failed_ = false;
};

/// The literals of a formula read as a clause (through `v`, `=>`, `!` and `!(a ^ b)`), with
/// their signs.
void clause_literals(const Formula& f, bool positive,
                     std::vector<std::pair<const Formula*, bool>>& out) {
  switch (f.op) {
    case Op::Atom:
      out.emplace_back(&f, positive);
      break;
    case Op::Not:
      clause_literals(f.children[0], !positive, out);
      break;
    case Op::Or:
      if (positive)
        for (const Formula& c : f.children) clause_literals(c, true, out);
      break;
    case Op::And:
      if (!positive)
        for (const Formula& c : f.children) clause_literals(c, false, out);
      break;
    case Op::Implies:
      if (positive) {
        clause_literals(f.children[0], false, out);
        clause_literals(f.children[1], true, out);
      }
      break;
    default:
      break;
  }
}

/// An `[expr]` term's argument types (its variables' types) and its closed-world filters
/// (BuildContext::Arithmetic::Filter): the clause's literals of `*` predicates whose
/// variables are all the expression's.
void finish_arithmetic(BuildContext& ctx, const WeightedFormula& wf, BuildContext::Arithmetic& a) {
  PredicateInfo& info = ctx.model.predicates[index(a.pred)];
  for (std::size_t j = 0; j < a.formula_vars.size(); ++j) {
    info.arg_types[j + 1] = wf.variables[a.formula_vars[j]].type;
  }
  std::vector<std::pair<const Formula*, bool>> literals;
  clause_literals(wf.formula, true, literals);
  for (const auto& [lit, positive] : literals) {
    const PredicateInfo& p = ctx.model.predicate(lit->pred);
    if (!p.closed_world_decl || p.function || p.fuzzy) continue;
    bool numeric = false;
    for (const auto& np : ctx.numeric_predicates) numeric = numeric || np.pred == lit->pred;
    if (numeric) continue;
    BuildContext::Arithmetic::Filter f;
    f.pred = lit->pred;
    f.positive = positive;
    bool usable = true;
    for (const Term& t : lit->terms) {
      if (t.kind == Term::Kind::Constant) {
        f.slot.push_back(-1);
        f.constant.push_back(make_id<ConstId>(t.id));
        continue;
      }
      auto it = std::find(a.formula_vars.begin(), a.formula_vars.end(), t.id);
      if (it == a.formula_vars.end()) {
        usable = false;
        break;
      }
      f.slot.push_back(static_cast<int>(it - a.formula_vars.begin()));
      f.constant.push_back(ConstId{});
    }
    if (usable) a.filters.push_back(std::move(f));
  }
}

}  // namespace

std::optional<PendingFormula> build_formula(BuildContext& ctx, const ast::FormulaDecl& decl,
                                            std::uint32_t source_index) {
  PendingFormula pending;
  WeightedFormula& wf = pending.wf;
  wf.loc = decl.loc;
  wf.source_index = source_index;
  wf.hard = decl.hard;
  wf.fixed = decl.fixed;
  wf.has_weight = decl.has_weight;
  Converter conv(ctx, wf, pending);
  wf.formula = conv.with_functions(conv.convert(decl.formula));
  conv.finish();
  if (!conv.failed()) {
    for (std::size_t k : conv.arithmetic()) finish_arithmetic(ctx, wf, ctx.arithmetic[k]);
  }

  for (const std::string& name : decl.unique_variables) {
    std::optional<std::uint32_t> var;
    for (std::uint32_t v : pending.plus_vars) {
      if (wf.variables[v].name == name) var = v;
    }
    if (!var) {
      ctx.diags().error(decl.loc, fmt::format("'#unique' names '{}', which is not a '+' variable "
                                              "of the formula",
                                              name));
      return std::nullopt;
    }
    pending.unique_vars.push_back(*var);
  }
  bool weight_ok = true;
  if (!decl.weight_variable.empty()) {
    // RockIt/Tuffy `conf: clause`: the weights come from the variable's constants.
    for (std::uint32_t v = 0; v < wf.variables.size(); ++v) {
      if (wf.variables[v].name == decl.weight_variable) pending.weight_var = v;
    }
    if (!pending.weight_var) {
      ctx.diags().error(decl.loc, fmt::format("the weight variable '{}' does not occur in the "
                                              "formula",
                                              decl.weight_variable));
      return std::nullopt;
    }
    if (conv.failed()) return std::nullopt;
    wf.text = print_formula(ctx.model, wf);
    return pending;
  }
  if (decl.has_weight && !decl.hard && uses_domain_size(decl.weight)) {
    pending.deferred_weight = decl.weight;  // needs the final domains
  } else if (decl.has_weight && !decl.hard) {
    auto w = evaluate_weight(decl.weight, ctx.diags());
    weight_ok = w && set_formula_weight(pending, *w, decl.weight.loc, ctx.diags());
  } else if (!decl.has_weight) {
    wf.weight = ctx.options().default_weight;
  }
  if (conv.failed() || !weight_ok) return std::nullopt;
  wf.text = print_formula(ctx.model, wf);
  return pending;
}

bool set_formula_weight(PendingFormula& pending, double w, SourceLoc loc,
                        grammar::Diagnostics& diags) {
  WeightedFormula& wf = pending.wf;
  if (std::isnan(w)) {
    diags.error(loc, "weight is not a number");
    return false;
  }
  if (!std::isinf(w)) {
    wf.weight = w;
    return true;
  }
  // +inf: a hard formula; -inf (log(0)): the formula is hard false, i.e. its negation hard.
  wf.hard = true;
  if (w < 0) {
    Formula neg;
    neg.op = Op::Not;
    neg.loc = wf.formula.loc;
    neg.children.push_back(std::move(wf.formula));
    wf.formula = std::move(neg);
    // A `*` atom is now one level deeper.
    for (auto& path : pending.star_paths) path.insert(path.begin(), 0);
  }
  return true;
}

}  // namespace ksmc::engine::detail
