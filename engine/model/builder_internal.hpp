#pragma once
/// Internal to engine/model: the state shared by the stages of build_model (declarations,
/// formulas, evidence, expansion). Not part of the public API.

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/model/builder.hpp"
#include "engine/model/model.hpp"
#include "engine/model/position_index.hpp"
#include "grammar/ast.hpp"
#include "grammar/diagnostics.hpp"
#include "grammar/numeric_expr.hpp"

namespace ksmc::engine::detail {

namespace ast = grammar::ast;
using grammar::Diagnostic;

/// Per-type bookkeeping next to Model::types.
struct TypeState {
  bool declared_domain = false;               ///< given by `t = {...}` in the .mln
  SourceLoc domain_loc;                       ///< that declaration
  std::unordered_set<std::uint32_t> members;  ///< index(ConstId) of domain members
};

/// A formula after type checking, before `+` and `*` expansion (which need the final domains).
struct PendingFormula {
  WeightedFormula wf;
  std::vector<std::uint32_t> plus_vars;                ///< variable indices marked `+`
  std::vector<std::vector<std::uint32_t>> star_paths;  ///< child-index paths of `*` atoms
  /// RockIt/Tuffy `conf:`: the variable whose constant is each grounding's weight (it is
  /// expanded like a `+` variable, each copy weighted by its constant's value).
  std::optional<std::uint32_t> weight_var;
  /// pracmln `#unique{+?a,+?b}`: `+` variables whose copies take distinct values, each set of
  /// values once (pracmln: itertools.combinations over the domain order).
  std::vector<std::uint32_t> unique_vars;
  /// A weight with `domSize(t)` (ProbCog), evaluated once the domains are final.
  std::optional<ast::Expr> deferred_weight;
};

class BuildContext {
 public:
  BuildContext(grammar::Diagnostics& diags, const BuildOptions& options)
      : diags_(diags), options_(options) {}

  Model model;
  std::vector<TypeState> type_state;  ///< parallel to model.types
  std::vector<bool> pred_used;        ///< parallel to model.predicates

  grammar::Diagnostics& diags() { return diags_; }
  const BuildOptions& options() const { return options_; }

  /// The type called `name`, created (with `loc` as its first use) when new.
  TypeId type_for(const std::string& name, SourceLoc loc);
  /// Adds `c` to the domain of `t`. Returns false (after reporting) when `t` has a declared
  /// domain, extending it is not allowed and `c` is not in it. `declaring` is true for the
  /// members of a domain declaration itself.
  bool add_constant(TypeId t, ConstId c, SourceLoc use, bool declaring = false);
  /// The predicate called `name`, or an error "undeclared predicate" (with a "did you mean"
  /// for a predicate that differs only by case). `what` prefixes the message ("", "evidence for ").
  std::optional<PredId> lookup_predicate(const std::string& name, SourceLoc loc,
                                         const std::string& what);
  /// The built-in function n -> n + delta over the integer constants of `t` (LoMRF `t++` /
  /// `t--`, Alchemy `succ`), created at its first use: the closed-world function predicate
  /// `succ__t(value, arg)` (`pred__t` for delta -1), whose true atoms add_successor_atoms
  /// derives from the final domain.
  PredId successor_predicate(TypeId t, int delta, SourceLoc use);
  struct Successor {
    PredId pred;
    TypeId type;
    int delta;
  };
  std::vector<Successor> successors;

  /// RockIt `[expr]` terms (docs/dialects.md): each occurrence is the built-in function
  /// predicate `arith__n(value, vars...)` (closed world) whose true atoms add_numeric_atoms
  /// computes over the final domains, adding the values to the result type's domain.
  struct Arithmetic {
    PredId pred;
    grammar::numeric::Expression expr;
    std::string text;  ///< `[x + 1]` for messages
    SourceLoc loc;
    TypeId result;
    /// A closed-world (`*`) literal of the clause over the expression's variables: a binding
    /// that makes it true in every database satisfies the clause whatever the value is, so
    /// its value is not needed (RockIt grounds only the clauses its evidence does not
    /// satisfy).
    struct Filter {
      PredId pred;
      bool positive = true;
      std::vector<int> slot;          ///< per argument: index of the expression variable, or -1
      std::vector<ConstId> constant;  ///< per argument, when slot is -1
    };
    std::vector<Filter> filters;
    std::vector<std::uint32_t> formula_vars;  ///< the expression's variables in the formula
  };
  std::vector<Arithmetic> arithmetic;
  /// RockIt `name(x, y) := [expr]`: a closed-world predicate over `int_` whose true atoms
  /// are the tuples of the final domain where the expression holds.
  struct NumericPredicate {
    PredId pred;
    grammar::numeric::Expression expr;
    std::vector<std::uint32_t> slot;  ///< per expression variable: its argument position
    SourceLoc loc;
  };
  std::vector<NumericPredicate> numeric_predicates;

  /// pracmln `#fuzzy` predicates: the truth degree of each atom the evidence gives (a soft
  /// value `0.2 is_a(S, C)`, 1 for a true atom, 0 for a false one), by predicate index; and
  /// the database that gave them (fuzzy evidence in several databases is not supported yet).
  std::unordered_map<std::uint32_t, std::vector<std::pair<std::vector<ConstId>, double>>>
      fuzzy_degrees;
  std::optional<std::size_t> fuzzy_database;  ///< index (in build order) of that database
  SourceLoc fuzzy_first;                      ///< its first fuzzy atom
  std::size_t databases_built = 0;

