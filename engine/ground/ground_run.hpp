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

namespace ksmc::engine::detail {

/// The evidence atoms by (predicate, key): open addressing with linear probing over indices
/// into the database's atoms, at most half full (8 bytes an atom instead of a hash-map node of
/// about 40; issue 18, memory per ground clause). An atom's key is recomputed when probed.
class EvidenceIndex {
 public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  EvidenceIndex(const ModelAtoms& atoms, const Database& db) : atoms_(&atoms), db_(&db) {
    std::size_t n = 16;
    while (n < 2 * db.atoms.size()) n *= 2;
    slots_.assign(n, kNone);
  }
  /// Index of the stored evidence atom p(key), or kNone.
  [[nodiscard]] std::uint32_t find(PredId p, std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash(p, key) & mask;; s = (s + 1) & mask) {
      const std::uint32_t i = slots_[s];
      if (i == kNone) return kNone;
      const EvidenceAtom& a = db_->atoms[i];
      if (a.pred == p && atoms_->key(p, a.args) == key) return i;
    }
  }
  /// Stores db.atoms[i] as p(key) (not stored yet; at most db.atoms.size() atoms are).
  void insert(PredId p, std::uint64_t key, std::uint32_t i) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = hash(p, key) & mask;
    while (slots_[s] != kNone) s = (s + 1) & mask;
    slots_[s] = i;
  }

 private:
  static std::size_t hash(PredId p, std::uint64_t key) {
    std::uint64_t h = (key ^ (std::uint64_t{index(p)} << 40)) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  const ModelAtoms* atoms_;
  const Database* db_;
  std::vector<std::uint32_t> slots_;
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
