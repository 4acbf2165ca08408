// SPDX-License-Identifier: Apache-2.0
// allocation_counter.cpp - the global operator new, replaced by one that counts every allocation of the process.
#include "allocation_counter.hpp"

#include <cstdlib>
#include <new>

namespace {
long g_allocations = 0;
}

long allocations_so_far() { return g_allocations; }

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n > 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
