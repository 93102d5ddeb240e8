#include "engine/ground/atom_table.hpp"

#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace ksmc::engine::detail {

namespace {
/// A predicate with at most this many possible atoms gets a dense state array (4 bytes each).
constexpr std::uint64_t kDenseLimit = std::uint64_t{1} << 22;
/// Bound on all dense arrays of one run together (entries); past it, hash maps.
constexpr std::uint64_t kDenseBudget = std::uint64_t{1} << 25;
/// Dense arrays of up to this many atoms are always taken (256 kB).
constexpr std::uint64_t kAlwaysDense = std::uint64_t{1} << 16;
/// A closed-world predicate (no atom is created in grounding: its states are its evidence)
/// above kAlwaysDense gets a dense array only when its evidence fills at least one entry in
/// this many. Its evidence spread over a sparse array touches nearly every page of it: the
/// Friends of 2,000 synthetic smokers (20,000 of 4 M atoms) made 16 MB resident of the 30 MB
/// of the whole run (issue 18, memory per ground clause).
constexpr std::uint64_t kSparseFill = 64;
}  // namespace

ModelAtoms::ModelAtoms(const Model& model) : model_(&model) {
  const std::size_t nconst = model.constants.size();
  positions_.resize(model.types.size());
  for (std::size_t t = 0; t < model.types.size(); ++t) {
    auto& pos = positions_[t];
    pos.assign(nconst, kNoPosition);
    const auto& dom = model.types[t].domain;
    for (std::size_t i = 0; i < dom.size(); ++i) {
      if (index(dom[i]) >= pos.size()) pos.resize(index(dom[i]) + 1, kNoPosition);
      pos[index(dom[i])] = static_cast<std::uint32_t>(i);
    }
  }
  const std::size_t npred = model.predicates.size();
  strides_.resize(npred);
  num_atoms_.assign(npred, 0);
  overflow_.assign(npred, 0);
  for (std::size_t p = 0; p < npred; ++p) {
    const PredicateInfo& info = model.predicates[p];
    auto& strides = strides_[p];
    strides.assign(info.arity(), 0);
    std::uint64_t n = 1;
    // Last argument varies fastest, so keys enumerate atoms in lexicographic domain order.
    for (std::size_t i = info.arity(); i-- > 0;) {
      strides[i] = n;
      const std::uint64_t d = model.type(info.arg_types[i]).domain.size();
      if (d != 0 && n > std::numeric_limits<std::uint64_t>::max() / d) {
        overflow_[p] = 1;
        n = 0;
        break;
      }
      n *= d;
    }
    num_atoms_[p] = overflow_[p] != 0 ? 0 : n;
  }
}

std::uint64_t ModelAtoms::key(PredId p, std::span<const ConstId> args) const {
  const PredicateInfo& info = model_->predicate(p);
  std::uint64_t k = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::uint32_t pos = position(info.arg_types[i], args[i]);
    if (pos == kNoPosition) {
      throw std::logic_error("grounder: constant " + model_->constants.name(args[i]) +
                             " is not in the domain of argument " + std::to_string(i + 1) + " of " +
                             info.name);
    }
    k += pos * strides_[index(p)][i];
  }
  return k;
}

std::uint64_t ModelAtoms::key(PredId p, const std::vector<Term>& terms, const Binding& b) const {
  const PredicateInfo& info = model_->predicate(p);
  std::uint64_t k = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const Term& t = terms[i];
    const std::uint32_t c = t.kind == Term::Kind::Constant ? t.id : b[t.id];
    const std::uint32_t pos = position(info.arg_types[i], make_id<ConstId>(c));
    if (pos == kNoPosition) {
      throw std::logic_error("grounder: constant " + model_->constants.name(make_id<ConstId>(c)) +
                             " is not in the domain of argument " + std::to_string(i + 1) + " of " +
                             info.name);
    }
    k += pos * strides_[index(p)][i];
  }
  return k;
}

void ModelAtoms::args_of(PredId p, std::uint64_t key, std::vector<ConstId>& out) const {
  const PredicateInfo& info = model_->predicate(p);
  out.resize(info.arity());
  for (std::size_t i = 0; i < info.arity(); ++i) {
    const std::uint64_t s = strides_[index(p)][i];
    const std::uint64_t pos = key / s;
    key -= pos * s;
    out[i] = model_->type(info.arg_types[i]).domain[pos];
  }
}

AtomTable::AtomTable(const ModelAtoms& atoms, std::vector<std::uint8_t> closed_world,
                     std::span<const std::uint64_t> evidence_atoms)
    : atoms_(&atoms), closed_world_(std::move(closed_world)) {
  const std::size_t npred = atoms.model().predicates.size();
  stores_.resize(npred);
  explicit_.resize(npred);
  std::uint64_t budget = kDenseBudget;
  for (std::size_t p = 0; p < npred; ++p) {
    const PredId pid = make_id<PredId>(p);
    const std::uint64_t n = atoms.num_atoms(pid);
    const bool sparse_evidence = closed_world_[p] != 0 && p < evidence_atoms.size() &&
                                 n > kAlwaysDense && evidence_atoms[p] * kSparseFill < n;
    if (!atoms.overflows(pid) && n > 0 && n <= kDenseLimit && n <= budget && !sparse_evidence) {
      static_assert(kStateDefault == 0, "dense stores are zero-initialised by calloc");
      auto* mem = static_cast<std::uint32_t*>(std::calloc(n, sizeof(std::uint32_t)));
      if (mem == nullptr) throw std::bad_alloc();
      stores_[p].dense.reset(mem);
      budget -= n;
    }
    if (p < evidence_atoms.size()) {
      // The evidence's keys and states, stored without growing step by step.
      explicit_[p].reserve(evidence_atoms[p]);
      if (!stores_[p].dense) stores_[p].sparse.reserve(evidence_atoms[p]);
    }
  }
}

}  // namespace ksmc::engine::detail
