// An allocator for the runtime's large scratch tables (the feature bank's prefix sums and
// extremum tables, the shift ensemble's per-block feature matrices).
//
// Why. These tables are megabytes that are written once per take and then read; each fresh
// 4 KiB page costs a page fault on first touch, and on virtual machines a fault costs about
// 10 us: a 33 s take's feature bank (13 MB, 3,300 faults) then spends more time faulting than
// computing. On Linux, a block of at least kLargeBlockBytes is aligned to 2 MiB, rounded up to
// a power-of-two multiple of it and marked MADV_HUGEPAGE, so the kernel backs it with
// transparent huge pages where it can (a few faults); elsewhere, and for smaller blocks, it is
// plain operator new. Freed blocks are kept (up to 256 MiB in all, the longest unused going
// first) and handed out again for the same rounded size, so a repeated analysis (the editor
// re-segmenting a take) touches no fresh page.
// Contents and results do not change; only memory placement does.
#pragma once

#include <cstddef>
#include <new>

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

// LargePageAllocator whose value-initialisation leaves trivial elements uninitialised (as
// `new float[n]` does): for scratch a caller writes before it reads, so that growing it
// (vector::resize) does not first zero megabytes.
template <class T>
struct UninitializedLargePageAllocator : LargePageAllocator<T> {
  template <class U>
  struct rebind {
    using other = UninitializedLargePageAllocator<U>;
  };
  UninitializedLargePageAllocator() = default;
  template <class U>
  UninitializedLargePageAllocator(const UninitializedLargePageAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
  }
};

}  // namespace labanseg::detail
