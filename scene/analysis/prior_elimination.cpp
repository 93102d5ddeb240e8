// Variable elimination over the factors of a ground network, per connected component (used by
// the scene prior for components above the exact-enumeration bound), with the approximation of
// scene/analysis/prior_approx.cpp for a component whose tables would grow past the bound.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>

#include "scene/analysis/prior_factors.hpp"

namespace ksmc::scene {
namespace detail {
namespace {

/// Largest table of one ground feature or block (a formula over 20 unknown atoms).
constexpr std::uint64_t kMaxFeatureEntries = std::uint64_t{1} << 20;

double log_add(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(std::min(a, b) - m));
}

void check_size(std::size_t nvars, std::uint64_t max_entries) {
  if (nvars >= 63 || (std::uint64_t{1} << nvars) > max_entries) throw TooLarge{nvars};
}

std::size_t position(const std::vector<std::uint32_t>& scope, std::uint32_t v) {
  return static_cast<std::size_t>(std::lower_bound(scope.begin(), scope.end(), v) - scope.begin());
}

Factor feature_factor(const engine::GroundNetwork& net, std::size_t f, std::uint64_t max_entries,
                      bool count_hard) {
  const auto& feat = net.feature(f);
  Factor out;
  for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c)
    for (auto lit : net.clause(c)) out.vars.push_back(engine::index(lit.atom()));
  std::sort(out.vars.begin(), out.vars.end());
  out.vars.erase(std::unique(out.vars.begin(), out.vars.end()), out.vars.end());
  check_size(out.vars.size(), max_entries);
  out.table.assign(std::size_t{1} << out.vars.size(), 0.0);
  for (std::size_t a = 0; a < out.table.size(); ++a) {
    bool sat = true;
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end && sat; ++c) {
      bool clause_sat = false;
      for (auto lit : net.clause(c)) {
        const bool v = ((a >> position(out.vars, engine::index(lit.atom()))) & 1u) != 0;
        if (lit.holds(v)) {
          clause_sat = true;
          break;
        }
      }
      sat = clause_sat;
    }
    out.table[a] = feat.hard ? (sat ? 0.0 : kNegInf) : (sat && !count_hard ? feat.weight : 0.0);
  }
  return out;
}

Factor block_factor(const engine::GroundNetwork& net, std::size_t b, std::uint64_t max_entries) {
  Factor out;
  for (auto a : net.block_atoms(b)) out.vars.push_back(engine::index(a));
  std::sort(out.vars.begin(), out.vars.end());
  check_size(out.vars.size(), max_entries);
  out.table.assign(std::size_t{1} << out.vars.size(), kNegInf);
  const bool exactly_one = net.block(b).exactly_one;
  for (std::size_t a = 0; a < out.table.size(); ++a) {
    const int ones = __builtin_popcountll(a);
    if (ones == 1 || (!exactly_one && ones == 0)) out.table[a] = 0.0;
  }
  return out;
}

/// Multiplies the factors and sums out `v`.
Factor eliminate(const std::vector<const Factor*>& factors, std::uint32_t v,
                 std::uint64_t max_entries, bool maximize) {
  std::vector<std::uint32_t> scope;
  for (const auto* f : factors) scope.insert(scope.end(), f->vars.begin(), f->vars.end());
  std::sort(scope.begin(), scope.end());
  scope.erase(std::unique(scope.begin(), scope.end()), scope.end());
  check_size(scope.size(), max_entries);
  // Bit masks of each factor's variables inside the joint scope.
  std::vector<std::vector<std::size_t>> pos(factors.size());
  for (std::size_t k = 0; k < factors.size(); ++k)
    for (auto x : factors[k]->vars) pos[k].push_back(position(scope, x));
  const std::size_t vpos = position(scope, v);
  Factor out;
  for (auto x : scope)
    if (x != v) out.vars.push_back(x);
  out.table.assign(std::size_t{1} << out.vars.size(), kNegInf);
  for (std::size_t a = 0; a < (std::size_t{1} << scope.size()); ++a) {
    double s = 0;
    for (std::size_t k = 0; k < factors.size() && s != kNegInf; ++k) {
      std::size_t idx = 0;
      for (std::size_t i = 0; i < pos[k].size(); ++i) idx |= ((a >> pos[k][i]) & 1u) << i;
      s += factors[k]->table[idx];
    }
    // Drop bit vpos to index the output.
    const std::size_t low = a & ((std::size_t{1} << vpos) - 1);
    const std::size_t o = low | ((a >> (vpos + 1)) << vpos);
    out.table[o] = maximize ? std::max(out.table[o], s) : log_add(out.table[o], s);
  }
  return out;
}

}  // namespace

