#pragma once
/// Internal to the grounder: grounds one binding of a prepared formula against the atom table
/// (evidence simplification, existential expansion, ground CNF) and adds the result to the
/// network. Atoms first seen in a grounding are "pending" until the feature is committed, so a
/// grounding that turns out true or false by evidence leaves no atom behind.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/ground/atom_table.hpp"
#include "engine/ground/ground_network.hpp"
#include "engine/ground/prepared_formula.hpp"
#include "engine/model/builder.hpp"

namespace ksmc::engine::detail {

/// Which atoms are query atoms (reported): those matching a query pattern.
class QueryMatcher {
 public:
  QueryMatcher(const Model& model, const std::vector<QueryPattern>& patterns);
  [[nodiscard]] bool is_query_pred(PredId p) const { return !by_pred_[index(p)].empty(); }
  [[nodiscard]] bool matches(PredId p, std::span<const ConstId> args) const;
  [[nodiscard]] const std::vector<QueryPattern>& patterns() const { return *patterns_; }

 private:
  const std::vector<QueryPattern>* patterns_;
  std::vector<std::vector<std::uint32_t>> by_pred_;  ///< pattern indices per predicate
};

/// Thrown when one grounding has more CNF clauses than allowed.
class ClauseBoundError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A literal during grounding: `ref` is a created atom's state (AtomId + kStateAtomBase) or a
/// pending marker (kStatePending | pending index).
struct PLit {
  std::uint32_t ref = 0;
  bool neg = false;
};

class NetworkBuilder {
 public:
  NetworkBuilder(AtomTable& table, GroundNetwork& net, const QueryMatcher& query,
                 std::uint64_t max_clauses_per_grounding);

  /// The variables (with types) of the formula being grounded; needed to expand quantifiers.
  void set_variables(const std::vector<Variable>* vars) { vars_ = vars; }

  /// Returns the network atom p(key), creating it (query flag from the patterns) if needed.
  /// The atom's state must not be true or false.
  AtomId create(PredId p, std::uint64_t key);

  /// Truth of p(terms) under the binding; for an unknown atom, `ref` is set.
  Value atom_value(PredId p, const std::vector<Term>& terms, const Binding& b, std::uint32_t& ref);
  /// Key of p(terms) under a binding in which every term is bound.
  [[nodiscard]] std::uint64_t key_of(PredId p, const std::vector<Term>& terms,
                                     const Binding& b) const {
    return table_->atoms().key(p, terms, b);
  }

  enum class Status { True, False, Residual };
  /// Grounds the conjunction of `clauses` under b into the buffer (after discarding any
  /// previous buffer content). Throws ClauseBoundError.
  Status ground_clauses(const std::vector<FoClause>& clauses, Binding& b);
  /// Same for a whole formula tree (or its negation), for formulas without a CNF.
  Status ground_tree(const Formula& f, bool negate, Binding& b);

  /// After Residual: creates the pending atoms and adds the buffered clauses as one feature.
  std::uint32_t commit(double weight, bool hard, bool negated, std::uint32_t source);
  /// Drops the buffer and forgets the pending atoms.
  void discard();
  [[nodiscard]] std::size_t buffered_clauses() const { return ends_.size(); }

 private:
  struct GTree;
  GTree eval(const Formula& f, bool negate, Binding& b);
  void expand_quantifier(const Formula& f, bool negate, Binding& b, std::size_t var_pos,
                         bool disjunction, std::vector<GTree>& parts, bool& decided);
  void cnf(const GTree& t, std::vector<std::vector<PLit>>& out) const;
  /// Normalizes buffer literals [begin, end): sorts, removes duplicates; false if tautology.
  bool close_clause(std::size_t begin);
  Status ground_clause_tree(const FoClause& clause, Binding& b);
  Status add_tree(const GTree& t);

  AtomTable* table_;
  GroundNetwork* net_;
  const QueryMatcher* query_;
  std::uint64_t max_clauses_;
  const std::vector<Variable>* vars_ = nullptr;
  struct Pending {
    PredId pred;
    std::uint64_t key;
    std::uint32_t prev;
  };
  std::vector<Pending> pending_;
  std::vector<PLit> lits_;
  std::vector<std::uint32_t> ends_;
  std::vector<Literal> out_lits_;
  std::vector<ConstId> args_;
};

}  // namespace ksmc::engine::detail
