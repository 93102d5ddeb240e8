#pragma once
/// The typed model: types with their domains, predicates, and first-order formulas with weights,
/// built from the AST by engine/model/builder.hpp. Owns its data (no pointers into the AST);
/// locations are grammar::SourceLoc so diagnostics can point at the source.

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <boost/container/small_vector.hpp>

#include "engine/ids.hpp"
#include "grammar/source.hpp"

namespace ksmc::engine {

using grammar::SourceLoc;

/// Interned constant names. A constant may belong to several types' domains.
class ConstantTable {
 public:
  ConstId intern(std::string_view name);
  [[nodiscard]] std::optional<ConstId> find(std::string_view name) const;
  [[nodiscard]] const std::string& name(ConstId id) const { return names_[index(id)]; }
  [[nodiscard]] std::size_t size() const { return names_.size(); }

 private:
  std::vector<std::string> names_;
  std::unordered_map<std::string, ConstId> ids_;
};

struct TypeInfo {
  std::string name;
  std::vector<ConstId> domain;  ///< in order of first appearance; no duplicates
  SourceLoc decl;               ///< where declared or first used
};

/// Argument markers: `!` exactly one true atom per block of the other arguments;
/// pracmln `?` at most one.
enum class ArgConstraint : std::uint8_t { None, ExactlyOne, AtMostOne };

struct PredicateInfo {
  std::string name;
  std::vector<TypeId> arg_types;
  std::vector<ArgConstraint> arg_constraints;  ///< same length as arg_types
  bool closed_world_decl = false;              ///< Tuffy `*pred(...)`
  /// Tuffy/RockIt dialect: declared without `*`, so open-world even when it has evidence.
  bool open_world_decl = false;
  /// An Alchemy function `type f(types)`, kept as the closed-world predicate
  /// f(value, args...) whose true atoms are the `.db` mappings `value = f(args)`; a formula's
  /// function term f(x) is a fresh variable v with the antecedent f(v, x) (see builder.hpp).
  bool function = false;
  /// pracmln `#fuzzy`: the atoms have truth degrees in [0, 1], given by the evidence; formulas
  /// with such atoms are expanded over them (see builder.hpp, docs/dialects.md).
  bool fuzzy = false;
  /// RockIt numeric predicate `p(x, y) := [expr]`: its atoms are computed from the expression
  /// (closed-world evidence); it cannot be a query predicate.
  bool computed = false;
  SourceLoc decl;
  [[nodiscard]] std::size_t arity() const { return arg_types.size(); }
  [[nodiscard]] bool has_mutex() const {
    for (auto c : arg_constraints)
      if (c != ArgConstraint::None) return true;
    return false;
  }
};

/// A term inside a model formula: a variable (index into WeightedFormula::variables) or a constant.
struct Term {
  enum class Kind : std::uint8_t { Variable, Constant };
  Kind kind = Kind::Variable;
  std::uint32_t id = 0;  ///< variable index, or index(ConstId)
  friend bool operator==(const Term&, const Term&) = default;
  static Term var(std::uint32_t v) { return {Kind::Variable, v}; }
  static Term constant(ConstId c) { return {Kind::Constant, index(c)}; }
};

/// A formula tree over typed atoms. And/Or are n-ary (>= 2 children), Implies/Iff binary,
/// Not unary, Exists/Forall have one child and bind `bound` variables. True/False are constants
/// (e.g. from simplification or an empty disjunction).
struct Formula {
  enum class Op : std::uint8_t {
    Atom,
    Equal,
    Not,
    And,
    Or,
    Implies,
    Iff,
    Exists,
    Forall,
    True,
    False
  };
  Op op = Op::True;
  PredId pred{};            ///< Atom
  std::vector<Term> terms;  ///< Atom arguments; Equal: exactly 2
  std::vector<Formula> children;
  std::vector<std::uint32_t> bound;  ///< Exists/Forall: variable indices
  SourceLoc loc;
  friend bool operator==(const Formula& a, const Formula& b) {
    return a.op == b.op && a.pred == b.pred && a.terms == b.terms && a.children == b.children &&
           a.bound == b.bound;
  }
};

struct Variable {
  std::string name;
  TypeId type{};
};

/// One weighted (or hard) formula after `+` and `*` expansion. Free variables are universally
/// quantified: those in `variables` not bound by a quantifier.
struct WeightedFormula {
  Formula formula;
  std::vector<Variable> variables;  ///< all variables, free and bound
  double weight = 0.0;              ///< log-linear weight; ignored when hard
  bool hard = false;
  bool fixed = false;              ///< weight not learned (Tuffy @w, or a fixed-weight option)
  bool has_weight = true;          ///< false when the source gave no weight (learnable, default 0)
  SourceLoc loc;                   ///< the formula statement
  std::uint32_t source_index = 0;  ///< index of the source statement (same for `+`/`*` copies)
  std::string expansion;           ///< e.g. "+p=Anna" or "*signs=+-", empty if not expanded
  std::string text;                ///< the formula as written (normalized spacing), for messages
};

/// ProbCog/pracmln `P(F) = p` (docs/dialects.md): the weight of formulas[formula] is to be
/// fitted so that the prior probability (no evidence) of F, grounded at the first constant of
/// each variable's type, is p (engine/learn/probability_fit.hpp does it).
struct ProbabilityConstraint {
  std::uint32_t formula = 0;  ///< index into Model::formulas
  double probability = 0;
  SourceLoc loc;  ///< the `P(...)` statement
};

struct Model {
  ConstantTable constants;
  std::vector<TypeInfo> types;
  std::vector<PredicateInfo> predicates;
  std::vector<WeightedFormula> formulas;
  std::vector<ProbabilityConstraint> probability_constraints;

