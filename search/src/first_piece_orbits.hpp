// First pieces grouped by the structure's symmetries, so that an engine for which the first piece
// matters (the stability term's fixture) plans one piece per orbit.
//
// Why that is exact: a symmetry g that keeps every weighted term (TaskCostModel::keeps_motion)
// maps each plan starting with piece P onto a plan starting with g(P), task by task, at the same
// cost: the same rules apply to the image states from the image directions (state_symmetry.hpp),
// the motions between image poses cost the same, and the image states, with g(P)'s nodes held,
// sag the same. So the optimum with P first is the optimum with g(P) first, and the optimum over
// all first pieces is the least over one piece per orbit.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <vector>

#include "task_cost_model.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan::detail {

/// The symmetries of the rules' structure that keep the weighted terms of every one of
/// `models`, the identity first (a subgroup: what keeps a cost, its compositions keep too).
template <int W>
std::vector<Symmetry> cost_keeping_symmetries(
    const RuleTables<W>& rules, std::initializer_list<const TaskCostModel<W>*> models) {
  std::vector<Symmetry> kept;
  for (Symmetry& g : vertical_symmetries(rules.structure())) {
    const bool keeps = std::all_of(models.begin(), models.end(), [&](const TaskCostModel<W>* m) {
      return g.is_identity() || m->keeps_motion(g);
    });
    if (keeps) kept.push_back(std::move(g));
  }
  return kept;
}

template <int W>
class FirstPieceOrbits {
 public:
  /// The orbits of `firsts` (closed under the symmetries) under the symmetries of the structure
  /// that keep the weighted terms of every one of `models`.
  FirstPieceOrbits(const RuleTables<W>& rules,
                   std::initializer_list<const TaskCostModel<W>*> models,
                   const std::vector<PieceId>& firsts) {
    for (Symmetry& g : cost_keeping_symmetries(rules, models))
      symmetries_.emplace_back(rules, std::move(g));
    const std::size_t pieces = rules.structure().pieces().size();
    to_representative_.assign(pieces, -1);
    for (const PieceId p : firsts) {
      // The least image is the representative; the identity comes first, so ties keep it.
      int best = 0;
      for (int k = 1; k < static_cast<int>(symmetries_.size()); ++k) {
        if (image(k, p) < image(best, p)) best = k;
      }
      to_representative_[static_cast<std::size_t>(p)] = best;
      if (image(best, p) == p) representatives_.push_back(p);
    }
    std::sort(representatives_.begin(), representatives_.end());
  }

  /// One first piece per orbit, ascending.
  const std::vector<PieceId>& representatives() const { return representatives_; }
  /// The representative of `p`'s orbit (p must be one of the first pieces given).
  PieceId representative(PieceId p) const { return image(to_representative_[index(p)], p); }
  /// A symmetry that takes `p` to its representative.
  const StateSymmetry<W>& to_representative(PieceId p) const {
    return symmetries_[static_cast<std::size_t>(to_representative_[index(p)])];
  }
  /// The symmetries used, the identity first.
  const std::vector<StateSymmetry<W>>& symmetries() const { return symmetries_; }

 private:
  static std::size_t index(PieceId p) { return static_cast<std::size_t>(p); }
  PieceId image(int symmetry, PieceId p) const {
    return symmetries_[static_cast<std::size_t>(symmetry)].map().piece_image[index(p)];
  }

  std::vector<StateSymmetry<W>> symmetries_;
  std::vector<int> to_representative_;
  std::vector<PieceId> representatives_;
};

}  // namespace trussplan::detail
