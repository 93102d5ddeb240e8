#pragma once
/// Internal to the grounder: the truth state of every ground atom of one grounding run.
/// Atoms are addressed by a mixed-radix key over the positions of their arguments in the argument
/// types' domains; a predicate with few possible atoms keeps a dense array, others a hash map.
/// Only atoms with a non-default state are stored: the default of a closed-world predicate is
/// false, of an open-world one "unknown, not yet in the network".

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <unordered_map>
#include <vector>

#include "engine/model/model.hpp"

namespace ksmc::engine::detail {

/// Atom states as stored in the table.
inline constexpr std::uint32_t kStateDefault = 0;   ///< closed world: false; open: unknown
inline constexpr std::uint32_t kStateTrue = 1;      ///< evidence true
inline constexpr std::uint32_t kStateFalse = 2;     ///< evidence false (or forced by a block)
inline constexpr std::uint32_t kStateUnknown = 3;   ///< explicitly unknown (`?`, soft), not created
inline constexpr std::uint32_t kStateAtomBase = 4;  ///< created network atom: AtomId + 4
inline constexpr std::uint32_t kStatePending = 0x80000000u;  ///< | pending index (see grounding)
inline constexpr std::uint32_t kNoPosition = 0xFFFFFFFFu;

inline constexpr std::uint32_t kUnbound = 0xFFFFFFFFu;
/// Constant (index(ConstId)) per variable of a formula; kUnbound when not bound.
using Binding = std::vector<std::uint32_t>;

/// Three-valued truth of an atom or formula under the evidence.
enum class Value : std::uint8_t { False, True, Unknown };

/// Model-dependent indexing, computed once per model: constant positions per type and the
/// mixed-radix strides of every predicate.
class ModelAtoms {
 public:
  explicit ModelAtoms(const Model& model);
  [[nodiscard]] const Model& model() const { return *model_; }
  /// Position of constant c in type t's domain, or kNoPosition.
  [[nodiscard]] std::uint32_t position(TypeId t, ConstId c) const {
    const auto& pos = positions_[index(t)];
    return index(c) < pos.size() ? pos[index(c)] : kNoPosition;
  }
  /// Number of possible ground atoms of p (product of its domains); 0 when that overflows.
  [[nodiscard]] std::uint64_t num_atoms(PredId p) const { return num_atoms_[index(p)]; }
  [[nodiscard]] bool overflows(PredId p) const { return overflow_[index(p)] != 0; }
  [[nodiscard]] std::uint64_t stride(PredId p, std::size_t arg) const {
    return strides_[index(p)][arg];
  }
  /// Key of p(args); throws std::logic_error if an argument is not in its type's domain.
  [[nodiscard]] std::uint64_t key(PredId p, std::span<const ConstId> args) const;
  /// Key of p(terms) under a binding that binds every variable among the terms.
  [[nodiscard]] std::uint64_t key(PredId p, const std::vector<Term>& terms, const Binding& b) const;
  /// Decodes a key into argument constants.
  void args_of(PredId p, std::uint64_t key, std::vector<ConstId>& out) const;

 private:
  const Model* model_;
  std::vector<std::vector<std::uint32_t>> positions_;
  std::vector<std::vector<std::uint64_t>> strides_;
  std::vector<std::uint64_t> num_atoms_;
  std::vector<std::uint8_t> overflow_;
};

/// Per-run atom states, with the world assumption of every predicate.
class AtomTable {
 public:
  /// `evidence_atoms`: per predicate, how many atoms the evidence gives (empty: unknown). A
  /// closed-world predicate whose evidence fills little of its possible atoms keeps a hash map
  /// even when a dense array would fit (see kSparseFill in atom_table.cpp).
  AtomTable(const ModelAtoms& atoms, std::vector<std::uint8_t> closed_world,
            std::span<const std::uint64_t> evidence_atoms = {});
  [[nodiscard]] const ModelAtoms& atoms() const { return *atoms_; }
  [[nodiscard]] bool closed_world(PredId p) const { return closed_world_[index(p)] != 0; }

  [[nodiscard]] std::uint32_t get(PredId p, std::uint64_t key) const {
    const Store& s = stores_[index(p)];
    if (s.dense) return s.dense[key];
    auto it = s.sparse.find(key);
    return it == s.sparse.end() ? kStateDefault : it->second;
  }
  void set(PredId p, std::uint64_t key, std::uint32_t state) {
    Store& s = stores_[index(p)];
    if (s.dense) {
      s.dense[key] = state;
    } else if (state == kStateDefault) {
      s.sparse.erase(key);
    } else {
      s.sparse[key] = state;
    }
  }
  /// Truth of a stored state under p's world assumption (pending and created atoms: Unknown).
  [[nodiscard]] Value value(PredId p, std::uint32_t state) const {
    if (state == kStateTrue) return Value::True;
    if (state == kStateFalse) return Value::False;
    if (state == kStateDefault && closed_world(p)) return Value::False;
    return Value::Unknown;
  }
  /// Keys of atoms given explicitly in the evidence (true, false or unknown), in evidence order.
  [[nodiscard]] const std::vector<std::uint64_t>& explicit_keys(PredId p) const {
    return explicit_[index(p)];
  }
  void add_explicit(PredId p, std::uint64_t key) { explicit_[index(p)].push_back(key); }

 private:
  // Dense states come from calloc: kStateDefault is 0, and the kernel's zero pages are only
  // touched where evidence or grounding writes (a 2,000-person Friends table is 16 MB of which
  // a few pages are used; filling it took a quarter of the grounding time).
  struct FreeDeleter {
    void operator()(std::uint32_t* p) const { std::free(p); }
  };
  struct Store {
    std::unique_ptr<std::uint32_t[], FreeDeleter> dense;
    std::unordered_map<std::uint64_t, std::uint32_t> sparse;
  };
  const ModelAtoms* atoms_;
  std::vector<std::uint8_t> closed_world_;
  std::vector<Store> stores_;
  std::vector<std::vector<std::uint64_t>> explicit_;
};

}  // namespace ksmc::engine::detail
