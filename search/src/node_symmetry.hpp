// Folding a search over (state, pose) nodes by the truss's symmetries that keep the cost: one node
// per orbit, as the enumeration keeps one state per orbit (canonical_form.hpp).
//
// Why that is exact: a symmetry g that keeps every weighted term (first_piece_orbits.hpp) maps a
// node (s, p) onto (g s, g p) with the same tasks from the image directions, the same costs and
// the same goal (the complete truss is its own image), so the cheapest completions of the two
// cost the same. An A* may therefore file each successor under the least of its images, the
// canonical node, and expand only those: on the hexagons' six symmetries most orbits have six
// nodes, so it expands about a sixth of them.
//
// Frames: a filed node is the image of the successor actually reached, under the symmetry its
// `frame` names. Its own successors are found in its frame, so the real plan is recovered along
// the path from the start: with A the map from the current node's frame to the real one (the
// identity at the start), the next real task is A(the task as stored), and then A becomes A
// composed with the inverse of the next node's frame (planner_test's SymmetricAStar tests replay
// the plans).
#pragma once

#include <array>
#include <bit>
#include <stdexcept>
#include <utility>
#include <vector>

#include "first_piece_orbits.hpp"
#include "task_cost_model.hpp"
#include "trussplan/search/canonical_form.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan::detail {

/// Those of `group` that fix `piece` and `strut` (kNone: no condition), the identity first: a
/// plan that holds a fixture piece or replaces a strut is folded by the symmetries keeping them.
inline std::vector<Symmetry> fixing(std::vector<Symmetry> group, PieceId piece, StrutId strut) {
  std::erase_if(group, [&](const Symmetry& g) {
    return (piece != kNone && g.piece_image[static_cast<std::size_t>(piece)] != piece) ||
           (strut != kNone && g.strut_image[static_cast<std::size_t>(strut)] != strut);
  });
  return group;
}

template <int W>
class NodeSymmetry {
 public:
  using State = Bits<W>;
  using Images = typename CanonicalForm<W>::Images;
  using Least = typename CanonicalForm<W>::Least;

  /// `group`: symmetries of the rules' structure closed under composition, the identity first;
  /// a group that is not closed (its maps cannot be composed within it) folds nothing.
  NodeSymmetry(const RuleTables<W>& rules, std::vector<Symmetry> group)
      : group_(closed(group) ? std::move(group)
                             : std::vector<Symmetry>(group.begin(), group.begin() + 1)),
        form_(rules, group_),
        poses_(rules.structure().units().size() * 6) {
    index_.fill(-1);
    for (std::size_t k = 0; k < group_.size(); ++k)
      index_[key(group_[k].rotation_sixths, group_[k].reflects)] = static_cast<int>(k);
    pose_image_.resize(group_.size() * poses_);
    for (std::size_t k = 0; k < group_.size(); ++k) {
      for (std::size_t p = 0; p < poses_; ++p)
        pose_image_[k * poses_ + p] = TaskCostModel<W>::pose_image(group_[k], static_cast<int>(p));
    }
  }

  /// The images of an expanded state, from which its successors are folded.
  void images(const State& s, Images& out) const { form_.images(s, out); }
  /// The least image of the successor through `rule` of the state whose images these are, and
  /// the symmetries that give it.
  Least successor(const Images& images, int rule) const {
    return form_.least_neighbour(images, rule);
  }
  /// The least image of `pose` under `symmetries` (those that give a successor's least state),
  /// and the frame (group index) that gives it: together, the canonical node.
  std::pair<int, int> pose(unsigned symmetries, int pose) const {
    int best = pose_image_[static_cast<std::size_t>(std::countr_zero(symmetries)) * poses_ +
                           static_cast<std::size_t>(pose)];
    int frame = std::countr_zero(symmetries);
    for (unsigned rest = symmetries & (symmetries - 1); rest != 0; rest &= rest - 1) {
      const int k = std::countr_zero(rest);
      const int image =
          pose_image_[static_cast<std::size_t>(k) * poses_ + static_cast<std::size_t>(pose)];
      if (image < best) {
        best = image;
        frame = k;
      }
    }
    return {best, frame};
  }

  /// The frame a after b: x -> a(b(x)). R(a) F^r R(b) F^s = R(a + (-1)^r b) F^(r xor s).
  int compose(int a, int b) const {
    return index_[composed(group_[static_cast<std::size_t>(a)],
                           group_[static_cast<std::size_t>(b)])];
  }
  /// The inverse frame: a reflection is its own inverse, a rotation's turns back.
  int inverse(int a) const {
    const Symmetry& x = group_[static_cast<std::size_t>(a)];
    return x.reflects ? a : index_[key(-x.rotation_sixths, false)];
  }
  /// The task's image under frame `frame`.
  PlannedTask image(int frame, const PlannedTask& t) const {
    return image_of(group_[static_cast<std::size_t>(frame)], t);
  }
  /// Each of `tasks` (found in a node's frame) mapped by `frame` (that node's map to the real one),
  /// appended to `out`.
  void append_images(int frame, const std::vector<PlannedTask>& tasks,
                     std::vector<PlannedTask>& out) const {
    for (const PlannedTask& t : tasks)
      out.push_back(image(frame, t));
  }

 private:
  static std::size_t key(int rotation_sixths, bool reflects) {
    return static_cast<std::size_t>(((rotation_sixths % 6) + 6) % 6 + (reflects ? 6 : 0));
  }
  /// The key of x after y.
  static std::size_t composed(const Symmetry& x, const Symmetry& y) {
    return key(x.rotation_sixths + (x.reflects ? -y.rotation_sixths : y.rotation_sixths),
               x.reflects != y.reflects);
  }
  static bool closed(const std::vector<Symmetry>& group) {
    if (group.empty() || !group.front().is_identity())
      throw std::invalid_argument("NodeSymmetry: a group with the identity first");
    std::array<bool, 12> in{};
    for (const Symmetry& g : group)
      in[key(g.rotation_sixths, g.reflects)] = true;
    for (const Symmetry& x : group) {
      for (const Symmetry& y : group) {
        if (!in[composed(x, y)]) return false;
      }
    }
    return true;
  }

  std::vector<Symmetry> group_;
  CanonicalForm<W> form_;
  std::size_t poses_;
  std::array<int, 12> index_{};  // group index by rotation and reflection; -1: not in the group
  std::vector<int> pose_image_;  // [frame][pose]
};

}  // namespace trussplan::detail
