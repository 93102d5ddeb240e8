// Approximations for a component of the scene prior that variable elimination cannot handle:
// annealed importance sampling (Neal 2001) of the log partition function (Sum) or of the log
// number of completions the hard factors allow (CountHard), and an annealed Gibbs search with a
// greedy descent for the best completion (Max).
//
// The path runs from the uniform distribution over the component's atoms (beta = 0, log Z_0 =
// n log 2) through pi_beta(y) ~ exp(beta G(y)), where G sums the factor values with every
// violated hard entry (-inf) replaced by -hard_penalty, to the exact target at beta = 1 (hard
// factors as 0/1). One Gibbs sweep per particle leaves each pi_beta invariant; the importance
// weight of a particle is the product of pi_k(y_{k-1}) / pi_{k-1}(y_{k-1}).
#include <algorithm>
#include <cmath>
#include <random>

#include "scene/analysis/prior_factors.hpp"

namespace ksmc::scene {

std::string PriorApproxOptions::validate() const {
  if (particles < 2) return "particles: must be at least 2";
  if (temperatures < 2) return "temperatures: must be at least 2";
  if (!(hard_penalty > 0) || !std::isfinite(hard_penalty))
    return "hard_penalty: must be a positive number";
  return {};
}

namespace detail {
namespace {

/// The component with local atom indices, for fast single-site updates.
struct LocalModel {
  std::size_t n = 0;
  std::vector<std::vector<std::uint32_t>> vars;      ///< per factor: local atom indices
  std::vector<const std::vector<double>*> tables;    ///< per factor
  std::vector<std::vector<std::uint32_t>> touching;  ///< per atom: factors that contain it
  double penalty = 20;

  LocalModel(const Component& c, double hard_penalty) : n(c.atoms.size()), penalty(hard_penalty) {
    touching.resize(n);
    for (std::size_t f = 0; f < c.factors.size(); ++f) {
      std::vector<std::uint32_t> local;
      for (auto v : c.factors[f].vars) {
        const auto k = static_cast<std::uint32_t>(
            std::lower_bound(c.atoms.begin(), c.atoms.end(), v) - c.atoms.begin());
        local.push_back(k);
        touching[k].push_back(static_cast<std::uint32_t>(f));
      }
      vars.push_back(std::move(local));
      tables.push_back(&c.factors[f].table);
    }
  }
  [[nodiscard]] double entry(std::size_t f, const std::vector<std::uint8_t>& y) const {
    std::size_t idx = 0;
    for (std::size_t i = 0; i < vars[f].size(); ++i) idx |= std::size_t{y[vars[f][i]]} << i;
    return (*tables[f])[idx];
  }
  /// G(y) and the number of violated hard entries.
  [[nodiscard]] double tempered(const std::vector<std::uint8_t>& y, std::size_t& violated) const {
    double g = 0;
    violated = 0;
    for (std::size_t f = 0; f < vars.size(); ++f) {
      const double t = entry(f, y);
      if (t == kNegInf)
        ++violated, g -= penalty;
      else
        g += t;
    }
    return g;
  }
  /// G(y with y_v = 1) - G(y with y_v = 0).
  [[nodiscard]] double delta(std::vector<std::uint8_t>& y, std::size_t v) const {
    double g[2] = {0, 0};
    const std::uint8_t keep = y[v];
    for (std::uint8_t b = 0; b < 2; ++b) {
      y[v] = b;
      for (auto f : touching[v]) {
        const double t = entry(f, y);
        g[b] += t == kNegInf ? -penalty : t;
      }
    }
    y[v] = keep;
    return g[1] - g[0];
  }
  void sweep(std::vector<std::uint8_t>& y, double beta, std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t v = 0; v < n; ++v) {
      const double x = beta * delta(y, v);
      const double p1 = x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x));
      y[v] = u(rng) < p1 ? 1 : 0;
    }
  }
};

/// Greedy descent: flip the atom that most raises G while no hard entry is violated.
double greedy_descent(const LocalModel& m, std::vector<std::uint8_t>& y, double g) {
  for (bool improved = true; improved;) {
    improved = false;
    double best_gain = 1e-12;
    std::size_t best_v = m.n;
    for (std::size_t v = 0; v < m.n; ++v) {
      const double d = m.delta(y, v) * (y[v] ? -1.0 : 1.0);
      if (d > best_gain) best_gain = d, best_v = v;
    }
    if (best_v < m.n) {
      y[best_v] ^= 1u;
      std::size_t violated = 0;
      (void)m.tempered(y, violated);
      if (violated > 0) {  // a soft gain above the hard penalty: not a completion; stop here
        y[best_v] ^= 1u;
        break;
      }
      g += best_gain;
      improved = true;
    }
  }
  return g;
}

}  // namespace

double approximate_component(const Component& c, ReduceKind r, const PriorApproxOptions& o,
                             double& std_error) {
  std_error = 0;
  const LocalModel m(c, o.hard_penalty);
  std::mt19937_64 rng(o.seed);
  std::bernoulli_distribution coin(0.5);
  const std::uint32_t K = o.temperatures;
  auto beta_at = [&](std::uint32_t k) {
    const double x = static_cast<double>(k) / K;
    return x * x;
  };
  if (r == ReduceKind::Max) {
    // Anneal past beta = 1 (to 8) and keep the best completion without hard violations.
    double best = kNegInf;
    std::vector<std::uint8_t> y(m.n);
    for (std::uint32_t p = 0; p < o.particles; ++p) {
      for (auto& b : y) b = coin(rng) ? 1 : 0;
      for (std::uint32_t k = 1; k <= K; ++k) {
        m.sweep(y, 8.0 * beta_at(k), rng);
        std::size_t violated = 0;
        const double g = m.tempered(y, violated);
        if (violated == 0 && g > best) {
          std::vector<std::uint8_t> z = y;
          best = std::max(best, greedy_descent(m, z, g));
        }
      }
    }
    return best;
  }
  std::vector<double> log_w(o.particles, 0.0);
  std::vector<std::uint8_t> y(m.n);
  for (std::uint32_t p = 0; p < o.particles; ++p) {
    for (auto& b : y) b = coin(rng) ? 1 : 0;
    double lw = 0, beta_prev = 0;
    std::size_t violated = 0;
    for (std::uint32_t k = 1; k < K; ++k) {
      const double beta = beta_at(k);
      lw += (beta - beta_prev) * m.tempered(y, violated);
      m.sweep(y, beta, rng);
      beta_prev = beta;
    }
    const double g = m.tempered(y, violated);
    log_w[p] = violated > 0 ? kNegInf : lw + (1.0 - beta_prev) * g;
  }
  const double top = *std::max_element(log_w.begin(), log_w.end());
  if (top == kNegInf) return kNegInf;  // no particle ended on a completion of the hard rules
  double mean = 0, sq = 0;
  for (double lw : log_w) {
    const double w = std::exp(lw - top);
    mean += w;
    sq += w * w;
  }
  const double M = o.particles;
  mean /= M;
  const double var = std::max(0.0, sq / M - mean * mean);
  std_error = std::sqrt(var / M) / mean;
  return static_cast<double>(m.n) * std::log(2.0) + top + std::log(mean);
}

}  // namespace detail
}  // namespace ksmc::scene
