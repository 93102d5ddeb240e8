#pragma once
/// The sampling variables of a ground network: each atom outside a mutex block is a binary
/// variable; each mutex block is one variable whose value is which atom is true (or none, for an
/// at-most-one block). Samplers and enumeration move variables, never single block atoms.

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/ground/ground_network.hpp"

namespace ksmc::engine::infer_detail {

struct Variable {
  std::uint32_t id = 0;  ///< atom index, block index when is_block, tie group when is_group
  bool is_block = false;
  bool is_group = false;  ///< samplers only: a group of hard-tied atoms (tie_groups.hpp)
};

/// Variables of component c, in order of their first atom.
std::vector<Variable> component_variables(const GroundNetwork& net, std::size_t c);

/// Number of values of a variable: 2 for an atom, k for an exactly-one block of k atoms, k + 1
/// for an at-most-one block.
inline std::uint32_t variable_radix(const GroundNetwork& net, const Variable& v) {
  if (!v.is_block) return 2;
  const MutexBlock& b = net.block(v.id);
  return (b.atom_end - b.atom_begin) + (b.exactly_one ? 0u : 1u);
}

/// log2 of the number of states of component c (blocks counted as blocks).
double component_log2_states(const GroundNetwork& net, std::size_t c);

}  // namespace ksmc::engine::infer_detail