  /// Reports an arity mismatch with a note at the declaration; returns false when it mismatches.
  bool check_arity(PredId p, std::size_t given, SourceLoc loc, const std::string& what);

 private:
  grammar::Diagnostics& diags_;
  const BuildOptions& options_;
  /// First type each constant was used at, for the constant-types warning.
  std::unordered_map<std::uint32_t, std::pair<TypeId, SourceLoc>> const_first_type_;
  std::unordered_set<std::uint32_t> const_warned_;
};

/// `t = {A, B}` / `t = {1,...,20}` from the .mln or a .db.
void add_domain(BuildContext& ctx, const ast::DomainDecl& decl);
/// `p(t1, t2!)`: new, duplicate (warning) or conflicting (error) declaration.
void add_predicate(BuildContext& ctx, const ast::PredicateDecl& decl);
/// Alchemy `type f(t1, t2)`: the closed-world predicate f(type, t1, t2) with at most one true
/// atom per argument tuple (PredicateInfo::function).
void add_function(BuildContext& ctx, const ast::FunctionDecl& decl);

/// Evaluates a weight expression; nullopt after a located error. `log(0)` is -inf.
/// `domSize(t)` (ProbCog) is the size of t's domain in `domains` (an error without it).
std::optional<double> evaluate_weight(const ast::Expr& e, grammar::Diagnostics& diags,
                                      const Model* domains = nullptr);
/// True when the expression has a `domSize(t)`, so it is evaluated after the evidence.
bool uses_domain_size(const ast::Expr& e);
/// Sets the weight of a built formula: a finite weight as it is, +inf makes it hard, -inf
/// makes its negation hard. False (after a located error) for NaN.
bool set_formula_weight(PendingFormula& pending, double w, SourceLoc loc,
                        grammar::Diagnostics& diags);

/// Type-checks one formula statement (types, constants into domains, weight).
std::optional<PendingFormula> build_formula(BuildContext& ctx, const ast::FormulaDecl& decl,
                                            std::uint32_t source_index);
/// `*` then `+` expansion into the final formulas, appended to `out`; a `+` variable over an
/// empty domain gives no copies and a warning (`empty-expansion`). Then pracmln `#fuzzy`
/// atoms (positive literals of a conjunction) are expanded over their evidence atoms: one copy
/// per binding with a degree above 0, weighted by the formula's weight times the smallest
/// degree of its fuzzy atoms (pracmln's fuzzy conjunction is the minimum), the fuzzy atoms
/// removed.
void expand_formula(BuildContext& ctx, PendingFormula&& pending, std::vector<WeightedFormula>& out);

/// The true atoms of the built-in successor functions (BuildContext::successors) over the
/// final domains, appended to every database (one database is made when there is none):
/// `succ__t(m, n)` for every pair of constants of t named by integers with m = n + delta.
void add_successor_atoms(BuildContext& ctx, std::vector<Database>& databases);

/// RockIt `name(x, y) := [expr]` (ast::PredicateDecl::definition): its predicate over `int_`.
void add_numeric_predicate(BuildContext& ctx, const ast::PredicateDecl& decl);
/// RockIt's numeric extension over the final domains, appended to every database (one is made
/// when there is none): first the `[expr]` values, in rounds until no new constant appears
/// (an error when they keep growing a domain), then the true atoms of the numeric predicates.
/// False after a located error.
bool add_numeric_atoms(BuildContext& ctx, std::vector<Database>& databases);

/// One evidence database, built from the pieces a parser hands over (or from one whole
/// ast::Database): add() each piece in order, then finish(). A piece's domain declarations are
/// added before its atoms.
class DatabaseBuilder {
 public:
  /// `expected_atoms`: a hint for reserving (0: none).
  DatabaseBuilder(BuildContext& ctx, SourceLoc loc, std::size_t expected_atoms);
  void add(const ast::Database& piece);
  /// The database; nullopt when it had errors.
  std::optional<Database> finish();

 private:
  /// Index of an atom of out_ with a's predicate and arguments, or kNoAtom.
  [[nodiscard]] std::uint32_t find(const EvidenceAtom& a) const;
  /// Records out_.atoms[i] in the index (after find() found none like it).
  void remember(std::uint32_t i);
  static constexpr std::uint32_t kNoAtom = PositionIndex::kNone;

  BuildContext* ctx_;
  Database out_;
  bool ok_ = true;
  /// Per predicate: seen with anything other than a hard false atom?
  std::vector<bool> only_false_, seen_;
  /// out_.atoms by (predicate, arguments), for contradictions: 4 bytes a slot instead of a
  /// hash-map node holding a copy of every atom's arguments (about 100 bytes an atom; issue 18).
  PositionIndex slots_;
};

/// One whole evidence database; nullopt when it had errors.
std::optional<Database> build_database(BuildContext& ctx, const ast::Database& db);

/// The declared predicate whose name is nearest to `name` (same letters in another case, or
/// an edit distance of 1, 2 from six letters on), for "did you mean".
std::optional<PredId> closest_predicate(const Model& model, const std::string& name);

/// "P(A,B)" for messages.
std::string atom_text(const std::string& pred, const std::vector<std::string>& args);
/// "P(person, course!)" for messages.
std::string signature_text(const Model& model, const PredicateInfo& p);

}  // namespace ksmc::engine::detail
