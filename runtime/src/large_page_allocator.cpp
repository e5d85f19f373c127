#include "labanseg/runtime/large_page_allocator.h"

#include <cstdlib>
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
}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < kLargeBlockBytes) return ::operator new(bytes);
  void* block = std::aligned_alloc(kLargeBlockBytes, rounded(bytes));
  if (block == nullptr) throw std::bad_alloc();
  (void)madvise(block, rounded(bytes), MADV_HUGEPAGE);  // advice only: failure is harmless
  return block;
}

void free_large(void* block, std::size_t bytes) noexcept {
  if (bytes < kLargeBlockBytes) {
    ::operator delete(block);
  } else {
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
