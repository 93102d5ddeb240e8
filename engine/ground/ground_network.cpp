#include "engine/ground/ground_network.hpp"

#include <algorithm>
#include <numeric>

namespace ksmc::engine {

AtomId GroundNetwork::add_atom(PredId pred, std::span<const ConstId> args, bool query) {
  AtomId id = make_id<AtomId>(atom_pred_.size());
  atom_pred_.push_back(pred);
  atom_args_.insert(atom_args_.end(), args.begin(), args.end());
  atom_arg_begin_.push_back(static_cast<std::uint32_t>(atom_args_.size()));
  atom_is_query_.push_back(query ? 1 : 0);
  atom_block_.push_back(kNoBlock);
  return id;
}

std::uint32_t GroundNetwork::add_feature(double weight, bool hard, bool negated,
                                         std::uint32_t source,
                                         const std::vector<std::vector<Literal>>& clauses) {
  auto f = static_cast<std::uint32_t>(features_.size());
  GroundFeature feat;
  feat.weight = weight;
  feat.hard = hard;
  feat.negated = negated;
  feat.source = source;
  feat.clause_begin = static_cast<std::uint32_t>(num_clauses());
  for (const auto& c : clauses) {
    literals_.insert(literals_.end(), c.begin(), c.end());
    clause_begin_.push_back(static_cast<std::uint32_t>(literals_.size()));
    clause_feature_.push_back(f);
  }
  feat.clause_end = static_cast<std::uint32_t>(num_clauses());
  features_.push_back(feat);
  return f;
}

std::uint32_t GroundNetwork::add_feature_flat(double weight, bool hard, bool negated,
                                              std::uint32_t source,
                                              std::span<const Literal> literals,
                                              std::span<const std::uint32_t> ends) {
  auto f = static_cast<std::uint32_t>(features_.size());
  GroundFeature feat;
  feat.weight = weight;
  feat.hard = hard;
  feat.negated = negated;
  feat.source = source;
  feat.clause_begin = static_cast<std::uint32_t>(num_clauses());
  const auto base = static_cast<std::uint32_t>(literals_.size());
  literals_.insert(literals_.end(), literals.begin(), literals.end());
  for (std::uint32_t e : ends) {
    clause_begin_.push_back(base + e);
    clause_feature_.push_back(f);
  }
  feat.clause_end = static_cast<std::uint32_t>(num_clauses());
  features_.push_back(feat);
  return f;
}

void GroundNetwork::add_block(std::span<const AtomId> atoms, bool exactly_one) {
  MutexBlock b;
  b.atom_begin = static_cast<std::uint32_t>(block_atoms_.size());
  block_atoms_.insert(block_atoms_.end(), atoms.begin(), atoms.end());
  b.atom_end = static_cast<std::uint32_t>(block_atoms_.size());
  b.exactly_one = exactly_one;
  auto id = static_cast<std::uint32_t>(blocks_.size());
  for (AtomId a : atoms) atom_block_[index(a)] = id;
  blocks_.push_back(b);
}

namespace {
// Union-find with path halving, for components.
struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
}  // namespace

void GroundNetwork::finalize() {
  const std::size_t n = num_atoms();
  // Occurrence lists (counting sort by atom).
  occ_begin_.assign(n + 1, 0);
  for (std::size_t c = 0; c < num_clauses(); ++c) {
    for (Literal l : clause(c)) ++occ_begin_[index(l.atom()) + 1];
  }
  std::partial_sum(occ_begin_.begin(), occ_begin_.end(), occ_begin_.begin());
  occ_.assign(occ_begin_.back(), 0);
  std::vector<std::uint32_t> fill(occ_begin_.begin(), occ_begin_.end() - 1);
  for (std::size_t c = 0; c < num_clauses(); ++c) {
    for (Literal l : clause(c)) occ_[fill[index(l.atom())]++] = static_cast<std::uint32_t>(c);
  }

  // Components: atoms joined by shared features and by blocks.
  UnionFind uf(n);
  for (const GroundFeature& f : features_) {
    std::uint32_t first = 0xFFFFFFFFu;
    for (std::uint32_t c = f.clause_begin; c < f.clause_end; ++c) {
      for (Literal l : clause(c)) {
        if (first == 0xFFFFFFFFu) {
          first = index(l.atom());
        } else {
          uf.unite(first, index(l.atom()));
        }
      }
    }
  }
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    auto atoms = block_atoms(b);
    for (std::size_t i = 1; i < atoms.size(); ++i) uf.unite(index(atoms[0]), index(atoms[i]));
  }
  // Number components in order of their smallest atom.
  atom_component_.assign(n, 0);
  std::vector<std::uint32_t> root_to_comp(n, 0xFFFFFFFFu);
  std::uint32_t ncomp = 0;
  for (std::size_t a = 0; a < n; ++a) {
    std::uint32_t r = uf.find(static_cast<std::uint32_t>(a));
    if (root_to_comp[r] == 0xFFFFFFFFu) root_to_comp[r] = ncomp++;
    atom_component_[a] = root_to_comp[r];
  }
  component_begin_.assign(ncomp + 1, 0);
  for (std::size_t a = 0; a < n; ++a) ++component_begin_[atom_component_[a] + 1];
  std::partial_sum(component_begin_.begin(), component_begin_.end(), component_begin_.begin());
  component_atoms_.assign(n, AtomId{});
  fill.assign(component_begin_.begin(), component_begin_.end() - 1);
  for (std::size_t a = 0; a < n; ++a) {
    component_atoms_[fill[atom_component_[a]]++] = make_id<AtomId>(a);
  }
  // Features per component (a feature with no literal belongs to none).
  component_feature_begin_.assign(ncomp + 1, 0);
  std::vector<std::uint32_t> feature_comp(features_.size(), 0xFFFFFFFFu);
  for (std::size_t f = 0; f < features_.size(); ++f) {
    const GroundFeature& feat = features_[f];
    for (std::uint32_t c = feat.clause_begin; c < feat.clause_end; ++c) {
      auto lits = clause(c);
      if (!lits.empty()) {
        feature_comp[f] = atom_component_[index(lits[0].atom())];
        break;
      }
    }
    if (feature_comp[f] != 0xFFFFFFFFu) ++component_feature_begin_[feature_comp[f] + 1];
  }
  std::partial_sum(component_feature_begin_.begin(), component_feature_begin_.end(),
                   component_feature_begin_.begin());
  component_features_.assign(component_feature_begin_.back(), 0);
  fill.assign(component_feature_begin_.begin(), component_feature_begin_.end() - 1);
  for (std::size_t f = 0; f < features_.size(); ++f) {
    if (feature_comp[f] != 0xFFFFFFFFu) {
      component_features_[fill[feature_comp[f]]++] = static_cast<std::uint32_t>(f);
    }
  }
}

}  // namespace ksmc::engine
