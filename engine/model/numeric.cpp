// RockIt's numeric extension (docs/dialects.md, RockIt): numeric predicates `p(x, y) := [expr]`
// and arithmetic terms `q([x + 1])`, materialised as closed-world evidence over the final
// domains.
#include <cmath>
#include <set>
#include <string>
#include <unordered_map>

#include "engine/model/builder_internal.hpp"
#include "fmt/format.h"

namespace ksmc::engine::detail {

namespace {

namespace numeric = grammar::numeric;

/// At most this many new constants from one `[expr]` term, tuples visited in all, and
/// evaluations of one numeric predicate: beyond, the model is refused (not supported yet).
constexpr std::size_t kMaxNewConstants = 1000;
constexpr std::size_t kMaxVisits = 20'000'000;
constexpr double kMaxEvaluations = 5e6;

/// Evidence truth of ground atoms, per database.
class TruthIndex {
 public:
  explicit TruthIndex(const std::vector<Database>& dbs) {
    for (const Database& db : dbs) {
      auto& m = per_db_.emplace_back();
      for (const EvidenceAtom& a : db.atoms) m[key(a.pred, a.args)] = a.truth;
    }
    if (per_db_.empty()) per_db_.emplace_back();  // no evidence: every closed atom is false
  }
  [[nodiscard]] std::size_t databases() const { return per_db_.size(); }
  /// True when the literal is certainly satisfied in database `db` (a closed-world atom).
  [[nodiscard]] bool satisfied(std::size_t db, PredId p, const std::vector<ConstId>& args,
                               bool positive) const {
    auto it = per_db_[db].find(key(p, args));
    if (it == per_db_[db].end()) return !positive;  // closed world: false
    if (it->second == EvidenceAtom::Truth::Unknown) return false;
    return (it->second == EvidenceAtom::Truth::True) == positive;
  }

 private:
  static std::string key(PredId p, std::span<const ConstId> args) {
    std::string k = std::to_string(index(p));
    for (ConstId c : args) k += ',' + std::to_string(index(c));
    return k;
  }
  std::vector<std::unordered_map<std::string, EvidenceAtom::Truth>> per_db_;
};

/// Numbers of constants, by constant index (nullopt: not a number).
class Numbers {
 public:
  explicit Numbers(const ConstantTable& table) : table_(table) {}
  std::optional<double> of(ConstId c) {
    auto it = cache_.find(index(c));
    if (it != cache_.end()) return it->second;
    auto v = numeric::number_of(table_.name(c));
    cache_.emplace(index(c), v);
    return v;
  }

