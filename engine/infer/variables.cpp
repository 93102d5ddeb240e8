#include "engine/infer/variables.hpp"

namespace ksmc::engine::infer_detail {

std::vector<Variable> component_variables(const GroundNetwork& net, std::size_t c) {
  std::vector<Variable> vars;
  std::vector<std::uint32_t> seen_blocks;
  for (AtomId a : net.component_atoms(c)) {
    std::uint32_t b = net.atom_block(a);
    if (b == GroundNetwork::kNoBlock) {
      vars.push_back({index(a), false});
      continue;
    }
    // Blocks are small; a linear scan over the blocks seen in this component is enough.
    bool seen = false;
    for (std::uint32_t s : seen_blocks) seen = seen || s == b;
    if (!seen) {
      seen_blocks.push_back(b);
      vars.push_back({b, true});
    }
  }
  return vars;
}

double component_log2_states(const GroundNetwork& net, std::size_t c) {
  double bits = 0;
  for (const Variable& v : component_variables(net, c)) {
    bits += std::log2(static_cast<double>(variable_radix(net, v)));
  }
  return bits;
}

}  // namespace ksmc::engine::infer_detail
