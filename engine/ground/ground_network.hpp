#pragma once
/// The ground network every solver reads: unknown atoms by dense AtomId, ground features (one per
/// ground formula, or per clause with --weight-split clauses) in clausal form, mutex blocks and
/// connected components. Self-contained: no pointers into the Model or AST; each feature keeps the
/// index of its source formula.
///
/// Sign normalization: a formula F with weight w < 0 is stored as the feature !F with weight -w
/// (P is unchanged up to the constant exp(w) per grounding, which goes into log_constant()), so
/// every soft feature has weight >= 0 and "violated" means "its clauses are not all satisfied".

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/ids.hpp"

namespace ksmc::engine {

/// A literal over an unknown atom: (atom << 1) | negated.
struct Literal {
  std::uint32_t code = 0;
  static Literal make(AtomId a, bool negated) { return {(index(a) << 1) | (negated ? 1u : 0u)}; }
  [[nodiscard]] AtomId atom() const { return make_id<AtomId>(code >> 1); }
  [[nodiscard]] bool negated() const { return (code & 1u) != 0; }
  /// True if the literal holds when the atom has value `v`.
  [[nodiscard]] bool holds(bool v) const { return v != negated(); }
  friend bool operator==(const Literal&, const Literal&) = default;
};

/// A ground feature: satisfied iff every one of its clauses has a true literal.
struct GroundFeature {
  double weight = 0.0;  ///< >= 0 for soft features; ignored when hard
  bool hard = false;
  bool negated = false;      ///< stored as the negation of the source formula (weight < 0)
  std::uint32_t source = 0;  ///< index into Model::formulas (or kSoftEvidence / kPriorUnit)
  std::uint32_t clause_begin = 0, clause_end = 0;              ///< range in clause table
  static constexpr std::uint32_t kSoftEvidence = 0xFFFFFFFEu;  ///< soft evidence unit feature
};

/// A block of atoms of which exactly one (or at most one) is true: the `!` (or `?`) argument
/// of a predicate, for one assignment of its other arguments, after evidence.
struct MutexBlock {
  std::uint32_t atom_begin = 0, atom_end = 0;  ///< range in block_atoms()
  bool exactly_one = true;                     ///< false: at most one (pracmln '?')
};

struct GroundStats {
  std::uint64_t evidence_atoms = 0;
  std::uint64_t query_atoms = 0;            ///< unknown atoms that are reported
  std::uint64_t hidden_atoms = 0;           ///< unknown, open-world, not queried (summed out)
  std::uint64_t groundings_considered = 0;  ///< candidate bindings enumerated
  std::uint64_t groundings_satisfied = 0;   ///< dropped: true by evidence
  std::uint64_t groundings_false = 0;       ///< dropped: false by evidence (soft only)
  std::vector<std::uint64_t> features_per_formula;  ///< by Model::formulas index
  std::vector<std::uint64_t> clauses_per_formula;
  double seconds = 0;
  std::uint64_t peak_bytes = 0;
  // Added by the grounder (all by Model::formulas index unless said otherwise):
  /// All groundings of the formula (product of its free variables' domain sizes).
  std::vector<double> groundings_per_formula;
  /// Groundings true under the evidence (dropped; soft ones add their weight to log_constant).
  std::vector<double> true_by_evidence_per_formula;
  /// Groundings false under the evidence (dropped; for a hard formula these are violations).
  std::vector<std::uint64_t> false_by_evidence_per_formula;
  /// Candidate bindings grounded in full (the rest were known true from the joins).
  std::vector<std::uint64_t> considered_per_formula;
  std::uint64_t soft_evidence_features = 0;  ///< unit features of soft evidence `p atom`
  std::uint64_t mutex_forced_atoms = 0;      ///< atoms fixed false by a true atom of their block
  /// Unknown atoms in no feature and no block, left out of the network; each multiplies the
  /// sum over worlds by 2 and so adds log 2 to log_constant.
  double unconstrained_atoms_outside = 0;
};

class GroundNetwork {
 public:
  // --- atoms (unknown atoms only; evidence atoms are folded into features) ---
  [[nodiscard]] std::size_t num_atoms() const { return atom_pred_.size(); }
  [[nodiscard]] PredId atom_pred(AtomId a) const { return atom_pred_[index(a)]; }
  [[nodiscard]] std::span<const ConstId> atom_args(AtomId a) const {
    return {atom_args_.data() + atom_arg_begin_[index(a)],
            atom_args_.data() + atom_arg_begin_[index(a) + 1]};
  }
  [[nodiscard]] bool is_query(AtomId a) const { return atom_is_query_[index(a)] != 0; }

  // --- features and clauses ---
  [[nodiscard]] std::size_t num_features() const { return features_.size(); }
  [[nodiscard]] const GroundFeature& feature(std::size_t f) const { return features_[f]; }
  [[nodiscard]] std::size_t num_clauses() const { return clause_begin_.size() - 1; }
  [[nodiscard]] std::span<const Literal> clause(std::size_t c) const {
    return {literals_.data() + clause_begin_[c], literals_.data() + clause_begin_[c + 1]};
  }
  /// Asks the cache for where clause c's literals are (a hint for samplers; changes nothing).
  void prefetch_clause(std::size_t c) const { __builtin_prefetch(clause_begin_.data() + c); }
  /// Feature that owns clause c.
  [[nodiscard]] std::uint32_t clause_feature(std::size_t c) const { return clause_feature_[c]; }

