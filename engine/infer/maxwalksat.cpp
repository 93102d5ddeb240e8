// MAP by MaxWalkSAT (Kautz, Selman & Jiang 1997) over ground features, with tabu and noise;
// mutex blocks are moved as blocks. Hard features count as violations of weight
// (sum of soft weights + 1) in the search and are reported separately.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "engine/infer/hard_init.hpp"
#include "engine/infer/inference.hpp"
#include "engine/infer/rng.hpp"
#include "engine/infer/sample_sat.hpp"
#include "engine/infer/tie_groups.hpp"
#include "engine/infer/world_state.hpp"

namespace ksmc::engine {
namespace {

using namespace infer_detail;

// Two flips at most: a block swap turns the old atom off first.
Move literal_move(const GroundNetwork& net, const WorldState& st, Literal l, Rng& rng) {
  const std::uint32_t x = index(l.atom());
  const std::uint32_t b = net.atom_block(l.atom());
  if (b == GroundNetwork::kNoBlock) return {x, kNone};
  const std::uint32_t t = st.block_true(b);
  if (!l.negated()) return t == kNone ? Move{x, kNone} : Move{t, x};
  if (!net.block(b).exactly_one) return {x, kNone};
  auto atoms = net.block_atoms(b);
  if (atoms.size() < 2) return {};
  std::uint32_t y = index(atoms[rng.below(static_cast<std::uint32_t>(atoms.size() - 1))]);
  if (y == x) y = index(atoms.back());
  return {x, y};
}

void apply(WorldState& st, const Move& m) {
  st.flip(m.first);
  if (m.second != kNone) st.flip(m.second);
}

struct Cost {
  std::uint64_t hard = 0;
  double soft = 0;
  [[nodiscard]] bool better_than(const Cost& o) const {
    return hard != o.hard ? hard < o.hard : soft < o.soft - 1e-12;
  }
};

Cost cost_of(const WorldState& st) {
  return {st.hard_violations(), std::max(0.0, st.total_soft_weight() - st.score())};
}

// Local-search polish of a MaxWalkSAT state: single atoms outside blocks, and tie groups as a
// whole (engine/infer/tie_groups.hpp), are flipped while a flip lowers the cost, or keeps it and
// turns a true atom false, never adding a hard violation. MaxWalkSAT stops at its best state,
// where atoms that no weight supports may be left true; after the polish no single flip (or
// group flip) improves the state and no true atom is without support. Each flip lowers (cost,
// number of true atoms) lexicographically, so this ends. Returns the number of flips.
std::uint64_t polish(WorldState& st, std::span<const std::uint32_t> atoms, const TieGroups& ties) {
  const GroundNetwork& net = st.net();
  constexpr double kEps = 1e-9;
  std::uint64_t flips = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::uint32_t a : atoms) {
      if (net.atom_block(make_id<AtomId>(a)) != GroundNetwork::kNoBlock) continue;
      if (!ties.group_of.empty() && ties.group_of[a] != TieGroups::kNoGroup) continue;
      double ds = 0;
      std::int64_t dh = 0;
      st.flip_delta(a, ds, dh);
      if (dh > 0) continue;
      if (dh < 0 || ds > kEps || (ds >= -kEps && st.value(a))) {
        st.flip(a);
        ++flips;
        changed = true;
      }
    }
    for (std::uint32_t g = 0; g < ties.size(); ++g) {
      auto group = ties.group(g);
      const double s0 = st.score();
      const std::uint64_t h0 = st.hard_violations();
      const bool was_true = st.value(group.front());
      for (std::uint32_t a : group) st.flip(a);
      const double ds = st.score() - s0;
      const std::uint64_t h1 = st.hard_violations();
      if (h1 < h0 || (h1 == h0 && (ds > kEps || (ds >= -kEps && was_true)))) {
        flips += group.size();
        changed = true;
        continue;
      }
      for (auto it = group.rbegin(); it != group.rend(); ++it) st.flip(*it);
    }
  }
  return flips;
}

}  // namespace

StateCost evaluate_state(const GroundNetwork& net, const std::vector<std::uint8_t>& state) {
  if (state.size() != net.num_atoms()) {
    throw InferenceError("evaluate_state: state has " + std::to_string(state.size()) +
                         " values, the network " + std::to_string(net.num_atoms()) + " atoms");
  }
  WorldState st(net);
  st.assign(state);
  return {std::max(0.0, st.total_soft_weight() - st.score()), st.hard_violations()};
}

