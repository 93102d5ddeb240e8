#include "engine/infer/tie_groups.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace ksmc::engine::infer_detail {
namespace {

constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;

// A hard clause of two literals on different atoms a < b, as (a, b, negated a, negated b).
std::uint64_t pair_key(std::uint32_t a, std::uint32_t b, bool na, bool nb) {
  return (static_cast<std::uint64_t>(a) << 33) | (static_cast<std::uint64_t>(b) << 2) |
         (na ? 2u : 0u) | (nb ? 1u : 0u);
}

// Per atom: 1 when it is in `movable` and outside every mutex block.
std::vector<std::uint8_t> movable_outside_blocks(const GroundNetwork& net,
                                                 std::span<const std::uint32_t> movable) {
  std::vector<std::uint8_t> ok(net.num_atoms(), 0);
  for (std::uint32_t a : movable) {
    if (net.atom_block(make_id<AtomId>(a)) == GroundNetwork::kNoBlock) ok[a] = 1;
  }
  return ok;
}

// visit(key, clause) for every two-literal clause of two different atoms with ok[atom] != 0, of
// the hard features of `features` and, with_soft, of their positive-weight soft ones.
template <typename Visit>
void for_each_tie_clause(const GroundNetwork& net, std::span<const std::uint32_t> features,
                         const std::vector<std::uint8_t>& ok, bool with_soft, Visit&& visit) {
  for (std::uint32_t f : features) {
    const GroundFeature& feat = net.feature(f);
    if (!feat.hard && !(with_soft && feat.weight > 0)) continue;
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
      auto lits = net.clause(c);
      if (lits.size() != 2) continue;
      Literal x = lits[0], y = lits[1];
      if (index(x.atom()) == index(y.atom())) continue;
      if (index(x.atom()) > index(y.atom())) std::swap(x, y);
      if (ok[index(x.atom())] == 0 || ok[index(y.atom())] == 0) continue;
      visit(pair_key(index(x.atom()), index(y.atom()), x.negated(), y.negated()), c);
    }
  }
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

TieGroups find_tie_groups(const GroundNetwork& net, std::span<const std::uint32_t> features,
                          std::span<const std::uint32_t> movable, bool with_soft) {
  TieGroups out;
  const std::vector<std::uint8_t> ok = movable_outside_blocks(net, movable);
  std::vector<std::uint64_t> pairs;
  for_each_tie_clause(net, features, ok, with_soft,
                      [&](std::uint64_t k, std::uint32_t) { pairs.push_back(k); });
  if (pairs.empty()) return out;
  const std::unordered_set<std::uint64_t> present(pairs.begin(), pairs.end());
  UnionFind uf(net.num_atoms());
  bool any = false;
  for (std::uint64_t k : pairs) {
    // The mirror clause (both literals negated) ties the two atoms.
    if (present.count(k ^ 3u) == 0) continue;
    uf.unite(static_cast<std::uint32_t>(k >> 33),
             static_cast<std::uint32_t>((k >> 2) & 0x7FFFFFFFu));
    any = true;
  }
  if (!any) return out;
  // Groups of two or more, numbered in order of their smallest atom.
  std::vector<std::uint32_t> count(net.num_atoms(), 0);
  for (std::uint32_t a : movable) {
    if (ok[a] != 0) ++count[uf.find(a)];
  }
  out.group_of.assign(net.num_atoms(), TieGroups::kNoGroup);
  std::vector<std::uint32_t> root_group(net.num_atoms(), TieGroups::kNoGroup);
  std::vector<std::vector<std::uint32_t>> lists;
  std::vector<std::uint32_t> sorted(movable.begin(), movable.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t a : sorted) {
    if (ok[a] == 0) continue;
    const std::uint32_t r = uf.find(a);
    if (count[r] < 2) continue;
    if (root_group[r] == TieGroups::kNoGroup) {
      root_group[r] = static_cast<std::uint32_t>(lists.size());
      lists.emplace_back();
    }
    out.group_of[a] = root_group[r];
    lists[root_group[r]].push_back(a);
  }
  out.begin.push_back(0);
  for (const auto& l : lists) {
    out.members.insert(out.members.end(), l.begin(), l.end());
    out.begin.push_back(static_cast<std::uint32_t>(out.members.size()));
  }
  return out;
}

std::vector<MirrorPair> find_mirror_pairs(const GroundNetwork& net,
                                          std::span<const std::uint32_t> features,
                                          std::span<const std::uint32_t> movable) {
  // The two-literal clauses of movable atoms outside blocks, keyed by their atoms and signs, hard
  // and positive-weight soft (MC-SAT never enforces the others). A sorted vector rather than a
  // hash map: 16 B a clause, built once (issue 18: the map was 14 MB of the peak at 32,000 people
  // of the synthetic smokers).
  const std::vector<std::uint8_t> ok = movable_outside_blocks(net, movable);
  auto for_each_binary = [&](auto&& visit) { for_each_tie_clause(net, features, ok, true, visit); };
  std::size_t count = 0;
  for_each_binary([&](std::uint64_t, std::uint32_t) { ++count; });
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  keyed.reserve(count);
  for_each_binary([&](std::uint64_t k, std::uint32_t c) { keyed.emplace_back(k, c); });
  // By key, and among equal keys in the order met: a key's partner is the first clause met.
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<MirrorPair> out;
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const auto [k, c] = keyed[i];
    if ((k & 2u) != 0) continue;  // each pair once: from the clause whose first literal is positive
    const std::uint64_t mirror = k ^ 3u;
    auto it = std::lower_bound(keyed.begin(), keyed.end(), mirror,
                               [](const auto& e, std::uint64_t key) { return e.first < key; });
    if (it == keyed.end() || it->first != mirror) continue;
    out.push_back({c, it->second, static_cast<std::uint32_t>(k >> 33),
                   static_cast<std::uint32_t>((k >> 2) & 0x7FFFFFFFu)});
  }
  // In the order of the clauses met (the samplers' random streams follow this order).
  std::stable_sort(out.begin(), out.end(),
                   [](const MirrorPair& l, const MirrorPair& r) { return l.c1 < r.c1; });
  return out;
}

