// Pseudo-log-likelihood (Besag 1975; Richardson & Domingos 2006, section 6) and its blocked
// variant (pracmln's BPLL): log PL(x) = sum over variables v of log P(x_v | x_MB(v)), where
// P(x_v = k | MB) = exp(sum_i w_i n_i(x[v=k])) / sum_k' exp(sum_i w_i n_i(x[v=k'])).
// Only the groundings that contain v change, so every alternative k is stored as the sparse
// vector d_k = n(x[v=k]) - n(x) over the formulas; then
//   -log P(x_v | MB) = log(1 + sum_k exp(w . d_k)),   gradient sum_k p_k d_k.
// Alternatives that break a hard formula or a mutex block have probability 0 and are left out.
#include <algorithm>
#include <cmath>

#include "engine/learn/learn_internal.hpp"

namespace ksmc::engine::learn_detail {

namespace {

struct PllVariable {
  std::vector<std::uint32_t> atoms;               ///< the atoms whose values it sets
  std::vector<std::vector<std::uint8_t>> values;  ///< alternatives (not the world's value)
};

// The variables of world g: blocks as one variable (blocked) or single atoms.
std::vector<PllVariable> make_variables(const GroundWorld& g, bool blocked,
                                        const std::vector<std::uint8_t>& var_pred) {
  const GroundNetwork& net = g.net;
  std::vector<PllVariable> vars;
  std::vector<std::uint8_t> done(net.num_blocks(), 0);
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    const AtomId id = make_id<AtomId>(a);
    if (var_pred[index(net.atom_pred(id))] == 0) continue;
    const std::uint32_t b = net.atom_block(id);
    if (b == GroundNetwork::kNoBlock) {
      vars.push_back(
          {{static_cast<std::uint32_t>(a)}, {{static_cast<std::uint8_t>(1 - g.truth[a])}}});
      continue;
    }
    const MutexBlock& blk = net.block(b);
    auto atoms = net.block_atoms(b);
    std::size_t trues = 0;
    for (AtomId x : atoms) trues += g.truth[index(x)];
    if (!blocked) {
      // A single flip: impossible in an exactly-one block; in an at-most-one block only when it
      // does not make a second atom true.
      if (blk.exactly_one) continue;
      if (g.truth[a] == 0 && trues > 0) continue;
      vars.push_back(
          {{static_cast<std::uint32_t>(a)}, {{static_cast<std::uint8_t>(1 - g.truth[a])}}});
      continue;
    }
    if (done[b] != 0) continue;
    done[b] = 1;
    PllVariable v;
    for (AtomId x : atoms) v.atoms.push_back(index(x));
    const std::size_t n = atoms.size();
    for (std::size_t k = 0; k <= n; ++k) {  // k = n: no atom true (at-most-one only)
      if (k == n && blk.exactly_one) break;
      std::vector<std::uint8_t> val(n, 0);
      if (k < n) val[k] = 1;
      bool same = true;
      for (std::size_t j = 0; j < n; ++j) same = same && val[j] == g.truth[v.atoms[j]];
      if (!same) v.values.push_back(std::move(val));
    }
    vars.push_back(std::move(v));
  }
  return vars;
}

}  // namespace