  [[nodiscard]] std::optional<PredId> find_predicate(std::string_view name) const;
  [[nodiscard]] std::optional<TypeId> find_type(std::string_view name) const;
  [[nodiscard]] const PredicateInfo& predicate(PredId p) const { return predicates[index(p)]; }
  [[nodiscard]] const TypeInfo& type(TypeId t) const { return types[index(t)]; }

  std::unordered_map<std::string, PredId> predicate_index;  ///< maintained by the builder
  std::unordered_map<std::string, TypeId> type_index;
};

/// One evidence literal over constants.
/// The constants of an evidence atom: up to two in place, more on the heap. A .db of 330,000
/// atoms of arity 2 spent 10.5 MB on allocations of 8 bytes (issue 18). A contiguous range
/// (converts to a span, which Boost's small_vector alone does not).
class AtomArgs : public boost::container::small_vector<ConstId, 2> {
 public:
  using small_vector::small_vector;
  AtomArgs() = default;
  AtomArgs(const std::vector<ConstId>& v)  // NOLINT(google-explicit-constructor): as a vector
      : small_vector(v.begin(), v.end()) {}
  operator std::span<const ConstId>() const {  // NOLINT(google-explicit-constructor)
    return {data(), size()};
  }
  [[nodiscard]] std::vector<ConstId> to_vector() const { return {begin(), end()}; }
  friend bool operator==(const AtomArgs& a, const AtomArgs& b) { return std::ranges::equal(a, b); }
};

struct EvidenceAtom {
  enum class Truth : std::uint8_t { True, False, Unknown };
  PredId pred{};
  Truth truth = Truth::True;  // beside pred: 72 bytes an atom, not 80
  AtomArgs args;
  std::optional<double> soft_probability;  ///< ProbCog soft evidence `0.7 p(A)`; truth Unknown
  SourceLoc loc;
};

/// One database (world). Predicates listed in `declared_closed` are closed-world even with no
/// true atom (a `.db` that mentions them only with `!` atoms, or a scene's evidence).
struct Database {
  std::vector<EvidenceAtom> atoms;
  std::vector<PredId> declared_closed;
  SourceLoc loc;
};

}  // namespace ksmc::engine
