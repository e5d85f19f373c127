// A counting global allocator for the runtime test binary: counting_allocator.cpp replaces the
// global operator new/delete (one replacement per binary), so tests can prove that a runtime
// call does not allocate: compare allocation_count() before and after it.
#pragma once

namespace labanseg::test {

// Allocations through any global operator new since the program started (all threads).
long allocation_count();

}  // namespace labanseg::test
