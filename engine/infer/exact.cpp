// Exact inference by enumeration per connected component (the test oracle, and the scene prior).
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "engine/infer/exact_component.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/variables.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine {
namespace {

using infer_detail::WorldState;

// Features that mention no unknown atom are constant: true (no clauses) or false (an empty
// clause). Returns their soft weight when satisfied, -inf if a hard one is false.
double constant_features(const GroundNetwork& net, const WorldState& state, std::string* what) {
  std::vector<std::uint8_t> in_component(net.num_features(), 0);
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    for (std::uint32_t f : net.component_features(c)) in_component[f] = 1;
  }
  double sum = 0;
  for (std::size_t f = 0; f < net.num_features(); ++f) {
    if (in_component[f] != 0) continue;
    auto fi = static_cast<std::uint32_t>(f);
    const GroundFeature& feat = net.feature(f);
    if (state.feature_satisfied(fi)) {
      if (!feat.hard) sum += feat.weight;
    } else if (feat.hard) {
      if (what != nullptr) *what = "ground feature " + std::to_string(f) + " is hard and false";
      return -std::numeric_limits<double>::infinity();
    }
  }
  return sum;
}

// log Z and marginals of a component without features: one free atom or one block.
double trivial_component(const GroundNetwork& net, std::size_t c, std::vector<double>* marginals) {
  auto atoms = net.component_atoms(c);
  std::uint32_t b = net.atom_block(atoms[0]);
  double values = 2.0;
  double p = 0.5;
  if (b != GroundNetwork::kNoBlock) {
    auto k = static_cast<double>(atoms.size());
    values = net.block(b).exactly_one ? k : k + 1.0;
    p = 1.0 / values;
  }
  if (marginals != nullptr) {
    for (AtomId a : atoms) (*marginals)[index(a)] = p;
  }
  return std::log(values);
}

}  // namespace

std::string ExactOptions::validate() const {
  if (max_component_atoms == 0 || max_component_atoms > 40) {
    return "max_component_atoms: must be in 1..40 (got " + std::to_string(max_component_atoms) +
           ")";
  }
  return {};
}

InferenceResult infer_exact(const GroundNetwork& net, const ExactOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid exact options: " + err);
  }
  auto t0 = std::chrono::steady_clock::now();
  if (net.evidence_violates_hard()) {
    throw InferenceError("the evidence violates a hard formula: " + net.hard_violation());
  }
  InferenceResult result;
  result.method = "exact";
  result.marginals.assign(net.num_atoms(), 0.0);
  WorldState state(net);
  std::string what;
  if (std::isinf(constant_features(net, state, &what))) {
    throw InferenceError("no state satisfies the hard formulas: " + what);
  }
  std::size_t enumerated = 0;
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    if (net.component_features(c).empty()) {
      trivial_component(net, c, &result.marginals);
      continue;
    }
    double lz =
        infer_detail::enumerate_component(state, c, options.max_component_atoms, &result.marginals);
    if (std::isinf(lz)) {
      throw InferenceError("no state satisfies the hard formulas of connected component " +
                           std::to_string(c) + " (" +
                           std::to_string(net.component_atoms(c).size()) + " atoms)");
    }
    ++enumerated;
  }
  result.chains = 0;
  result.samples = 0;
  result.converged = true;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.message = "exact enumeration of " + std::to_string(enumerated) + " of " +
                   std::to_string(net.num_components()) + " connected components";
  return result;
}

double log_partition_exact(const GroundNetwork& net, const ExactOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid exact options: " + err);
  }
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  if (net.evidence_violates_hard()) return kNegInf;
  WorldState state(net);
  double total = constant_features(net, state, nullptr);
  if (std::isinf(total)) return kNegInf;
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    double lz =
        net.component_features(c).empty()
            ? trivial_component(net, c, nullptr)
            : infer_detail::enumerate_component(state, c, options.max_component_atoms, nullptr);
    if (std::isinf(lz)) return kNegInf;
    total += lz;
  }
  return total + net.log_constant();
}

}  // namespace ksmc::engine
