// Variable elimination for the log partition function of a ground network (used by the scene
// prior for components above the exact-enumeration bound). Factors are log tables over a sorted
// scope of atoms; bit i of a table index is the value of scope[i].
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "scene/prior.hpp"

namespace ksmc::scene {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct Factor {
  std::vector<std::uint32_t> vars;  ///< sorted atom indices
  std::vector<double> table;        ///< 2^vars.size() log values
};

double log_add(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double m = std::max(a, b);
  return m + std::log1p(std::exp(std::min(a, b) - m));
}

void check_size(std::size_t nvars, std::uint64_t max_entries) {
  if (nvars >= 63 || (std::uint64_t{1} << nvars) > max_entries)
    throw PriorError("scene prior: a component needs a table over " + std::to_string(nvars) +
                     " atoms in variable elimination (bound " + std::to_string(max_entries) +
                     " entries); an approximate prior for such scenes is not supported yet");
}

std::size_t position(const std::vector<std::uint32_t>& scope, std::uint32_t v) {
  return static_cast<std::size_t>(std::lower_bound(scope.begin(), scope.end(), v) - scope.begin());
}

Factor feature_factor(const engine::GroundNetwork& net, std::size_t f, std::uint64_t max_entries) {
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
    out.table[a] = feat.hard ? (sat ? 0.0 : kNegInf) : (sat ? feat.weight : 0.0);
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

namespace {

double eliminate_all(const engine::GroundNetwork& net, std::uint64_t max_entries, bool maximize) {
  std::vector<Factor> factors;
  for (std::size_t f = 0; f < net.num_features(); ++f)
    factors.push_back(feature_factor(net, f, max_entries));
  for (std::size_t b = 0; b < net.num_blocks(); ++b)
    factors.push_back(block_factor(net, b, max_entries));
  const std::size_t n = net.num_atoms();
  std::vector<char> in_factor(n, 0);
  for (const auto& f : factors)
    for (auto v : f.vars) in_factor[v] = 1;
  double total = net.log_constant();
  std::vector<std::uint32_t> remaining;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (in_factor[v])
      remaining.push_back(v);
    else
      total += maximize ? 0.0 : std::log(2.0);  // an atom in no feature: both values count
  }
  while (!remaining.empty()) {
    // Min-size heuristic: eliminate the variable whose joint scope is smallest.
    std::size_t best = 0, best_size = std::numeric_limits<std::size_t>::max();
    for (std::size_t r = 0; r < remaining.size(); ++r) {
      std::vector<std::uint32_t> scope;
      for (const auto& f : factors)
        if (std::binary_search(f.vars.begin(), f.vars.end(), remaining[r]))
          scope.insert(scope.end(), f.vars.begin(), f.vars.end());
      std::sort(scope.begin(), scope.end());
      const auto size =
          static_cast<std::size_t>(std::unique(scope.begin(), scope.end()) - scope.begin());
      if (size < best_size) best_size = size, best = r;
    }
    const std::uint32_t v = remaining[best];
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(best));
    std::vector<const Factor*> touching;
    std::vector<Factor> rest;
    std::vector<Factor> moved;
    for (auto& f : factors) {
      if (std::binary_search(f.vars.begin(), f.vars.end(), v))
        moved.push_back(std::move(f));
      else
        rest.push_back(std::move(f));
    }
    for (const auto& f : moved) touching.push_back(&f);
    Factor merged = eliminate(touching, v, max_entries, maximize);
    if (merged.vars.empty()) {
      total += merged.table[0];
    } else {
      rest.push_back(std::move(merged));
    }
    factors = std::move(rest);
  }
  for (const auto& f : factors) total += f.table[0];  // factors without variables
  return total;
}

}  // namespace

double log_partition_elimination(const engine::GroundNetwork& net, std::uint64_t max_entries) {
  return eliminate_all(net, max_entries, /*maximize=*/false);
}

double log_max_score_elimination(const engine::GroundNetwork& net, std::uint64_t max_entries) {
  return eliminate_all(net, max_entries, /*maximize=*/true);
}

}  // namespace ksmc::scene
