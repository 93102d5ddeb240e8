#include "engine/infer/exact_component.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/infer/inference.hpp"
#include "engine/infer/variables.hpp"

namespace ksmc::engine::infer_detail {
namespace {

// Weighted sums over visited states are kept relative to a reference score `ref`, raised
// (and everything rescaled) when a state's score exceeds it by more than this many nats.
constexpr double kRescaleMargin = 30.0;

// The atom that is true for value v of variable var (kNone for "no atom").
std::uint32_t value_atom(const GroundNetwork& net, const Variable& var, std::uint32_t v) {
  if (!var.is_block) return v == 1 ? var.id : kNone;
  auto atoms = net.block_atoms(var.id);
  if (net.block(var.id).exactly_one) return index(atoms[v]);
  return v == 0 ? kNone : index(atoms[v - 1]);
}

// Sums of exp(score - ref) with the cumulative trick for marginals: an atom's mass is the growth
// of Z while it is true, so each state costs O(1) instead of O(atoms).
struct Accumulator {
  double ref = 0;
  bool any = false;
  double z = 0;
  std::vector<double> start, acc;  // indexed by position in the component
  void rescale(double new_ref) {
    double f = std::exp(ref - new_ref);
    z *= f;
    for (double& s : start) s *= f;
    for (double& a : acc) a *= f;
    ref = new_ref;
  }
  void add(double s) {
    if (!any) {
      any = true;
      ref = s;
    } else if (s > ref + kRescaleMargin) {
      rescale(s);
    }
    z += std::exp(s - ref);
  }
};

}  // namespace

double enumerate_component(WorldState& state, std::size_t c, std::uint32_t max_bits,
                           std::vector<double>* marginals) {
  const GroundNetwork& net = state.net();
  auto comp_atoms = net.component_atoms(c);
  auto feats = net.component_features(c);
  std::vector<Variable> vars = component_variables(net, c);

  double bits = 0;
  for (const Variable& v : vars) bits += std::log2(static_cast<double>(variable_radix(net, v)));
  if (bits > static_cast<double>(max_bits) + 1e-9) {
    throw InferenceError("exact inference: connected component " + std::to_string(c) + " has " +
                         std::to_string(comp_atoms.size()) + " unknown atoms (2^" +
                         std::to_string(static_cast<int>(std::ceil(bits - 1e-9))) +
                         " states), more than the bound of 2^" + std::to_string(max_bits) +
                         " states; use --method mcsat or gibbs");
  }

  // Score and hard violations of the other components are constant during the enumeration.
  double own_score = 0;
  std::uint64_t own_hard = 0;
  for (std::uint32_t f : feats) {
    const GroundFeature& feat = net.feature(f);
    if (state.feature_satisfied(f)) {
      if (!feat.hard) own_score += feat.weight;
    } else if (feat.hard) {
      ++own_hard;
    }
  }
  const double other_score = state.score() - own_score;
  const std::uint64_t other_hard = state.hard_violations() - own_hard;

  // Local positions of the atoms, for the accumulator.
  std::vector<std::uint32_t> local(comp_atoms.size());
  Accumulator acc;
  acc.start.assign(comp_atoms.size(), 0.0);
  acc.acc.assign(comp_atoms.size(), 0.0);
  auto pos_of = [&](std::uint32_t atom) -> std::uint32_t {
    // component_atoms are sorted by atom index (finalize fills them in order).
    auto it = std::lower_bound(comp_atoms.begin(), comp_atoms.end(), make_id<AtomId>(atom),
                               [](AtomId x, AtomId y) { return index(x) < index(y); });
    return static_cast<std::uint32_t>(it - comp_atoms.begin());
  };
  for (std::size_t i = 0; i < comp_atoms.size(); ++i) local[i] = index(comp_atoms[i]);

  // Variables with more than one value take part in the Gray code.
  std::vector<Variable> gray;
  std::vector<std::uint32_t> radix;
  for (const Variable& v : vars) {
    std::uint32_t m = variable_radix(net, v);
    if (m >= 2) {
      gray.push_back(v);
      radix.push_back(m);
    }
  }
  auto turn = [&](std::uint32_t atom, bool on) {
    if (atom == kNone) return;
    std::uint32_t p = pos_of(atom);
    if (on) {
      acc.start[p] = acc.z;
    } else {
      acc.acc[p] += acc.z - acc.start[p];
    }
    state.flip(atom);
  };

  auto visit = [&]() {
    if (state.hard_violations() == other_hard) acc.add(state.score() - other_score);
  };

  // Knuth's Algorithm H (loopless reflected mixed-radix Gray code).
  // Every digit at least doubles the work, so no caller enumerates 64 of them: the digits' state
  // fits in fixed arrays.
  constexpr std::size_t kMaxDigits = 64;
  const std::size_t n = gray.size();
  if (n > kMaxDigits) throw std::logic_error("exact enumeration: more than 64 digits");
  std::array<std::uint32_t, kMaxDigits> a{};
  std::array<std::uint32_t, kMaxDigits + 1> f{};
  std::array<int, kMaxDigits> o{};
  o.fill(1);
  for (std::size_t j = 0; j <= n; ++j) f[j] = static_cast<std::uint32_t>(j);
  for (;;) {
    visit();
    std::uint32_t j = f[0];
    f[0] = 0;
    if (j == n) break;
    std::uint32_t old_v = a[j];
    a[j] = static_cast<std::uint32_t>(static_cast<int>(a[j]) + o[j]);
    // Off first, then on: the intermediate state is never visited.
    turn(value_atom(net, gray[j], old_v), false);
    turn(value_atom(net, gray[j], a[j]), true);
    if (a[j] == 0 || a[j] == radix[j] - 1) {
      o[j] = -o[j];
      f[j] = f[j + 1];
      f[j + 1] = static_cast<std::uint32_t>(j + 1);
    }
  }
  if (!acc.any) return -std::numeric_limits<double>::infinity();
  if (marginals != nullptr) {
    for (std::size_t i = 0; i < comp_atoms.size(); ++i) {
      double mass = acc.acc[i];
      if (state.value(local[i])) mass += acc.z - acc.start[i];
      (*marginals)[local[i]] = std::clamp(mass / acc.z, 0.0, 1.0);
    }
  }
  return acc.ref + std::log(acc.z);
}

}  // namespace ksmc::engine::infer_detail
