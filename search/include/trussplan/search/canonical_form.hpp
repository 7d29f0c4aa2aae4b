// Canonical states: one state stands for its orbit under a group of the truss's symmetries
// (core/symmetry.hpp), the least of its images in the order of Bits<W>. Completability, layers
// and sequence counts are the same on every state of an orbit, so an enumeration may store the
// canonical states only and weigh each by its orbit's size (docs/search.md).
//
// Speed: a state's images are built from per-byte tables (for each byte of the state and each of
// its 256 values, the image of those bits), and a neighbour's from its state's: a neighbour is
// the state with one rule's bits flipped, and a bit permutation commutes with XOR, so
// g(s ^ adds) = g(s) ^ g(adds). The engines image each expanded state once and each of its
// neighbours with one XOR per symmetry.
//
// The byte tables hold bytes * 256 states a symmetry, so they grow as the square of the state's
// width: 268 MB a symmetry on the 18-ring's 8,192-bit states, where building them was 2.5 s of
// a plan's setup. Past kMaxByteTableBytes a state's image is its bits moved one by one
// (StateSymmetry::image): the same image, at a cost that grows with the bits set alone.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "trussplan/core/symmetry.hpp"
#include "trussplan/search/rules.hpp"
#include "trussplan/search/state_symmetry.hpp"

namespace trussplan {

template <int W>
class CanonicalForm {
 public:
  using State = Bits<W>;
  /// The twelve rotations by k * 60 degrees, with or without a reflection, bound any group.
  static constexpr int kMaxGroup = 12;
  using Images = std::array<State, kMaxGroup>;

  /// A canonical state and the size of its orbit (the group's order over its stabiliser's).
  struct Canonical {
    State state;
    int orbit = 1;
  };
  /// The least image of a state and the symmetries that give it (bit g for the group's g-th).
  struct Least {
    State state;
    unsigned symmetries = 1;
  };

  static constexpr std::size_t kMaxByteTableBytes = std::size_t{128} << 20;

  /// `group`: symmetries of the rules' structure closed under composition, the identity first.
  CanonicalForm(const RuleTables<W>& rules, const std::vector<Symmetry>& group,
                std::size_t max_byte_table_bytes = kMaxByteTableBytes)
      : order_(static_cast<int>(group.size())),
        bytes_((rules.layout().bit_count() + 7) / 8),
        adds_image_(rules.rules().size() * group.size()) {
    if (group.empty() || group.size() > kMaxGroup || !group.front().is_identity())
      throw std::invalid_argument("CanonicalForm: a group of 1 to 12 symmetries, identity first");
    // The identity needs no table (images[0] is the state itself).
    const std::size_t table_entries = (group.size() - 1) * static_cast<std::size_t>(bytes_) * 256;
    const bool byte_tables = table_entries <= max_byte_table_bytes / sizeof(State);
    if (byte_tables) byte_image_.resize(table_entries);
    for (int g = 0; g < order_; ++g) {
      StateSymmetry<W> map(rules, group[static_cast<std::size_t>(g)]);
      for (std::size_t r = 0; r < rules.rules().size(); ++r)
        adds_image_[r * group.size() + static_cast<std::size_t>(g)] =
            map.image(rules.rules()[r].adds);
      if (g == 0) continue;
      if (!byte_tables) {
        bit_maps_.push_back(std::move(map));
        continue;
      }
      for (int byte = 0; byte < bytes_; ++byte) {
        // The last byte's bits past the layout are never set (and have no image).
        const int valid = std::min(8, rules.layout().bit_count() - 8 * byte);
        for (unsigned value = 0; value < 256; ++value) {
          State bits;
          bits.w[static_cast<std::size_t>(byte / 8)] = std::uint64_t{value & ((1u << valid) - 1)}
                                                       << (8 * (byte % 8));
          byte_image_[table_index(g, byte, value)] = map.image(bits);
        }
      }
    }
  }

  int group_order() const { return order_; }
  /// Whether images come from the byte tables (else bit by bit).
  bool uses_byte_tables() const { return bit_maps_.empty(); }

  /// The images of `s` under every symmetry, in the group's order (so images[0] is s).
  void images(const State& s, Images& out) const {
    out[0] = s;
    for (std::size_t g = 0; g < bit_maps_.size(); ++g)
      out[g + 1] = bit_maps_[g].image(s);
    for (int g = 1; uses_byte_tables() && g < order_; ++g) {
      State image;
      for (int byte = 0; byte < bytes_; ++byte) {
        const auto value =
            static_cast<unsigned>(s.w[static_cast<std::size_t>(byte / 8)] >> (8 * (byte % 8))) &
            255u;
        if (value != 0) image |= byte_image_[table_index(g, byte, value)];
      }
      out[static_cast<std::size_t>(g)] = image;
    }
  }

  /// The canonical form of the state whose images these are.
  Canonical canonical(const Images& images) const {
    const Least l = least(images, [](const State& s, int) { return s; });
    return {l.state, order_ / std::popcount(l.symmetries)};
  }

  /// The canonical form of `s` ^ rule(`rule`).adds, the neighbour of the state whose images
  /// these are through that rule (a successor or a predecessor).
  Canonical neighbour(const Images& images, int rule) const {
    const Least l = least_neighbour(images, rule);
    return {l.state, order_ / std::popcount(l.symmetries)};
  }

  /// The least image of the neighbour through `rule` (as neighbour()), and which symmetries
  /// give it: a search whose nodes carry more than the state (a pose) breaks the tie among them.
  Least least_neighbour(const Images& images, int rule) const {
    const State* adds = &adds_image_[static_cast<std::size_t>(rule) * order_];
    return least(images, [adds](const State& s, int g) { return s ^ adds[g]; });
  }

  Canonical operator()(const State& s) const {
    Images all;
    images(s, all);
    return canonical(all);
  }

 private:
  std::size_t table_index(int g, int byte, unsigned value) const {
    return (static_cast<std::size_t>(g - 1) * static_cast<std::size_t>(bytes_) +
            static_cast<std::size_t>(byte)) *
               256 +
           value;
  }

  /// The least of image(images[g], g) over the group, and the symmetries that give it: as many
  /// as fix the state, so the orbit's size is the group's order over their number.
  template <typename Image>
  Least least(const Images& images, const Image& image) const {
    Least best{image(images[0], 0), 1};
    for (int g = 1; g < order_; ++g) {
      const State s = image(images[static_cast<std::size_t>(g)], g);
      if (s < best.state) {
        best = {s, 1u << g};
      } else if (s == best.state) {
        best.symmetries |= 1u << g;
      }
    }
    return best;
  }

  int order_;
  int bytes_;
  std::vector<State> byte_image_;           // [symmetry - 1][byte][value], or empty
  std::vector<StateSymmetry<W>> bit_maps_;  // [symmetry - 1], where there are no byte tables
  std::vector<State> adds_image_;           // [rule][symmetry]
};

}  // namespace trussplan