void PllTerms::add_world(const GroundWorld& g, LearnMethod method,
                         const std::vector<PredId>& query) {
  const GroundNetwork& net = g.net;
  std::size_t num_preds = 0;
  for (std::size_t a = 0; a < net.num_atoms(); ++a) {
    num_preds = std::max<std::size_t>(num_preds, index(net.atom_pred(make_id<AtomId>(a))) + 1);
  }
  for (PredId p : query) num_preds = std::max<std::size_t>(num_preds, index(p) + 1);
  std::vector<std::uint8_t> var_pred(num_preds, method == LearnMethod::Dpll ? 0 : 1);
  if (method == LearnMethod::Dpll) {
    for (PredId p : query) var_pred[index(p)] = 1;
  }
  const std::vector<PllVariable> vars = make_variables(g, method != LearnMethod::Pll, var_pred);

  std::vector<std::uint8_t> state = g.truth;
  std::vector<std::uint32_t> feats;
  std::vector<std::uint8_t> base_sat;
  std::vector<double> delta;  // by formula, sparse use through `touched`
  std::vector<std::uint32_t> touched;
  for (const PllVariable& v : vars) {
    feats.clear();
    for (std::uint32_t a : v.atoms) {
      for (std::uint32_t c : net.atom_clauses(make_id<AtomId>(a))) {
        feats.push_back(net.clause_feature(c));
      }
    }
    std::sort(feats.begin(), feats.end());
    feats.erase(std::unique(feats.begin(), feats.end()), feats.end());
    base_sat.resize(feats.size());
    for (std::size_t i = 0; i < feats.size(); ++i) {
      base_sat[i] = feature_satisfied(net, feats[i], state) ? 1 : 0;
    }
    const std::size_t alts_before = alt_begin_.size();
    for (const std::vector<std::uint8_t>& val : v.values) {
      for (std::size_t j = 0; j < v.atoms.size(); ++j) state[v.atoms[j]] = val[j];
      bool possible = true;
      touched.clear();
      for (std::size_t i = 0; i < feats.size() && possible; ++i) {
        const bool sat = feature_satisfied(net, feats[i], state);
        if (sat == (base_sat[i] != 0)) continue;
        const GroundFeature& feat = net.feature(feats[i]);
        if (feat.hard) {
          possible = sat;  // becoming violated: impossible (the world satisfies every hard one)
          continue;
        }
        const std::uint32_t formula = g.feature_formula[feats[i]];
        if (delta.size() <= formula) delta.resize(formula + 1, 0.0);
        if (delta[formula] == 0.0) touched.push_back(formula);
        delta[formula] += sat ? 1.0 : -1.0;
      }
      for (std::size_t j = 0; j < v.atoms.size(); ++j) state[v.atoms[j]] = g.truth[v.atoms[j]];
      if (possible) {
        for (std::uint32_t f : touched) {
          if (delta[f] != 0.0) {
            entry_formula_.push_back(f);
            entry_delta_.push_back(delta[f]);
          }
        }
        alt_begin_.push_back(static_cast<std::uint32_t>(entry_formula_.size()));
      }
      for (std::uint32_t f : touched) delta[f] = 0.0;
    }
    if (alt_begin_.size() > alts_before) {
      var_begin_.push_back(static_cast<std::uint32_t>(alt_begin_.size() - 1));
    }
  }
}

double PllTerms::evaluate(std::span<const double> weights, std::span<double> grad) const {
  double total = 0;
  std::vector<double> s;
  for (std::size_t v = 0; v + 1 < var_begin_.size(); ++v) {
    const std::uint32_t a0 = var_begin_[v], a1 = var_begin_[v + 1];
    s.assign(a1 - a0, 0.0);
    double m = 0;  // the world's own value has score 0
    for (std::uint32_t a = a0; a < a1; ++a) {
      double x = 0;
      for (std::uint32_t e = alt_begin_[a]; e < alt_begin_[a + 1]; ++e) {
        x += weights[entry_formula_[e]] * entry_delta_[e];
      }
      s[a - a0] = x;
      m = std::max(m, x);
    }
    double z = std::exp(-m);
    for (double x : s) z += std::exp(x - m);
    total += m + std::log(z);
    for (std::uint32_t a = a0; a < a1; ++a) {
      const double p = std::exp(s[a - a0] - m) / z;
      if (p == 0) continue;
      for (std::uint32_t e = alt_begin_[a]; e < alt_begin_[a + 1]; ++e) {
        grad[entry_formula_[e]] += p * entry_delta_[e];
      }
    }
  }
  return total;
}

}  // namespace ksmc::engine::learn_detail