  // --- mutex blocks ---
  [[nodiscard]] std::size_t num_blocks() const { return blocks_.size(); }
  [[nodiscard]] const MutexBlock& block(std::size_t b) const { return blocks_[b]; }
  [[nodiscard]] std::span<const AtomId> block_atoms(std::size_t b) const {
    return {block_atoms_.data() + blocks_[b].atom_begin, block_atoms_.data() + blocks_[b].atom_end};
  }
  /// Block of an atom, or kNoBlock.
  [[nodiscard]] std::uint32_t atom_block(AtomId a) const { return atom_block_[index(a)]; }
  /// Asks the cache for atom a's block entry (a hint for samplers; changes nothing).
  void prefetch_atom_block(AtomId a) const { __builtin_prefetch(atom_block_.data() + index(a)); }
  static constexpr std::uint32_t kNoBlock = 0xFFFFFFFFu;

  // --- occurrence lists (built by finalize()) ---
  /// Clauses in which atom a occurs (either sign).
  [[nodiscard]] std::span<const std::uint32_t> atom_clauses(AtomId a) const {
    return {occ_.data() + occ_begin_[index(a)], occ_.data() + occ_begin_[index(a) + 1]};
  }

  // --- connected components of unknown atoms (via features and blocks) ---
  [[nodiscard]] std::size_t num_components() const { return component_begin_.size() - 1; }
  [[nodiscard]] std::span<const AtomId> component_atoms(std::size_t c) const {
    return {component_atoms_.data() + component_begin_[c],
            component_atoms_.data() + component_begin_[c + 1]};
  }
  [[nodiscard]] std::uint32_t atom_component(AtomId a) const { return atom_component_[index(a)]; }
  /// Features whose clauses mention atoms of component c.
  [[nodiscard]] std::span<const std::uint32_t> component_features(std::size_t c) const {
    return {component_features_.data() + component_feature_begin_[c],
            component_features_.data() + component_feature_begin_[c + 1]};
  }

  /// log of the factor that does not depend on the unknown atoms: sum of weights of groundings
  /// satisfied by evidence, plus the w of every sign-normalized (negated) feature, plus log 2 for
  /// every unknown atom left out of the network (in no feature and no block; see
  /// GroundStats::unconstrained_atoms_outside). Together with the network's own log partition
  /// function this gives log sum_y exp(sum_i w_i n_i(e, y)), y over all non-evidence atoms.
  [[nodiscard]] double log_constant() const { return log_constant_; }

  [[nodiscard]] const GroundStats& stats() const { return stats_; }

  /// Set when grounding found a hard formula made false by the evidence and was asked not to
  /// treat that as an error (GroundOptions::hard_violation_is_error = false): the world has
  /// probability zero. `hard_violation()` describes the first such grounding.
  [[nodiscard]] bool evidence_violates_hard() const { return !hard_violation_.empty(); }
  [[nodiscard]] const std::string& hard_violation() const { return hard_violation_; }
  void set_hard_violation(std::string what) { hard_violation_ = std::move(what); }

  // --- building (used by the grounder and by tests that build networks by hand) ---
  AtomId add_atom(PredId pred, std::span<const ConstId> args, bool query);
  /// Adds a feature with the given clauses (each clause a list of literals); returns its index.
  std::uint32_t add_feature(double weight, bool hard, bool negated, std::uint32_t source,
                            const std::vector<std::vector<Literal>>& clauses);
  /// Same, from flat literals: clause k is literals[ends[k-1] .. ends[k]) (ends[-1] = 0).
  std::uint32_t add_feature_flat(double weight, bool hard, bool negated, std::uint32_t source,
                                 std::span<const Literal> literals,
                                 std::span<const std::uint32_t> ends);
  void add_block(std::span<const AtomId> atoms, bool exactly_one);
  void add_log_constant(double c) { log_constant_ += c; }
  GroundStats& mutable_stats() { return stats_; }
  /// Builds occurrence lists and components. Call once after all adds.
  void finalize();

 private:
  std::vector<PredId> atom_pred_;
  std::vector<std::uint32_t> atom_arg_begin_{0};
  std::vector<ConstId> atom_args_;
  std::vector<std::uint8_t> atom_is_query_;

  std::vector<GroundFeature> features_;
  std::vector<std::uint32_t> clause_begin_{0};
  std::vector<std::uint32_t> clause_feature_;
  std::vector<Literal> literals_;

  std::vector<MutexBlock> blocks_;
  std::vector<AtomId> block_atoms_;
  std::vector<std::uint32_t> atom_block_;

  std::vector<std::uint32_t> occ_begin_;
  std::vector<std::uint32_t> occ_;

  std::vector<std::uint32_t> component_begin_{0};
  std::vector<AtomId> component_atoms_;
  std::vector<std::uint32_t> atom_component_;
  std::vector<std::uint32_t> component_feature_begin_{0};
  std::vector<std::uint32_t> component_features_;

  double log_constant_ = 0.0;
  GroundStats stats_;
  std::string hard_violation_;
};

}  // namespace ksmc::engine
