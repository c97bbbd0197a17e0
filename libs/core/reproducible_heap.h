// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

namespace hullmap {

// While a ReproducibleHeapScope lives, `new` and `delete` on its thread
// work in a heap of that thread's own, started afresh by the scope: the
// same work then gets the same addresses, relative to one another, on
// every run and whatever ran on the thread before.
//
// Why: CGAL's advancing front (and others) keep their candidates in
// containers ordered by pointer where their priorities tie, so the order
// they grow a surface in, and the surface, followed where the allocator
// happened to put things: a mesh of the demo dive's cloud differed between
// one thread and two (1,427,637 against 1,427,725 triangles from the same
// points), and between two runs. glibc's heap is itself deterministic, but
// its state when a tile starts depends on which tiles its thread did
// before.
//
// The heap: sizes rounded to classes (16-byte steps up to 1 KB, powers of
// two above), a list of freed blocks per class reused last in, first out,
// and fresh blocks taken in order from an address range of the thread's
// own (reserved once per thread, 16 GB of address space, committed as it
// is used and kept for the thread's next scope). Memory allocated outside
// any scope, and freed inside one, goes back to malloc as usual; memory a
// scope's work allocated must not be used after the scope ends (a Pause
// lets the work allocate its results on the usual heap). Scopes do not
// nest. Throws std::bad_alloc where the address space cannot be reserved.
class ReproducibleHeapScope {
 public:
  ReproducibleHeapScope();
  ~ReproducibleHeapScope();
  ReproducibleHeapScope(const ReproducibleHeapScope&) = delete;
  ReproducibleHeapScope& operator=(const ReproducibleHeapScope&) = delete;

  // While a Pause lives, the thread allocates on the usual heap again.
  class Pause {
   public:
    Pause();
    ~Pause();
    Pause(const Pause&) = delete;
    Pause& operator=(const Pause&) = delete;

   private:
    bool was_active_;
  };

  // How far this scope has taken fresh blocks from the thread's range, in
  // bytes (headers included; freed blocks reused do not add to it); 0
  // outside a scope. For tests and reports.
  static std::uint64_t bytesTaken();
};

}  // namespace hullmap
