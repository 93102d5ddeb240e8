#pragma once
/// The syntax tree of `.mln` and `.db` files, independent of Spirit: plain value types with source
/// locations, comparable with ==, so that parse -> print -> re-parse can be checked.
/// The parser (grammar/mln_parser.hpp, grammar/db_parser.hpp) produces these; only the model
/// builder in engine/ reads them.

#include <string>
#include <vector>

#include "grammar/source.hpp"

namespace ksmc::grammar::ast {

/// A term in an atom: a variable (lower-case start), a constant (upper-case, digit or "quoted"),
/// or a function application `motherOf(x)` (Alchemy functions; parsed, rejected by the model).
struct Term {
  enum class Kind { Variable, Constant, Function };
  Kind kind = Kind::Variable;
  std::string name;           ///< variable/constant name; for quoted constants without the quotes
  bool quoted = false;        ///< constant written as "..."
  bool plus = false;          ///< Alchemy `+x`: one weight per constant of x
  bool exist_unique = false;  ///< pracmln `?x` variable marker (PRACGrammar), kept for diagnostics
  std::vector<Term> args;     ///< Function arguments
  /// RockIt `[x + 1]` (an arithmetic term, kind Function, name "[]"): the text between the
  /// brackets, read by engine/model (grammar/numeric_expr.hpp).
  std::string expression;
  SourceLoc loc;  ///< ignored by == (as for Formula), so parse -> print -> re-parse compares
  friend bool operator==(const Term& a, const Term& b) {
    return a.kind == b.kind && a.name == b.name && a.quoted == b.quoted && a.plus == b.plus &&
           a.exist_unique == b.exist_unique && a.args == b.args && a.expression == b.expression;
  }
};

/// A formula node. N-ary And/Or hold >= 2 children in source order; Implies/Iff exactly 2
/// (left, right); Not 1; Exists/Forall 1 child plus `variables`.
struct Formula {
  enum class Kind { Atom, Equal, NotEqual, Not, And, Or, Implies, Iff, Exists, Forall };
  Kind kind = Kind::Atom;
  // Atom
  std::string predicate;
  std::vector<Term> args;  ///< Atom arguments; Equal/NotEqual: exactly 2 (lhs, rhs)
  bool star = false;       ///< Alchemy `*P(x)`: all sign combinations of starred atoms
  // Connectives
  std::vector<Formula> children;
  // Quantifiers
  std::vector<Term> variables;
  /// True when this node was written inside its own parentheses (used for the warning about
  /// mixing ^ and v without parentheses; ignored by ==).
  bool parenthesized = false;
  SourceLoc loc;  ///< first token of the node (ignored by ==)

