#include "labanseg/runtime/large_page_allocator.h"

#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace labanseg::detail {

#if defined(__linux__)
namespace {
// Blocks come in power-of-two multiples of 2 MiB, so that scratch which grows to a slightly
// different size in each analysis (the ensemble's per-worker feature rows follow the candidate
// count) finds the block the last analysis freed. What lies beyond the size asked for is only
// address space: pages nobody touches are never backed.
std::size_t rounded(std::size_t bytes) {
  std::size_t size = kLargeBlockBytes;
  while (size < bytes) size *= 2;
  return size;
}

// Freed blocks kept for the next allocation of the same rounded size, up to kRetainedBytes in
// all: on a virtual machine a page's first touch costs a fault on the guest and on the host
// (measured here: an analysis repeated in the editor spent a tenth of its time zeroing fresh
// pages), so a block that is reused costs nothing. When a freed block does not fit, the blocks
// kept longest unused go first: the sizes the work asks for now stay (opening a take frees
// a few hundred MB of sizes a parameter change never asks for again). Reused blocks hold old
// contents; the containers that use them initialise what they read, as with fresh memory.
class BlockPool {
 public:
  static constexpr std::size_t kRetainedBytes = std::size_t{256} << 20;

  void* take(std::size_t size) {
    std::lock_guard<std::mutex> lock(mutex_);
    // The most recently kept block of the size (its pages are the likeliest to be backed).
    std::size_t best = blocks_.size();
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      if (blocks_[i].size == size && (best == blocks_.size() || blocks_[i].stamp > blocks_[best].stamp)) best = i;
    }
    if (best == blocks_.size()) return nullptr;
    void* block = blocks_[best].block;
    retained_ -= size;
    blocks_[best] = blocks_.back();
    blocks_.pop_back();
    return block;
  }
  bool keep(void* block, std::size_t size) {
    if (size > kRetainedBytes) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    while (retained_ + size > kRetainedBytes) {
      std::size_t oldest = 0;
      for (std::size_t i = 1; i < blocks_.size(); ++i) {
        if (blocks_[i].stamp < blocks_[oldest].stamp) oldest = i;
      }
      std::free(blocks_[oldest].block);
      retained_ -= blocks_[oldest].size;
      blocks_[oldest] = blocks_.back();
      blocks_.pop_back();
    }
    blocks_.push_back({block, size, ++clock_});
    retained_ += size;
    return true;
  }

 private:
  struct Kept {
    void* block;
    std::size_t size;
    std::uint64_t stamp;  // order of keep() calls
  };
  std::mutex mutex_;
  std::vector<Kept> blocks_;  // at most kRetainedBytes / kLargeBlockBytes (128)
  std::size_t retained_ = 0;
  std::uint64_t clock_ = 0;
};

// Never destroyed: objects with static storage may free their blocks during exit, after any
// local static would be gone. What it holds stays reachable (no leak report) until the end.
BlockPool& pool() {
  static BlockPool* p = new BlockPool;
  return *p;
}

}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < kLargeBlockBytes) return ::operator new(bytes);
  const std::size_t size = rounded(bytes);
  if (void* reused = pool().take(size)) return reused;
  void* block = std::aligned_alloc(kLargeBlockBytes, size);
  if (block == nullptr) throw std::bad_alloc();
  (void)madvise(block, size, MADV_HUGEPAGE);  // advice only: failure is harmless
  return block;
}

void free_large(void* block, std::size_t bytes) noexcept {
  if (bytes < kLargeBlockBytes) {
    ::operator delete(block);
  } else if (!pool().keep(block, rounded(bytes))) {
    std::free(block);
  }
}
#else
void* allocate_large(std::size_t bytes) {
  return ::operator new(bytes);
}
void free_large(void* block, std::size_t) noexcept {
  ::operator delete(block);
}
#endif

}  // namespace labanseg::detail
