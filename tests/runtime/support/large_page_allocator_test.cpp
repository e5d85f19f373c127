// The pool of large scratch blocks (large_page_allocator.h): freed blocks come back for the
// next allocation of their size class, and when the pool is full the blocks kept longest go.
#include <doctest/doctest.h>

#include <cstddef>
#include <cstring>
#include <vector>

#include "labanseg/runtime/large_page_allocator.h"

using labanseg::detail::allocate_large;
using labanseg::detail::free_large;
using labanseg::detail::kLargeBlockBytes;

namespace {
constexpr std::size_t kMiB = std::size_t{1} << 20;
}

#if defined(__linux__)
TEST_CASE("large blocks: a freed block is handed out again for any size of its class") {
  // 3 MiB and 3.5 MiB are both in the 4 MiB class: the second gets the first's block (the
  // scratch of one analysis reused by the next, whose candidate count differs a little).
  void* a = allocate_large(3 * kMiB);
  std::memset(a, 1, 3 * kMiB);
  free_large(a, 3 * kMiB);
  void* b = allocate_large(3 * kMiB + kMiB / 2);
  CHECK(b == a);
  std::memset(b, 2, 3 * kMiB + kMiB / 2);  // the whole size asked for is usable
  free_large(b, 3 * kMiB + kMiB / 2);
  // A size of another class does not take it.
  void* c = allocate_large(5 * kMiB);
  CHECK(c != a);
  free_large(c, 5 * kMiB);
}

TEST_CASE("large blocks: a full pool lets the blocks kept longest go, not the one just freed") {
  // Nine 32 MiB blocks freed one after another into a pool of 256 MiB: the newest eight stay.
  // Allocated again, the class hands out the most recently freed first.
  std::vector<void*> blocks;
  for (int i = 0; i < 9; ++i) blocks.push_back(allocate_large(32 * kMiB));
  for (void* p : blocks) free_large(p, 32 * kMiB);
  std::vector<void*> again;
  for (int i = 0; i < 8; ++i) again.push_back(allocate_large(32 * kMiB));
  for (int i = 0; i < 8; ++i) CHECK(again[static_cast<std::size_t>(i)] == blocks[static_cast<std::size_t>(8 - i)]);
  for (void* p : again) free_large(p, 32 * kMiB);
}
#endif

TEST_CASE("large blocks: small sizes and the allocator adaptor") {
  void* small = allocate_large(kLargeBlockBytes / 4);
  REQUIRE(small != nullptr);
  std::memset(small, 0, kLargeBlockBytes / 4);
  free_large(small, kLargeBlockBytes / 4);
  std::vector<float, labanseg::detail::UninitializedLargePageAllocator<float>> v;
  v.resize(3 * kMiB / sizeof(float));
  v.back() = 1.f;
  v.resize(6 * kMiB / sizeof(float));  // grows into another class; the old contents move with it
  CHECK(v[3 * kMiB / sizeof(float) - 1] == 1.f);
}
