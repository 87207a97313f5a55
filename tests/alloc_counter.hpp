#pragma once
// Counts the heap allocations of the calling thread, for tests that prove a hot path allocates
// nothing. The allocator functions are interposed in tests/test_allocations.cpp (glibc builds
// without sanitizers; sanitizers bring allocators of their own).

namespace armkin::testing {

/// True when allocations are counted in this build.
bool counts_allocations();
/// Allocations (malloc, calloc, realloc, aligned allocations; so every new) made so far by the
/// calling thread.
long thread_allocations();

}  // namespace armkin::testing
