// An allocator for the engines' big buffers: blocks of 1 MiB and more are mapped directly and
// marked for transparent huge pages. On the machines we run on, first-touch page faults of 4 KiB
// pages were a tenth of the enumeration time; 2 MiB pages make them 512 times rarer.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace trussplan::detail {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kLarge = std::size_t{1} << 20;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  static std::size_t mapped_size(std::size_t bytes) {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
  }

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLarge) {
      void* p = std::malloc(bytes);
      if (p == nullptr) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
    void* p = mmap(nullptr, mapped_size(bytes), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                   -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, mapped_size(bytes), MADV_HUGEPAGE);
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLarge) {
      std::free(p);
    } else {
      munmap(p, mapped_size(bytes));
    }
  }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

/// What `items` items of `item_bytes` each, stored in chunks of `chunk_items` mapped as huge
/// pages, make resident: every full chunk, and the touched huge pages of the last (a huge page
/// touched at all is resident whole). Pages reserved but never touched are not counted, so a small
/// search counts what it uses rather than a whole chunk.
inline std::size_t chunked_resident_bytes(std::size_t items, std::size_t item_bytes,
                                          std::size_t chunk_items) {
  using Pages = HugePageAllocator<unsigned char>;
  const std::size_t rest = items % chunk_items;
  return items / chunk_items * Pages::mapped_size(chunk_items * item_bytes) +
         (rest > 0 ? Pages::mapped_size(rest * item_bytes) : 0);
}

}  // namespace trussplan::detail
