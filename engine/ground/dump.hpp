#pragma once
/// The ground network as text: a readable listing (atoms, features with their clauses by atom
/// name, blocks) and the weighted CNF format of MaxSAT solvers (WCNF).

#include <stdexcept>
#include <string>

#include "engine/ground/ground_network.hpp"
#include "engine/model/model.hpp"

namespace ksmc::engine {

struct DumpOptions {
  /// WCNF needs positive integer weights: every soft weight is multiplied by this factor and
  /// rounded to the nearest integer (features whose weight rounds to 0 are left out, and the
  /// count of those is given in a comment line).
  double wcnf_scale = 1000.0;
  /// Name of the first invalid field with the reason, or empty.
  [[nodiscard]] std::string validate() const;
};

/// Thrown when the network cannot be written in the requested format.
class DumpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Readable listing:
///   atoms N (query Q, hidden H)
///   <id> <atom> query|hidden [block <b>]
///   features F, clauses C, log_constant L
///   <id> <weight>|hard [negated] <source>: <clause> ^ <clause> ...   (clause: `a v !b`)
///   blocks B
///   <id> exactly-one|at-most-one: <atom> <atom> ...
///   components K, largest M atoms
/// Sources are `formula <n>` (1-based: Model::formulas[n-1]) or `soft-evidence`; weights and
/// log_constant with 15 significant digits (engine::format_weight).
std::string dump_text(const Model& model, const GroundNetwork& net);

/// WCNF (`p wcnf nvars nclauses top`): variable i+1 is atom i; hard features and mutex blocks
/// (at-least-one clause for exactly-one blocks, pairwise at-most-one clauses) get weight `top`;
/// a soft feature is one clause with its scaled weight. A soft feature with several clauses has
/// no exact weighted-clause form: DumpError, asking for `--weight-split clauses`.
/// Comment lines (`c ...`) name the atoms.
std::string dump_wcnf(const Model& model, const GroundNetwork& net,
                      const DumpOptions& options = {});

}  // namespace ksmc::engine
