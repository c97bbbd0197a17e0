// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/reproducible_heap.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <list>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

namespace hullmap {
namespace {

// The addresses of a piece of work's objects, relative to its first: a
// map that grows and shrinks, a list, a growing vector.
std::vector<std::intptr_t> relativeAddresses() {
  std::vector<std::intptr_t> addresses;
  {
    const ReproducibleHeapScope::Pause pause;  // the record itself on the usual heap
    addresses.reserve(4096);
  }
  std::map<int, int> map;
  std::list<double> list;
  std::vector<int> vector;
  for (int i = 0; i < 1000; ++i) {
    map[(i * 7919) % 1009] = i;
    if (i % 3 == 0) map.erase((i * 31) % 1009);
    list.push_back(i);
    vector.push_back(i);
  }
  for (const auto& entry : map) addresses.push_back(reinterpret_cast<std::intptr_t>(&entry));
  for (const double& value : list) addresses.push_back(reinterpret_cast<std::intptr_t>(&value));
  addresses.push_back(reinterpret_cast<std::intptr_t>(vector.data()));
  const std::intptr_t first = addresses.front();
  for (std::intptr_t& address : addresses) address -= first;
  return addresses;
}

std::vector<std::intptr_t> inAScope() {
  const ReproducibleHeapScope heap;
  return relativeAddresses();
}

// Allocations of assorted sizes left on the usual heap, as earlier work
// would leave it.
std::vector<std::unique_ptr<char[]>> clutter(int count) {
  std::vector<std::unique_ptr<char[]>> kept;
  for (int i = 0; i < count; ++i) {
    kept.emplace_back(new char[16 + (i * 37) % 3000]);
    if (i % 2) kept[i / 2].reset();
  }
  return kept;
}

TEST(ReproducibleHeap, GivesTheSameWorkTheSameAddressesWhateverCameBefore) {
  const std::vector<std::intptr_t> first = inAScope();
  const auto kept = clutter(5000);
  const std::vector<std::intptr_t> after_clutter = inAScope();
  EXPECT_EQ(after_clutter, first);
  // On other threads, side by side, each with a history of its own.
  std::vector<std::intptr_t> on_thread[2];
  std::thread a([&] {
    const auto mine = clutter(100);
    on_thread[0] = inAScope();
  });
  std::thread b([&] {
    const auto mine = clutter(7000);
    on_thread[1] = inAScope();
  });
  a.join();
  b.join();
  EXPECT_EQ(on_thread[0], first);
  EXPECT_EQ(on_thread[1], first);
}

TEST(ReproducibleHeap, ReusesWhatIsFreedAndLetsResultsOutliveTheScope) {
  std::unique_ptr<std::vector<int>> result;
  std::vector<int>* left_behind = nullptr;
  std::uint64_t taken = 0;
  bool nested_refused = false;
  {
    // (No assertions in here: their messages would live on the scope's heap.)
    const ReproducibleHeapScope heap;
    for (int i = 0; i < 100000; ++i) delete new std::vector<int>(64);  // one block of each size, over and over
    taken = ReproducibleHeapScope::bytesTaken();
    {
      const ReproducibleHeapScope::Pause pause;
      result = std::make_unique<std::vector<int>>(1000, 7);
    }
    left_behind = new std::vector<int>(10);
    try {
      const ReproducibleHeapScope nested;
    } catch (const std::logic_error&) {
      nested_refused = true;
    }
  }
  EXPECT_LT(taken, 4096u);
  EXPECT_TRUE(nested_refused);
  EXPECT_EQ(ReproducibleHeapScope::bytesTaken(), 0u);  // no scope now
  EXPECT_EQ(result->at(999), 7);  // allocated on the usual heap: still there
  result.reset();                 // and freed there
  // Memory of a scope freed after it: left alone, not handed to free().
  ::operator delete(static_cast<void*>(left_behind));
}

}  // namespace
}  // namespace hullmap
