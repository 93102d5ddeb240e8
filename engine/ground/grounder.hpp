#pragma once
/// Evidence-aware grounding: Model + Database + query -> GroundNetwork.
/// See DESIGN.md "Semantics" and "Grounding".

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/ground/ground_network.hpp"
#include "engine/model/builder.hpp"
#include "engine/model/model.hpp"
#include "grammar/diagnostics.hpp"

namespace ksmc::engine {

struct GroundOptions {
  /// Upper bound on candidate groundings of any one formula (estimated before enumeration);
  /// past it grounding stops with an error naming the formula and the estimate.
  std::uint64_t max_ground = 200'000'000;
  /// World-assumption overrides (Alchemy's -cw/-ow). Query predicates are always open-world.
  std::vector<PredId> closed_world;
  std::vector<PredId> open_world;
  /// When false, a hard formula falsified by evidence does not add an error; the network is
  /// marked (GroundNetwork::evidence_violates_hard) instead. Used by the scene prior. Grounding
  /// then stops at the first violation: the returned network is incomplete and only
  /// evidence_violates_hard()/hard_violation() are meaningful (the world has probability 0).
  bool hard_violation_is_error = true;
  /// Report every unknown atom of a query predicate, also those in no ground feature
  /// (their marginal is 0.5, or set by their mutex block).
  bool include_unconstrained_query_atoms = true;
  /// Upper bound on the atoms created by enumerating domains (the atoms of the query patterns
  /// with include_unconstrained_query_atoms, and the blocks of open-world mutex predicates).
  std::uint64_t max_atoms = 20'000'000;
  /// Upper bound on the ground clauses of one grounding (existential quantifiers expanded over
  /// their domains and converted to CNF); past it, an error at the formula.
  std::uint64_t max_clauses_per_grounding = 100'000;
  /// When set and true, grounding stops by throwing GroundingStopped (reason Cancelled): the CLI
  /// points it at its SIGINT/SIGTERM flag. Polled between phases and every 4096 enumerated
  /// bindings or atoms. May be null (default).
  const std::atomic<bool>* cancel = nullptr;
  /// Past this time grounding stops by throwing GroundingStopped (reason TimeBound), polled as
  /// `cancel`. Default: no bound.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();

  /// Name of the first invalid field with the reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Thrown by ground() when GroundOptions::cancel or ::deadline stops it; says how far it got.
/// Nothing of the network is returned.
class GroundingStopped : public std::runtime_error {
 public:
  enum class Reason { Cancelled, TimeBound };
  struct Progress {
    Reason reason = Reason::Cancelled;
    /// "evidence", "query atoms", "mutex blocks", "formulas" or "components".
    std::string phase;
    std::size_t formula = 0;   ///< phase "formulas": 0-based index of the formula being grounded
    std::size_t formulas = 0;  ///< number of formulas of the model
    SourceLoc loc;             ///< phase "formulas": the formula's statement
    std::uint64_t enumerated = 0;  ///< bindings of that formula enumerated so far
    double estimate = 0;           ///< upper bound on them (the estimate --max-ground bounds)
  };
  /// what(): e.g. "interrupted while grounding formula 3 of 7 (12288 of up to 2000000 candidate
  /// groundings enumerated)".
  explicit GroundingStopped(Progress progress);
  [[nodiscard]] const Progress& progress() const { return progress_; }

 private:
  Progress progress_;
};

namespace detail {
struct GrounderModel;
}

/// Grounds one model against many databases: the per-model work (constant positions, the CNF
/// of every formula) is done once in the constructor, so each ground() call costs only what its
/// evidence and formulas need (the scene backend grounds a small model every MCMC iteration).
/// The model must outlive the Grounder. ground() is const and may run on several threads.
class Grounder {
 public:
  explicit Grounder(const Model& model);
  ~Grounder();
  Grounder(Grounder&&) noexcept;
  Grounder& operator=(Grounder&&) noexcept;

  /// As the free function ground() below.
  [[nodiscard]] std::optional<GroundNetwork> ground(const Database& db,
                                                    const std::vector<QueryPattern>& query,
                                                    const GroundOptions& options,
                                                    grammar::Diagnostics& diags) const;
  /// The same, but db.atoms are freed once the evidence is in the grounder's own tables (db is
  /// left with no atoms): a large .db's atoms need not live beside the network (issue 18).
  [[nodiscard]] std::optional<GroundNetwork> ground(Database&& db,
                                                    const std::vector<QueryPattern>& query,
                                                    const GroundOptions& options,
                                                    grammar::Diagnostics& diags) const;

 private:
  [[nodiscard]] std::optional<GroundNetwork> ground_impl(const Database& db, Database* consume,
                                                         const std::vector<QueryPattern>& query,
                                                         const GroundOptions& options,
                                                         grammar::Diagnostics& diags) const;
  std::unique_ptr<detail::GrounderModel> impl_;
};

/// Grounds `model` against `db` for the given query. Returns nullopt after adding located
/// errors to diags (hard formula violated by evidence, impossible mutex block, size bound).
/// Throws GroundingStopped when options.cancel or options.deadline stop it.
///
/// World assumptions (as Alchemy): predicates of the query patterns are open-world; within such
/// a predicate the atoms matching a pattern are query atoms and its other non-evidence atoms are
/// hidden (open-world, summed out, not reported). Otherwise a predicate is closed-world when
/// listed in options.closed_world, declared `*pred` (Tuffy), listed in db.declared_closed, or
/// when any of its atoms appears in the evidence (not for a PredicateInfo::open_world_decl
/// predicate: Tuffy, RockIt) -- unless listed in options.open_world; all
/// other predicates are open-world and hidden. Evidence atoms (true/false) are fixed even in
/// query predicates; `?atom` and soft evidence `p atom` make one atom unknown.
///
/// Features: one per grounding that the evidence leaves undecided (formula-level semantics),
/// sign-normalized (w < 0: stored as !F with -w, w added to log_constant). Soft evidence is a
/// unit feature with weight log(p / (1 - p)), source GroundFeature::kSoftEvidence.
std::optional<GroundNetwork> ground(const Model& model, const Database& db,
                                    const std::vector<QueryPattern>& query,
                                    const GroundOptions& options, grammar::Diagnostics& diags);
/// The same; db.atoms are freed during grounding (Grounder::ground of a Database&&).
std::optional<GroundNetwork> ground(const Model& model, Database&& db,
                                    const std::vector<QueryPattern>& query,
                                    const GroundOptions& options, grammar::Diagnostics& diags);

/// "pred(A,B)" for an unknown atom of the network.
std::string atom_name(const Model& model, const GroundNetwork& net, AtomId atom);

}  // namespace ksmc::engine
