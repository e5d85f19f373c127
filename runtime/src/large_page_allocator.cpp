#include "labanseg/runtime/large_page_allocator.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace labanseg::detail {

#if defined(__linux__)
namespace {
std::size_t rounded(std::size_t bytes) {
  return (bytes + kLargeBlockBytes - 1) / kLargeBlockBytes * kLargeBlockBytes;
}

// Freed blocks kept for the next allocation of the same rounded size, up to kRetainedBytes in
// all: on a virtual machine a page's first touch costs a fault on the guest and on the host
// (measured here: an analysis repeated in the editor spent a tenth of its time zeroing fresh
// pages), so a block that is reused costs nothing. Reused blocks hold old contents; the
// containers that use them initialise what they read, as with fresh memory.
class BlockPool {
 public:
  static constexpr std::size_t kRetainedBytes = std::size_t{256} << 20;

  void* take(std::size_t size) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = blocks_.find(size);
    if (it == blocks_.end()) return nullptr;
    void* block = it->second;
    blocks_.erase(it);
    retained_ -= size;
    return block;
  }
  bool keep(void* block, std::size_t size) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (retained_ + size > kRetainedBytes) return false;
    blocks_.emplace(size, block);
    retained_ += size;
    return true;
  }
 private:
  std::mutex mutex_;
  std::multimap<std::size_t, void*> blocks_;
  std::size_t retained_ = 0;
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