 private:
  const ConstantTable& table_;
  std::unordered_map<std::uint32_t, std::optional<double>> cache_;
};

/// Steps `pos` through the product of the sizes (last position fastest); false at the end.
bool next_tuple(std::vector<std::size_t>& pos, const std::vector<std::size_t>& sizes) {
  for (std::size_t i = pos.size(); i-- > 0;) {
    if (++pos[i] < sizes[i]) return true;
    pos[i] = 0;
  }
  return false;
}

void not_a_number(BuildContext& ctx, SourceLoc loc, const std::string& what, ConstId c, TypeId t) {
  ctx.diags().error(loc, fmt::format("{} computes with numbers, but the constant '{}' of type "
                                     "'{}' is not a number",
                                     what, ctx.model.constants.name(c), ctx.model.type(t).name));
}

/// The `[expr]` values, in rounds until no new constant appears; their function atoms go to
/// `atoms`.
bool arithmetic_atoms(BuildContext& ctx, const TruthIndex& truth, Numbers& numbers,
                      std::vector<EvidenceAtom>& atoms) {
  std::vector<std::set<std::vector<std::uint32_t>>> done(ctx.arithmetic.size());
  std::vector<std::size_t> added(ctx.arithmetic.size(), 0);
  std::size_t visits = 0;
  for (int round = 1;; ++round) {
    bool grew = false;
    for (std::size_t k = 0; k < ctx.arithmetic.size(); ++k) {
      const BuildContext::Arithmetic& a = ctx.arithmetic[k];
      const PredicateInfo& info = ctx.model.predicate(a.pred);
      const std::size_t n = info.arity() - 1;
      std::vector<std::vector<ConstId>> domains;  // the domains at the start of the round
      std::vector<std::size_t> sizes;
      bool empty = n == 0;
      for (std::size_t j = 0; j < n; ++j) {
        domains.push_back(ctx.model.type(info.arg_types[j + 1]).domain);
        sizes.push_back(domains.back().size());
        empty = empty || sizes.back() == 0;
      }
      if (empty) continue;
      std::vector<std::size_t> pos(n, 0);
      std::vector<ConstId> args(n);
      std::vector<double> values(n);
      std::vector<std::uint32_t> tuple(n);
      std::vector<ConstId> filter_args;
      do {
        if (++visits > kMaxVisits) {
          ctx.diags().error(a.loc, fmt::format("'{}' would be computed for more than {} argument "
                                               "tuples; not supported yet",
                                               a.text, kMaxVisits));
          return false;
        }
        for (std::size_t j = 0; j < n; ++j) {
          args[j] = domains[j][pos[j]];
          tuple[j] = index(args[j]);
        }
        if (!done[k].insert(tuple).second) continue;
        // Not needed where a closed-world literal satisfies the clause in every database.
        bool needed = false;
        for (std::size_t db = 0; db < truth.databases() && !needed; ++db) {
          bool satisfied = false;
          for (const auto& f : a.filters) {
            filter_args.clear();
            for (std::size_t i = 0; i < f.slot.size(); ++i) {
              filter_args.push_back(f.slot[i] < 0 ? f.constant[i]
                                                  : args[static_cast<std::size_t>(f.slot[i])]);
            }
            if (truth.satisfied(db, f.pred, filter_args, f.positive)) {
              satisfied = true;
              break;
            }
          }
          needed = !satisfied;
        }
        if (!needed) continue;
        for (std::size_t j = 0; j < n; ++j) {
          auto v = numbers.of(args[j]);
          if (!v) {
            not_a_number(ctx, a.loc, "'" + a.text + "'", args[j], info.arg_types[j + 1]);
            return false;
          }
          values[j] = *v;
        }
        auto v = numeric::evaluate(a.expr, values);
        if (!v) continue;  // no value (x / 0): no mapping, the grounding is dropped
        const ConstId c = ctx.model.constants.intern(numeric::java_double_string(*v));
        const bool fresh = ctx.type_state[index(a.result)].members.count(index(c)) == 0;
        if (!ctx.add_constant(a.result, c, a.loc)) return false;
        if (fresh) {
          grew = true;
          if (++added[k] > kMaxNewConstants) {
            ctx.diags().error(
                a.loc,
                fmt::format("the values of '{}' keep adding constants to the domain of '{}' "
                            "({} after {} rounds); a domain without end is not supported yet "
                            "(RockIt grounds only as far as its MAP state needs). A closed-world "
                            "'*' predicate in the clause limits the values to its evidence",
                            a.text, ctx.model.type(a.result).name, kMaxNewConstants, round));
            return false;
          }
        }
        EvidenceAtom atom;
        atom.pred = a.pred;
        atom.args.push_back(c);
        atom.args.insert(atom.args.end(), args.begin(), args.end());
        atom.truth = EvidenceAtom::Truth::True;
        atom.loc = a.loc;
        atoms.push_back(std::move(atom));
      } while (next_tuple(pos, sizes));
    }
    if (!grew) return true;
  }
}

/// The true atoms of the numeric predicates over the final domain of `int_`.
bool numeric_predicate_atoms(BuildContext& ctx, Numbers& numbers,
                             std::vector<EvidenceAtom>& atoms) {
  for (const BuildContext::NumericPredicate& np : ctx.numeric_predicates) {
    const PredicateInfo& info = ctx.model.predicate(np.pred);
    const std::size_t n = info.arity();
    const TypeId t = info.arg_types[0];
    const std::vector<ConstId>& domain = ctx.model.type(t).domain;
    if (domain.empty()) continue;
    const double evaluations = std::pow(static_cast<double>(domain.size()), static_cast<double>(n));
    if (evaluations > kMaxEvaluations) {
      ctx.diags().error(np.loc, fmt::format("numeric predicate '{}' over the {} constants of "
                                            "'{}' needs {:.3g} evaluations; more than {:.0f} is "
                                            "not supported yet",
                                            info.name, domain.size(), ctx.model.type(t).name,
                                            evaluations, kMaxEvaluations));
      return false;
    }
    std::vector<double> value_of(domain.size());
    for (std::size_t i = 0; i < domain.size(); ++i) {
      auto v = numbers.of(domain[i]);
      if (!v) {
        not_a_number(ctx, np.loc, "numeric predicate '" + info.name + "'", domain[i], t);
        return false;
      }
      value_of[i] = *v;
    }
    std::vector<std::size_t> pos(n, 0);
    const std::vector<std::size_t> sizes(n, domain.size());
    std::vector<double> values(np.expr.variables.size());
    do {
      for (std::size_t j = 0; j < values.size(); ++j) values[j] = value_of[pos[np.slot[j]]];
      // RockIt: true where the expression evaluates to 1; where it has no value (x / 0), false.
      auto v = numeric::evaluate(np.expr, values);
      if (!v || *v != 1.0) continue;
      EvidenceAtom atom;
      atom.pred = np.pred;
      for (std::size_t j = 0; j < n; ++j) atom.args.push_back(domain[pos[j]]);
      atom.truth = EvidenceAtom::Truth::True;
      atom.loc = np.loc;
      atoms.push_back(std::move(atom));
    } while (next_tuple(pos, sizes));
  }
  return true;
}

}  // namespace

void add_numeric_predicate(BuildContext& ctx, const ast::PredicateDecl& decl) {
  numeric::ParseError error;
  auto expr = numeric::parse(decl.definition, error);
  if (!expr) {  // the parser checked it; a hand-built AST may not be
    ctx.diags().error(decl.definition_loc, error.message);
    return;
  }
  if (auto existing = ctx.model.find_predicate(decl.name)) {
    Diagnostic& d = ctx.diags().error(
        decl.loc, fmt::format("numeric predicate '{}' is already declared", decl.name));
    d.notes.push_back({ctx.model.predicate(*existing).decl, "declared here"});
    return;
  }
  BuildContext::NumericPredicate np;
  for (const std::string& v : expr->variables) {
    std::optional<std::uint32_t> slot;
    for (std::size_t i = 0; i < decl.args.size(); ++i) {
      if (decl.args[i].type == v) slot = static_cast<std::uint32_t>(i);
    }
    if (!slot) {
      ctx.diags().error(
          decl.definition_loc,
          fmt::format("'{}' in the expression is not an argument of '{}'", v, decl.name));
      return;
    }
    np.slot.push_back(*slot);
  }
  PredicateInfo info;
  info.name = decl.name;
  // RockIt: a numeric predicate is observed (its truth comes from the expression), and its
  // arguments are of the type `int_`.
  info.closed_world_decl = true;
  info.computed = true;
  info.decl = decl.loc;
  const TypeId t = ctx.type_for("int_", decl.loc);
  info.arg_types.assign(decl.args.size(), t);
  info.arg_constraints.assign(decl.args.size(), ArgConstraint::None);
  np.pred = make_id<PredId>(ctx.model.predicates.size());
  np.expr = std::move(*expr);
  np.loc = decl.loc;
  ctx.model.predicates.push_back(std::move(info));
  ctx.model.predicate_index.emplace(decl.name, np.pred);
  ctx.pred_used.push_back(false);
  ctx.numeric_predicates.push_back(std::move(np));
}

bool add_numeric_atoms(BuildContext& ctx, std::vector<Database>& databases) {
  if (ctx.arithmetic.empty() && ctx.numeric_predicates.empty()) return true;
  for (const Database& db : databases) {
    for (const EvidenceAtom& a : db.atoms) {
      for (const BuildContext::NumericPredicate& np : ctx.numeric_predicates) {
        if (np.pred != a.pred) continue;
        Diagnostic& d = ctx.diags().error(
            a.loc, fmt::format("'{}' is a numeric predicate (its expression gives its atoms); it "
                               "takes no evidence",
                               ctx.model.predicate(np.pred).name));
        d.notes.push_back({np.loc, "defined here"});
        return false;
      }
    }
  }
  const TruthIndex truth(databases);
  Numbers numbers(ctx.model.constants);
  std::vector<EvidenceAtom> atoms;
  if (!arithmetic_atoms(ctx, truth, numbers, atoms)) return false;
  if (!numeric_predicate_atoms(ctx, numbers, atoms)) return false;
  if (databases.empty()) databases.emplace_back();
  for (Database& db : databases) db.atoms.insert(db.atoms.end(), atoms.begin(), atoms.end());
  return true;
}

}  // namespace ksmc::engine::detail
