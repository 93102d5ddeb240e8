#pragma once
/// Internal to the scene prior (prior_elimination.cpp, prior_approx.cpp): a ground network as log
/// tables over small scopes, split into connected components, and the approximations used for a
/// component that variable elimination cannot handle.

#include <cstdint>
#include <limits>
#include <vector>

#include "engine/ground/ground_network.hpp"
#include "scene/analysis/prior.hpp"

namespace ksmc::scene::detail {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

/// A log table over a sorted scope of atoms; bit i of a table index is the value of vars[i].
/// Hard features and mutex blocks have -inf entries.
struct Factor {
  std::vector<std::uint32_t> vars;  ///< sorted atom indices
  std::vector<double> table;        ///< 2^vars.size() log values
};

/// Thrown inside the reduction when a table would exceed the entry bound.
struct TooLarge {
  std::size_t vars = 0;
};

/// One connected component: its atoms (sorted) and factors.
struct Component {
  std::vector<std::uint32_t> atoms;
  std::vector<Factor> factors;
};

/// The factors of the network (soft tables zeroed for CountHard), grouped into connected
/// components. Throws TooLarge for a single feature over more than the bound.
std::vector<Component> network_components(const engine::GroundNetwork& net, ReduceKind r,
                                          std::uint64_t max_entries);

/// Exact reduction of one component by variable elimination (min-size order). Throws TooLarge.
double eliminate_component(const Component& c, ReduceKind r, std::uint64_t max_entries);

/// Approximation of one component: annealed importance sampling for Sum and CountHard (returns
/// the estimate; `std_error` gets its delta-method standard error), annealed Gibbs search plus
/// greedy descent for Max (a lower bound; std_error 0).
double approximate_component(const Component& c, ReduceKind r, const PriorApproxOptions& o,
                             double& std_error);

}  // namespace ksmc::scene::detail