  friend bool operator==(const Formula& a, const Formula& b) {
    return a.kind == b.kind && a.predicate == b.predicate && a.args == b.args && a.star == b.star &&
           a.children == b.children && a.variables == b.variables;
  }
};

/// A weight expression: number, unary minus, + - * /, calls `log(x)`, `exp(x)`, `logx(x)`
/// (pracmln: log, with logx(0) = -inf hard-false handled by the model).
struct Expr {
  enum class Kind { Number, Neg, Add, Sub, Mul, Div, Call };
  Kind kind = Kind::Number;
  double value = 0;        ///< Number
  std::string function;    ///< Call
  std::vector<Expr> args;  ///< operands / call arguments
  /// Call "domSize" (ProbCog): the type whose domain size is the value; args empty.
  std::string type_name;
  SourceLoc loc;
  friend bool operator==(const Expr& a, const Expr& b) {
    return a.kind == b.kind && a.value == b.value && a.function == b.function && a.args == b.args &&
           a.type_name == b.type_name;
  }
};

/// `person = {Anna, Bob}` or `t = {1,...,20}` (in .mln or ProbCog .db).
struct DomainDecl {
  std::string type;
  std::vector<Term> constants;  ///< explicit constants (empty for a pure range)
  bool is_range = false;
  long long range_begin = 0, range_end = 0;  ///< inclusive integer range
  SourceLoc loc;
  friend bool operator==(const DomainDecl& a, const DomainDecl& b) {
    return a.type == b.type && a.constants == b.constants && a.is_range == b.is_range &&
           a.range_begin == b.range_begin && a.range_end == b.range_end;
  }
};

/// Argument of a predicate declaration: a type name with an optional marker.
struct ArgDecl {
  enum class Marker { None, ExactlyOne /* '!' */, AtMostOne /* pracmln '?' */ };
  std::string type;
  Marker marker = Marker::None;
  SourceLoc loc;
  friend bool operator==(const ArgDecl& a, const ArgDecl& b) {
    return a.type == b.type && a.marker == b.marker;
  }
};

/// `smokes(person)`, `outcome(throw, face!)`; Tuffy `*pred(type, ...)` sets closed_world.
struct PredicateDecl {
  std::string name;
  std::vector<ArgDecl> args;
  bool closed_world = false;  ///< Tuffy `*` prefix
  /// pracmln `#fuzzy` before the declaration: atoms have truth degrees in [0, 1] (evidence).
  bool fuzzy = false;
  /// RockIt `sum(x, y, z) := [x + y == z]` (a numeric predicate): the expression without the
  /// brackets; `args` hold the variable names (as types). Empty for other predicates.
  std::string definition;
  SourceLoc definition_loc;  ///< the expression's first character
  SourceLoc loc;
  friend bool operator==(const PredicateDecl& a, const PredicateDecl& b) {
    return a.name == b.name && a.args == b.args && a.closed_world == b.closed_world &&
           a.fuzzy == b.fuzzy && a.definition == b.definition;
  }
};

/// Alchemy function declaration `person motherOf(person)`.
struct FunctionDecl {
  std::string return_type;
  std::string name;
  std::vector<std::string> arg_types;
  SourceLoc loc;
  friend bool operator==(const FunctionDecl& a, const FunctionDecl& b) {
    return a.return_type == b.return_type && a.name == b.name && a.arg_types == b.arg_types;
  }
};

/// `[weight] formula [.]`. Without a weight and without `.`, has_weight is false.
struct FormulaDecl {
  bool has_weight = false;
  Expr weight;
  std::string weight_text;  ///< the weight as written (for messages and printing)
  bool hard = false;        ///< ends with '.'
  bool fixed = false;       ///< Tuffy `@w` (weight fixed during learning)
  /// RockIt/Tuffy `conf: clause`: the weight of each grounding is the value of this variable
  /// (a numeric constant); empty otherwise.
  std::string weight_variable;
  /// LoMRF definite clause `head :- body`, stored as `body => head` (children 0 and 1); the
  /// parser adds LoMRF's predicate completion after the file. Ignored by ==.
  bool definite = false;
  /// pracmln `#unique{+?a,+?b}` before the formula: `+` variables expanded to distinct values,
  /// each set once.
  std::vector<std::string> unique_variables;
  /// ProbCog/pracmln `P(F) = p`: not a formula of the model but a constraint on the formula F
  /// of the model (the one written the same): its weight is fitted so that P(F) = p
  /// (has_weight and hard are false).
  bool probability_constraint = false;
  double probability = 0;
  Formula formula;
  SourceLoc loc;
  friend bool operator==(const FormulaDecl& a, const FormulaDecl& b) {
    return a.has_weight == b.has_weight && a.weight == b.weight && a.hard == b.hard &&
           a.fixed == b.fixed && a.weight_variable == b.weight_variable &&
           a.unique_variables == b.unique_variables &&
           a.probability_constraint == b.probability_constraint && a.probability == b.probability &&
           a.formula == b.formula;
  }
};

/// A statement of a `.mln` file. Includes are resolved by the parser: statements of an included
/// file appear in place (with their own file ids in loc).
struct Statement {
  enum class Kind { Domain, Predicate, Function, Formula };
  Kind kind = Kind::Formula;
  DomainDecl domain;
  PredicateDecl predicate;
  FunctionDecl function;
  FormulaDecl formula;
  friend bool operator==(const Statement& a, const Statement& b) {
    if (a.kind != b.kind) return false;
    switch (a.kind) {
      case Kind::Domain:
        return a.domain == b.domain;
      case Kind::Predicate:
        return a.predicate == b.predicate;
      case Kind::Function:
        return a.function == b.function;
      case Kind::Formula:
        return a.formula == b.formula;
    }
    return false;
  }
};

struct MlnFile {
  std::vector<Statement> statements;
  friend bool operator==(const MlnFile&, const MlnFile&) = default;
};

/// One line of evidence: `p(A,B)`, `!p(A,B)`, `?p(A,B)`, `0.7 p(A)`, or a function mapping
/// `C = f(A)` (function set).
struct EvidenceAtom {
  enum class Truth { True, False, Unknown };
  std::string predicate;
  std::vector<Term> args;
  Truth truth = Truth::True;
  bool soft = false;
  double probability = 1.0;  ///< soft evidence probability
  bool is_function = false;  ///< `value = function(args)`
  Term function_value;       ///< the left side of a function mapping
  SourceLoc loc;
  friend bool operator==(const EvidenceAtom& a, const EvidenceAtom& b) {
    return a.predicate == b.predicate && a.args == b.args && a.truth == b.truth &&
           a.soft == b.soft && a.probability == b.probability && a.is_function == b.is_function &&
           a.function_value == b.function_value;
  }
};

/// One database; a `.db` file holds one or more separated by `---`.
struct Database {
  std::vector<DomainDecl> domains;
  std::vector<EvidenceAtom> atoms;
  SourceLoc loc;
  friend bool operator==(const Database& a, const Database& b) {
    return a.domains == b.domains && a.atoms == b.atoms;
  }
};

struct DbFile {
  std::vector<Database> databases;
  friend bool operator==(const DbFile&, const DbFile&) = default;
};

/// A query item: a predicate name alone (`smokes`) or an atom with constants and/or variables
/// (`friends(Anna,x)`). From `-q` or a query file.
struct QueryItem {
  std::string predicate;
  bool has_args = false;
  std::vector<Term> args;
  SourceLoc loc;
  friend bool operator==(const QueryItem& a, const QueryItem& b) {
    return a.predicate == b.predicate && a.has_args == b.has_args && a.args == b.args;
  }
};

}  // namespace ksmc::grammar::ast
