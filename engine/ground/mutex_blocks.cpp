// Mutex blocks: predicate arguments marked `!` (exactly one) or `?` (at most one) split the
// predicate's atoms into blocks, one per assignment of the other arguments; with several marked
// arguments a block runs over all their combinations (Alchemy's semantics).
#include <algorithm>
#include <optional>
#include <string>
#include <unordered_set>
#include <utility>

#include "engine/ground/ground_run.hpp"

namespace ksmc::engine::detail {

namespace {

/// The marked arguments of p (empty when none). Several marked arguments form one block per
/// assignment of the unmarked ones, as in Alchemy (zzcreateBlocks); mixing `!` and `?` in one
/// predicate is an error (nullopt).
std::optional<std::vector<std::size_t>> mutex_args(GroundRun& run, PredId p) {
  const PredicateInfo& info = run.model.predicate(p);
  std::vector<std::size_t> args;
  for (std::size_t a = 0; a < info.arity(); ++a) {
    if (info.arg_constraints[a] == ArgConstraint::None) continue;
    if (!args.empty() && info.arg_constraints[a] != info.arg_constraints[args.front()]) {
      run.diags.error(info.decl,
                      "not supported yet: predicate " + info.name + " mixes `!` and `?` arguments");
      return std::nullopt;
    }
    args.push_back(a);
  }
  return args;
}

/// The atom keys of a predicate are sum(arg_i * stride_i); a block fixes the unmarked
/// arguments and runs over every combination of the marked ones.
struct BlockShape {
  std::vector<std::uint64_t> stride, dom;            ///< marked arguments
  std::vector<std::uint64_t> free_stride, free_dom;  ///< unmarked arguments
  std::uint64_t size = 1;                            ///< atoms per block (product of dom)
  std::uint64_t blocks = 1;                          ///< number of blocks (product of free_dom)
  [[nodiscard]] std::uint64_t base_of(std::uint64_t key) const {
    for (std::size_t i = 0; i < stride.size(); ++i) key -= ((key / stride[i]) % dom[i]) * stride[i];
    return key;
  }
  /// Key of the j-th atom (0 <= j < size) of the block at `base`.
  [[nodiscard]] std::uint64_t member(std::uint64_t base, std::uint64_t j) const {
    for (std::size_t i = stride.size(); i-- > 0;) {
      base += (j % dom[i]) * stride[i];
      j /= dom[i];
    }
    return base;
  }
  [[nodiscard]] std::uint64_t num_blocks() const { return size == 0 ? 0 : blocks; }
  /// Base key of block number b (0 <= b < num_blocks()).
  [[nodiscard]] std::uint64_t base(std::uint64_t b) const {
    std::uint64_t key = 0;
    for (std::size_t i = free_stride.size(); i-- > 0;) {
      key += (b % free_dom[i]) * free_stride[i];
      b /= free_dom[i];
    }
    return key;
  }
};

BlockShape shape_of(const GroundRun& run, PredId p, const std::vector<std::size_t>& marked) {
  BlockShape s;
  const PredicateInfo& info = run.model.predicate(p);
  for (std::size_t a = 0; a < info.arity(); ++a) {
    const std::uint64_t stride = run.table.atoms().stride(p, a);
    const std::uint64_t dom = run.model.type(info.arg_types[a]).domain.size();
    if (std::find(marked.begin(), marked.end(), a) != marked.end()) {
      s.stride.push_back(stride);
      s.dom.push_back(dom);
      s.size *= dom;
    } else {
      s.free_stride.push_back(stride);
      s.free_dom.push_back(dom);
      s.blocks *= dom;
    }
  }
  // An empty domain anywhere leaves the predicate without atoms.
  if (run.table.atoms().num_atoms(p) == 0) s.size = 0;
  return s;
}

/// "P(A,_)": the block of `base` with the marked arguments shown as `_`.
std::string block_text(const GroundRun& run, PredId p, const std::vector<std::size_t>& marked,
                       std::uint64_t base) {
  std::vector<ConstId> args;
  run.table.atoms().args_of(p, base, args);
  std::string s = run.model.predicate(p).name + "(";
  for (std::size_t a = 0; a < args.size(); ++a) {
    if (a > 0) s += ',';
    s += std::find(marked.begin(), marked.end(), a) != marked.end()
             ? std::string("_")
             : run.model.constants.name(args[a]);
  }
  return s + ")";
}

}  // namespace

bool fix_mutex_blocks(GroundRun& run) {
  bool ok = true;
  for (std::size_t pi = 0; pi < run.model.predicates.size(); ++pi) {
    const PredId p = make_id<PredId>(pi);
    const PredicateInfo& info = run.model.predicate(p);
    if (!info.has_mutex()) continue;
    const auto marked = mutex_args(run, p);
    if (!marked) {
      ok = false;
      continue;
    }
    const std::vector<std::size_t>& arg = *marked;
    const BlockShape shape = shape_of(run, p, arg);
    if (shape.size == 0) continue;
    const bool exactly = info.arg_constraints[arg.front()] == ArgConstraint::ExactlyOne;
    const bool closed = run.table.closed_world(p);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> group;  // (base, key)
    for (std::uint64_t k : run.table.explicit_keys(p)) group.emplace_back(shape.base_of(k), k);
    std::sort(group.begin(), group.end());
    group.erase(std::unique(group.begin(), group.end()), group.end());
    std::unordered_set<std::uint64_t> covered;  // blocks that have a true or unknown atom
    for (std::size_t i = 0; i < group.size();) {
      std::size_t j = i;
      std::vector<std::uint64_t> trues;
      std::size_t unknown = 0, falses = 0;
      std::uint64_t last_false = 0;
      for (; j < group.size() && group[j].first == group[i].first; ++j) {
        const std::uint64_t k = group[j].second;
        const Value v = run.table.value(p, run.table.get(p, k));
        if (v == Value::True) trues.push_back(k);
        if (v == Value::Unknown) ++unknown;
        if (v == Value::False) {
          ++falses;
          last_false = k;
        }
      }
      const std::uint64_t base = group[i].first;
      i = j;
      if (trues.size() > 1) {
        auto& d = run.diags.error(
            run.evidence_loc(p, trues[1]),
            "impossible evidence for mutex block " + block_text(run, p, arg, base) + ": " +
                run.atom_text(p, trues[0]) + " and " + run.atom_text(p, trues[1]) +
                " are both true, but " + (exactly ? "exactly" : "at most") +
                " one atom of the block can be true");
        d.notes.push_back(
            {run.evidence_loc(p, trues[0]), run.atom_text(p, trues[0]) + " is given as true here"});
        ok = false;
        continue;
      }
      if (trues.size() == 1) {
        covered.insert(base);
        for (std::uint64_t d = 0; d < shape.size; ++d) {
          const std::uint64_t k = shape.member(base, d);
          if (k == trues[0]) continue;
          if (run.table.value(p, run.table.get(p, k)) == Value::False) continue;
          run.table.set(p, k, kStateFalse);
          ++run.fixed_count[pi];
          ++run.net.mutable_stats().mutex_forced_atoms;
        }
        continue;
      }
      const std::uint64_t open = closed ? unknown : shape.size - falses;
      if (open > 0) {
        covered.insert(base);
      } else if (exactly) {
        run.diags.error(run.evidence_loc(p, last_false),
                        "impossible evidence for mutex block " + block_text(run, p, arg, base) +
                            ": every atom of the block is false, but exactly one must be true");
        ok = false;
      }
    }
    if (closed && exactly && covered.size() < shape.num_blocks()) {
      std::uint64_t first = 0;
      for (std::uint64_t b = 0; b < shape.num_blocks(); ++b) {
        if (covered.count(shape.base(b)) == 0) {
          first = shape.base(b);
          break;
        }
      }
      run.diags.error(info.decl,
                      "mutex block " + block_text(run, p, arg, first) +
                          " has no true atom: " + info.name +
                          " is closed-world (atoms not in the evidence are false), but exactly "
                          "one atom of each block must be true (" +
                          std::to_string(shape.num_blocks() - covered.size()) + " of " +
                          std::to_string(shape.num_blocks()) +
                          " blocks have no true or unknown atom in the evidence)");
      ok = false;
    }
  }
  return ok;
}

bool create_mutex_blocks(GroundRun& run) {
  for (std::size_t pi = 0; pi < run.model.predicates.size(); ++pi) {
    const PredId p = make_id<PredId>(pi);
    const PredicateInfo& info = run.model.predicate(p);
    if (!info.has_mutex()) continue;
    std::vector<std::size_t> arg;
    for (std::size_t a = 0; a < info.arity(); ++a) {
      if (info.arg_constraints[a] != ArgConstraint::None) arg.push_back(a);
    }
    const BlockShape shape = shape_of(run, p, arg);
    if (shape.size == 0) continue;
    const bool exactly = info.arg_constraints[arg.front()] == ArgConstraint::ExactlyOne;
    std::vector<std::uint64_t> bases;
    if (run.table.closed_world(p)) {
      for (std::uint64_t k : run.table.explicit_keys(p)) {
        if (run.table.value(p, run.table.get(p, k)) == Value::Unknown) {
          bases.push_back(shape.base_of(k));
        }
      }
      std::sort(bases.begin(), bases.end());
      bases.erase(std::unique(bases.begin(), bases.end()), bases.end());
    } else {
      const std::uint64_t n = run.table.atoms().num_atoms(p);
      if (n > run.options.max_atoms) {
        run.diags.error(info.decl, "the mutex blocks of " + info.name + " would have " +
                                       std::to_string(n) + " atoms (more than the bound " +
                                       std::to_string(run.options.max_atoms) + ")");
        return false;
      }
      bases.reserve(shape.num_blocks());
      for (std::uint64_t b = 0; b < shape.num_blocks(); ++b) bases.push_back(shape.base(b));
    }
    std::vector<AtomId> atoms;
    for (std::uint64_t base : bases) {
      atoms.clear();
      bool has_true = false;
      for (std::uint64_t d = 0; d < shape.size; ++d) {
        const std::uint64_t k = shape.member(base, d);
        const Value v = run.table.value(p, run.table.get(p, k));
        if (v == Value::True) has_true = true;
        if (v == Value::Unknown) atoms.push_back(run.builder.create(p, k));
      }
      if (!has_true && !atoms.empty()) run.net.add_block(atoms, exactly);
    }
  }
  return true;
}

}  // namespace ksmc::engine::detail