std::vector<Component> network_components(const engine::GroundNetwork& net, ReduceKind r,
                                          std::uint64_t max_entries) {
  // The tables of single features and blocks are bounded apart from the elimination's.
  max_entries = std::max<std::uint64_t>(max_entries, kMaxFeatureEntries);
  std::vector<Factor> factors;
  for (std::size_t f = 0; f < net.num_features(); ++f)
    factors.push_back(feature_factor(net, f, max_entries, r == ReduceKind::CountHard));
  for (std::size_t b = 0; b < net.num_blocks(); ++b)
    factors.push_back(block_factor(net, b, max_entries));
  // Union-find over the atoms through the factor scopes.
  std::vector<std::uint32_t> parent(net.num_atoms());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& f : factors)
    for (std::size_t k = 1; k < f.vars.size(); ++k) parent[find(f.vars[k])] = find(f.vars[0]);
  std::vector<std::int64_t> slot(net.num_atoms(), -1);
  std::vector<Component> out;
  for (std::uint32_t v = 0; v < net.num_atoms(); ++v) {
    const std::uint32_t root = find(v);
    if (slot[root] < 0) {
      slot[root] = static_cast<std::int64_t>(out.size());
      out.emplace_back();
    }
    out[static_cast<std::size_t>(slot[root])].atoms.push_back(v);
  }
  for (auto& f : factors) {
    if (f.vars.empty()) {  // a feature without atoms cannot occur; keep it in the first component
      if (out.empty()) out.emplace_back();
      out.front().factors.push_back(std::move(f));
      continue;
    }
    out[static_cast<std::size_t>(slot[find(f.vars[0])])].factors.push_back(std::move(f));
  }
  return out;
}

double eliminate_component(const Component& c, ReduceKind r, std::uint64_t max_entries) {
  const bool maximize = r == ReduceKind::Max;
  std::vector<Factor> factors = c.factors;
  double total = 0;
  std::vector<std::uint32_t> remaining;
  for (auto v : c.atoms) {
    bool used = false;
    for (const auto& f : factors)
      if (std::binary_search(f.vars.begin(), f.vars.end(), v)) {
        used = true;
        break;
      }
    if (used)
      remaining.push_back(v);
    else
      total += maximize ? 0.0 : std::log(2.0);  // an atom in no factor: both values count
  }
  while (!remaining.empty()) {
    // Min-size heuristic: eliminate the variable whose joint scope is smallest.
    std::size_t best = 0, best_size = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = 0; k < remaining.size(); ++k) {
      std::vector<std::uint32_t> scope;
      for (const auto& f : factors)
        if (std::binary_search(f.vars.begin(), f.vars.end(), remaining[k]))
          scope.insert(scope.end(), f.vars.begin(), f.vars.end());
      std::sort(scope.begin(), scope.end());
      const auto size =
          static_cast<std::size_t>(std::unique(scope.begin(), scope.end()) - scope.begin());
      if (size < best_size) best_size = size, best = k;
    }
    const std::uint32_t v = remaining[best];
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(best));
    std::vector<Factor> rest, moved;
    for (auto& f : factors) {
      if (std::binary_search(f.vars.begin(), f.vars.end(), v))
        moved.push_back(std::move(f));
      else
        rest.push_back(std::move(f));
    }
    std::vector<const Factor*> touching;
    for (const auto& f : moved) touching.push_back(&f);
    Factor merged = eliminate(touching, v, max_entries, maximize);
    if (merged.vars.empty())
      total += merged.table[0];
    else
      rest.push_back(std::move(merged));
    factors = std::move(rest);
  }
  for (const auto& f : factors) total += f.table[0];  // factors without variables
  return total;
}

}  // namespace detail

