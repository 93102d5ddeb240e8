#pragma once
/// Atoms tied by hard two-literal clauses: a hard pair (a v b) ^ (!a v !b) forces a = !b, and
/// (!a v b) ^ (a v !b) forces a = b (symmetry: SameBib(x,y) => SameBib(y,x) and its mirror
/// grounding). Every state satisfying the hard features gives a tie group's atoms the same
/// values up to their parities, so single-atom moves cannot change a group at all: Gibbs and
/// SampleSAT move a whole group at once instead (a block move over the component of hard-tied
/// atoms, in the spirit of Swendsen & Wang 1987, with the bonds fixed by the hard formulas), and
/// the Rao-Blackwellized estimates use the group's full conditional.

#include <cstdint>
#include <span>
#include <vector>

#include "engine/ground/ground_network.hpp"

namespace ksmc::engine::infer_detail {

struct TieGroups {
  static constexpr std::uint32_t kNoGroup = 0xFFFFFFFFu;
  std::vector<std::uint32_t> group_of;  ///< per atom: its group, or kNoGroup (alone)
  std::vector<std::uint32_t> begin;     ///< group g's members: members[begin[g], begin[g+1])
  std::vector<std::uint32_t> members;   ///< atoms, ascending within a group
  [[nodiscard]] std::size_t size() const { return begin.empty() ? 0 : begin.size() - 1; }
  [[nodiscard]] std::span<const std::uint32_t> group(std::uint32_t g) const {
    return {members.data() + begin[g], members.data() + begin[g + 1]};
  }
  /// The members of x's group, or an empty span when x is alone.
  [[nodiscard]] std::span<const std::uint32_t> group_of_atom(std::uint32_t x) const {
    if (group_of.empty() || group_of[x] == kNoGroup) return {};
    return group(group_of[x]);
  }
};

/// Groups of two or more atoms of `movable` (outside mutex blocks) tied by the hard clauses of
/// `features`, as above; with_soft: also by mirror pairs of positive-weight soft clauses (atoms
/// that are usually equal, e.g. SameTitle(t1,t2) => SameBib(b1,b2) of weight 4 and its converse
/// of weight 2: Gibbs block moves over these groups, drawn from the exact conditional, move a
/// whole cluster at once; any fixed blocking leaves the distribution invariant).
TieGroups find_tie_groups(const GroundNetwork& net, std::span<const std::uint32_t> features,
                          std::span<const std::uint32_t> movable, bool with_soft = false);

/// Two mirror clauses (l1 v l2) and (!l1 v !l2) of two movable atoms a, b outside blocks: when
/// both hold, a and b are tied (a = b or a = !b).
struct MirrorPair {
  std::uint32_t c1, c2, a, b;
};

/// The mirror pairs among the clauses of `features`, hard and soft.
std::vector<MirrorPair> find_mirror_pairs(const GroundNetwork& net,
                                          std::span<const std::uint32_t> features,
                                          std::span<const std::uint32_t> movable);

/// Tie groups of one MC-SAT slice: the atoms tied by the mirror pairs whose two clauses are both
/// enforced (every hard pair, and the soft pairs the slice selected, e.g. a title rule of weight 4
/// and its converse of weight 2 that make SameTitle and SameBib equal in most slices). Moving such
/// a group as one is a proposal that depends on the slice only, so SampleSAT keeps the uniform
/// distribution on the slice invariant. Rebuilt in time linear in the number of pairs.
class SliceTies {
 public:
  explicit SliceTies(std::size_t num_atoms);
  /// Recomputes the groups from the pairs for which `enforced(c1) && enforced(c2)`.
  template <typename Enforced>
  void rebuild(std::span<const MirrorPair> pairs, const Enforced& enforced) {
    reset();
    for (const MirrorPair& p : pairs) {
      if (enforced(p.c1) && enforced(p.c2)) unite(p.a, p.b);
    }
    collect();
  }
  [[nodiscard]] const TieGroups& groups() const { return groups_; }

 private:
  void reset();
  void unite(std::uint32_t a, std::uint32_t b);
  std::uint32_t find(std::uint32_t x);
  void collect();

  std::vector<std::uint32_t> parent_, slot_;
  std::vector<std::uint32_t> touched_, fill_;
  TieGroups groups_;
};

}  // namespace ksmc::engine::infer_detail
