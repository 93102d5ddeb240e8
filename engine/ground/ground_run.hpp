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

/// The evidence atoms by (predicate, key): their positions in the database's atoms (a
/// PositionIndex, instead of a hash-map node of about 40 bytes an atom; issue 18), with each
/// stored atom's predicate, key and location, so that the locations outlive the database's atoms
/// (ground() of a Database&& frees them once they are in the atom table).
class EvidenceIndex {
 public:
  static constexpr std::uint32_t kNone = PositionIndex::kNone;
  explicit EvidenceIndex(std::size_t atoms)
      : slots_(atoms), preds_(atoms), keys_(atoms), locs_(atoms) {}
  /// Position of the stored evidence atom p(key), or kNone.
  [[nodiscard]] std::uint32_t find(PredId p, std::uint64_t key) const {
    return slots_.find(hash(p, key),
                       [&](std::uint32_t i) { return preds_[i] == p && keys_[i] == key; });
  }
  /// Stores the atom at position i as p(key) (not stored yet), given at `loc`.
  void insert(PredId p, std::uint64_t key, std::uint32_t i, SourceLoc loc) {
    preds_[i] = p;
    keys_[i] = key;
    locs_[i] = loc;
    slots_.insert(hash(p, key), i, [this](std::uint32_t j) { return hash(preds_[j], keys_[j]); });
  }
  /// Location of the stored atom at position i.
  [[nodiscard]] SourceLoc loc(std::uint32_t i) const { return locs_[i]; }

 private:
  static std::size_t hash(PredId p, std::uint64_t key) {
    std::uint64_t h = (key ^ (std::uint64_t{index(p)} << 40)) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  PositionIndex slots_;
  std::vector<PredId> preds_;
  std::vector<std::uint64_t> keys_;
  std::vector<SourceLoc> locs_;
};

struct GroundRun {
  const Model& model;
  /// Read by load_evidence only: a consuming ground() frees its atoms after that phase.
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