QueryReduction reduce_query_atoms(const engine::GroundNetwork& net, ReduceKind kind,
                                  std::uint64_t max_entries, const PriorApproxOptions* approx) {
  using namespace detail;
  QueryReduction out;
  // The network's constant holds the weights of groundings true by evidence and log 2 per
  // unknown atom left out of the network; a maximum counts one value of those atoms, a count of
  // hard completions only the atoms.
  const double outside = net.stats().unconstrained_atoms_outside * std::log(2.0);
  out.log_value = kind == ReduceKind::Sum   ? net.log_constant()
                  : kind == ReduceKind::Max ? net.log_constant() - outside
                                            : outside;
  std::vector<Component> comps;
  try {
    comps = network_components(net, kind, max_entries);
  } catch (const TooLarge& e) {
    throw PriorError("scene prior: a ground formula or block has " + std::to_string(e.vars) +
                     " unknown atoms; its table is not supported yet beyond 20 atoms");
  }
  out.components = static_cast<std::uint32_t>(comps.size());
  double variance = 0;
  for (const auto& c : comps) {
    double v = 0;
    try {
      v = eliminate_component(c, kind, max_entries);
    } catch (const TooLarge& e) {
      if (approx == nullptr)
        throw PriorError("scene prior: a component of " + std::to_string(c.atoms.size()) +
                         " atoms needs a table over " + std::to_string(e.vars) +
                         " atoms in variable elimination (bound " + std::to_string(max_entries) +
                         " entries) and approximation is off");
      double se = 0;
      v = approximate_component(c, kind, *approx, se);
      variance += se * se;
      ++out.approximated_components;
      out.largest_approximated_atoms =
          std::max(out.largest_approximated_atoms, static_cast<std::uint32_t>(c.atoms.size()));
    }
    out.log_value += v;
  }
  out.std_error = std::sqrt(variance);
  return out;
}

std::optional<std::vector<double>> marginals_elimination(const engine::GroundNetwork& net,
                                                         std::uint64_t max_entries) {
  using namespace detail;
  std::vector<double> p(net.num_atoms(), 0.5);  // an atom in no factor: either value
  try {
    for (const Component& c : network_components(net, ReduceKind::Sum, max_entries)) {
      const double log_z = eliminate_component(c, ReduceKind::Sum, max_entries);
      if (log_z == kNegInf) return std::nullopt;  // the hard rules cannot hold
      Component clamped = c;
      clamped.factors.emplace_back();
      for (const std::uint32_t v : c.atoms) {
        // Z(v = 1) / Z: the component with one more factor that forbids v = 0.
        clamped.factors.back() = Factor{{v}, {kNegInf, 0.0}};
        p[v] = std::exp(eliminate_component(clamped, ReduceKind::Sum, max_entries) - log_z);
      }
    }
  } catch (const TooLarge&) {
    return std::nullopt;
  }
  return p;
}

double log_partition_elimination(const engine::GroundNetwork& net, std::uint64_t max_entries) {
  return reduce_query_atoms(net, ReduceKind::Sum, max_entries, nullptr).log_value;
}

double log_max_score_elimination(const engine::GroundNetwork& net, std::uint64_t max_entries) {
  return reduce_query_atoms(net, ReduceKind::Max, max_entries, nullptr).log_value;
}

}  // namespace ksmc::scene
