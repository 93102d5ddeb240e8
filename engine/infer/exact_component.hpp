#pragma once
/// Exact enumeration of one connected component of a ground network (reflected mixed-radix Gray
/// code, Knuth TAOCP 7.2.1.1 Algorithm H: each step changes one variable, and only the features
/// of the changed atoms are updated).

#include <cstdint>
#include <vector>

#include "engine/infer/world_state.hpp"

namespace ksmc::engine::infer_detail {

/// Enumerates every state of component c. `state` must hold the canonical values on the
/// component's atoms (it is left at some state of the component afterwards); other components'
/// atoms are untouched. Returns log sum over the component's states that satisfy its hard features
/// of exp(sum of weights of its satisfied soft features), or -inf when no state satisfies them.
/// When `marginals` is non-null, writes P(atom = true) of each atom of the component into it
/// (indexed by atom; left untouched when the result is -inf).
/// Throws InferenceError if the component has more than 2^max_bits states.
double enumerate_component(WorldState& state, std::size_t c, std::uint32_t max_bits,
                           std::vector<double>* marginals);

}  // namespace ksmc::engine::infer_detail
