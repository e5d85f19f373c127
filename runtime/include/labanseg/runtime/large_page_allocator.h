// An allocator for the runtime's large scratch tables (the feature bank's prefix sums and
// extremum tables, the shift ensemble's per-block feature matrices).
//
// Why. These tables are megabytes that are written once per take and then read; each fresh
// 4 KiB page costs a page fault on first touch, and on virtual machines a fault costs about
// 10 us: a 33 s take's feature bank (13 MB, 3,300 faults) then spends more time faulting than
// computing. On Linux, a block of at least kLargeBlockBytes is aligned to 2 MiB, rounded up to
// a multiple of it and marked MADV_HUGEPAGE, so the kernel backs it with transparent huge pages
// where it can (a few faults); elsewhere, and for smaller blocks, it is plain operator new.
// Contents and results do not change; only memory placement does.
#pragma once

#include <cstddef>

namespace labanseg::detail {

constexpr std::size_t kLargeBlockBytes = std::size_t{2} << 20;  // 2 MiB

// Allocates `bytes` (throws std::bad_alloc on failure, like operator new).
void* allocate_large(std::size_t bytes);
// Frees a block of allocate_large(bytes) (the same `bytes`).
void free_large(void* block, std::size_t bytes) noexcept;

template <class T>
struct LargePageAllocator {
  using value_type = T;
  LargePageAllocator() = default;
  template <class U>
  LargePageAllocator(const LargePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { free_large(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const LargePageAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargePageAllocator<U>&) const noexcept {
    return false;
  }
};

}  // namespace labanseg::detail