MapResult infer_map(const GroundNetwork& net, const MaxWalkSatOptions& options) {
  if (std::string err = options.validate(); !err.empty()) {
    throw InferenceError("invalid MaxWalkSAT options: " + err);
  }
  if (net.evidence_violates_hard()) {
    throw InferenceError("the evidence violates a hard formula: " + net.hard_violation());
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  MapResult result;
  WorldState st(net);
  const double hard_weight = st.total_soft_weight() + 1.0;
  std::vector<std::uint32_t> atoms, features;
  for (std::size_t c = 0; c < net.num_components(); ++c) {
    if (net.component_features(c).empty()) continue;
    for (AtomId a : net.component_atoms(c)) atoms.push_back(index(a));
    for (std::uint32_t f : net.component_features(c)) features.push_back(f);
  }
  const HardPropagation prop = propagate_hard(net, features);
  std::vector<std::uint8_t> best = st.values();
  Cost best_cost = cost_of(st);
  std::vector<std::uint64_t> last_flip(net.num_atoms(), 0);
  bool stop = false;
  for (std::uint32_t t = 0; t < options.tries && !stop && best_cost.hard + best_cost.soft > 0;
       ++t) {
    Rng rng(derive_seed(options.seed, t));
    {
      SatState sat(net);
      try {
        HardInitOptions init;
        init.cancel = options.cancel;
        init.max_seconds = options.max_seconds;
        if (prop.conflict()) throw conflict_error(net, prop);
        init_hard_satisfying(sat, net, rng, atoms, features, prop, init);
      } catch (const InferenceError&) {
        // No hard-satisfying start found: search from the random state anyway and report the
        // remaining hard violations.
      }
      st.assign(sat.values());
    }
    std::fill(last_flip.begin(), last_flip.end(), 0);
    if (cost_of(st).better_than(best_cost) || t == 0) {
      best = st.values();
      best_cost = cost_of(st);
    }
    for (std::uint64_t i = 1; i <= options.max_flips; ++i) {
      auto violated = st.violated_features();
      if (violated.empty()) break;
      if ((i & 1023u) == 0) {
        if ((options.cancel != nullptr && options.cancel->load()) ||
            (options.max_seconds > 0 &&
             std::chrono::duration<double>(Clock::now() - t0).count() > options.max_seconds)) {
          stop = true;
          result.stopped_early = true;
          break;
        }
      }
      // A random violated feature, then a random false clause of it.
      const std::uint32_t f = violated[rng.below(static_cast<std::uint32_t>(violated.size()))];
      const GroundFeature& feat = net.feature(f);
      std::uint32_t clause = kNone, seen = 0;
      for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
        if (st.clause_true_literals(c) == 0 && rng.below(++seen) == 0) clause = c;
      }
      if (clause == kNone) continue;
      auto lits = net.clause(clause);
      if (lits.empty()) continue;  // an empty clause cannot be repaired
      Move pick;
      if (rng.chance(options.noise)) {
        pick = literal_move(net, st, lits[rng.below(static_cast<std::uint32_t>(lits.size()))], rng);
      } else {
        double best_delta = std::numeric_limits<double>::infinity();
        std::uint32_t ties = 0;
        const Cost now = cost_of(st);
        const double now_obj = hard_weight * static_cast<double>(now.hard) + now.soft;
        for (Literal l : lits) {
          Move m = literal_move(net, st, l, rng);
          if (m.empty()) continue;
          apply(st, m);
          Cost c = cost_of(st);
          double delta = hard_weight * static_cast<double>(c.hard) + c.soft - now_obj;
          apply(st, {m.second == kNone ? m.first : m.second, m.second == kNone ? kNone : m.first});
          const bool tabu =
              options.tabu > 0 && last_flip[m.first] > 0 && i - last_flip[m.first] <= options.tabu;
          if (tabu && !c.better_than(best_cost)) continue;  // aspiration: tabu unless a new best
          if (delta < best_delta - 1e-12) {
            best_delta = delta;
            pick = m;
            ties = 1;
          } else if (std::abs(delta - best_delta) <= 1e-12 && rng.below(++ties) == 0) {
            pick = m;
          }
        }
      }
      if (pick.empty()) continue;
      apply(st, pick);
      ++result.flips;
      last_flip[pick.first] = i;
      if (pick.second != kNone) last_flip[pick.second] = i;
      Cost c = cost_of(st);
      if (c.better_than(best_cost)) {
        best_cost = c;
        best = st.values();
        if (c.hard == 0 && c.soft <= 0) break;
      }
    }
  }
  if (options.polish &&
      !(result.stopped_early && options.cancel != nullptr && options.cancel->load())) {
    std::vector<std::uint32_t> open;
    for (std::uint32_t a : atoms) {
      if (prop.fixed.empty() || prop.fixed[a] == HardPropagation::kOpen) open.push_back(a);
    }
    st.assign(best);
    result.polish_flips = polish(st, open, find_tie_groups(net, features, open));
    best = st.values();
  }
  StateCost exact = evaluate_state(net, best);
  result.state = std::move(best);
  result.cost = exact.cost;
  result.hard_violations = exact.hard_violations;
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  result.message = "MaxWalkSAT: " + std::to_string(result.flips) + " flips";
  if (result.stopped_early) {
    result.message +=
        "; stopped early (" +
        std::string(options.cancel != nullptr && options.cancel->load() ? "cancelled"
                                                                        : "time bound") +
        ")";
  }
  if (result.polish_flips > 0) {
    result.message += "; local-search polish: " + std::to_string(result.polish_flips) + " flips";
  }
  if (result.hard_violations > 0) {
    result.message += "; " + std::to_string(result.hard_violations) +
                      " hard ground formula(s) violated in the best state found";
  }
  return result;
}

}  // namespace ksmc::engine