SliceTies::SliceTies(std::size_t num_atoms)
    : parent_(num_atoms, kNoParent), slot_(num_atoms, TieGroups::kNoGroup) {
  groups_.group_of.assign(num_atoms, TieGroups::kNoGroup);
  groups_.begin.assign(1, 0);
}

void SliceTies::reset() {
  for (std::uint32_t a : touched_) {
    parent_[a] = kNoParent;
    slot_[a] = TieGroups::kNoGroup;
    groups_.group_of[a] = TieGroups::kNoGroup;
  }
  touched_.clear();
  groups_.members.clear();
  groups_.begin.assign(1, 0);
}

std::uint32_t SliceTies::find(std::uint32_t x) {
  if (parent_[x] == kNoParent) {
    parent_[x] = x;
    touched_.push_back(x);
  }
  while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
  return x;
}

void SliceTies::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a != b) parent_[std::max(a, b)] = std::min(a, b);
}

void SliceTies::collect() {
  // Group numbers in order of first appearance; members in that order too.
  std::vector<std::uint32_t>& begin = groups_.begin;
  std::uint32_t ngroups = 0;
  for (std::uint32_t a : touched_) {
    const std::uint32_t r = find(a);
    if (slot_[r] == TieGroups::kNoGroup) slot_[r] = ngroups++;
  }
  begin.assign(ngroups + 1, 0);
  for (std::uint32_t a : touched_) ++begin[slot_[find(a)] + 1];
  for (std::uint32_t g = 0; g < ngroups; ++g) begin[g + 1] += begin[g];
  groups_.members.resize(touched_.size());
  std::vector<std::uint32_t>& fill = fill_;
  fill.assign(begin.begin(), begin.end() - 1);
  for (std::uint32_t a : touched_) {
    const std::uint32_t g = slot_[find(a)];
    groups_.members[fill[g]++] = a;
    groups_.group_of[a] = g;
  }
}

}  // namespace ksmc::engine::infer_detail
