#pragma once
/// Internal to the grounder: the state of one ground() call shared by its phases
/// (evidence, mutex blocks, query atoms, formulas, soft evidence).

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/ground/atom_table.hpp"
#include "engine/ground/grounder.hpp"
#include "engine/ground/network_builder.hpp"
#include "engine/ground/stop_poll.hpp"
#include "engine/model/position_index.hpp"

namespace ksmc::engine::detail {

/// The evidence atoms by (predicate, key): positions into the database's atoms (a
/// PositionIndex, instead of a hash-map node of about 40 bytes an atom; issue 18). An atom's key
/// is recomputed when probed.
class EvidenceIndex {
 public:
  static constexpr std::uint32_t kNone = PositionIndex::kNone;
  EvidenceIndex(const ModelAtoms& atoms, const Database& db)
      : atoms_(&atoms), db_(&db), slots_(db.atoms.size()) {}
  /// Index of the stored evidence atom p(key), or kNone.
  [[nodiscard]] std::uint32_t find(PredId p, std::uint64_t key) const {
    return slots_.find(hash(p, key), [&](std::uint32_t i) {
      const EvidenceAtom& a = db_->atoms[i];
      return a.pred == p && atoms_->key(p, a.args) == key;
    });
  }
  /// Stores db.atoms[i] as p(key) (not stored yet).
  void insert(PredId p, std::uint64_t key, std::uint32_t i) {
    slots_.insert(hash(p, key), i, [this](std::uint32_t j) {
      const EvidenceAtom& a = db_->atoms[j];
      return hash(a.pred, atoms_->key(a.pred, a.args));
    });
  }

 private:
  static std::size_t hash(PredId p, std::uint64_t key) {
    std::uint64_t h = (key ^ (std::uint64_t{index(p)} << 40)) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  const ModelAtoms* atoms_;
  const Database* db_;
  PositionIndex slots_;
};

struct GroundRun {
  const Model& model;
  const Database& db;
  const GroundOptions& options;
  grammar::Diagnostics& diags;
  AtomTable& table;
  NetworkBuilder& builder;
  GroundNetwork& net;
  /// The evidence atoms stored in the table, by (predicate, key).
  EvidenceIndex evidence_at;
  /// Per predicate: atoms fixed true or false (evidence, or forced false by a block).
  std::vector<std::uint64_t> fixed_count;
  /// Polls options.cancel and options.deadline.
  StopPoll poll{options.cancel, options.deadline};

  /// "P(A,B)" for an atom of the table.
  [[nodiscard]] std::string atom_text(PredId p, std::uint64_t key) const;
  /// Location of the evidence atom p(key), or an invalid location.
  [[nodiscard]] SourceLoc evidence_loc(PredId p, std::uint64_t key) const;
};

/// Throws GroundingStopped for the phase (not "formulas") when run.poll says to stop.
void stop_if_asked(GroundRun& run, const char* phase);

/// "Smokes(Anna)", constants quoted when they are not plain names.
std::string format_atom(const Model& model, PredId p, std::span<const ConstId> args);

/// Checks every mutex block against the evidence; fixes the other atoms of a block with a true
/// atom to false. Adds located errors for impossible blocks; returns false then.
bool fix_mutex_blocks(GroundRun& run);
/// Creates the unknown atoms of every block and adds the blocks to the network.
bool create_mutex_blocks(GroundRun& run);

}  // namespace ksmc::engine::detail
