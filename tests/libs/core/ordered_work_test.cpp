// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/ordered_work.h"

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>

namespace hullmap {
namespace {

// Threads that take items and finish them after a random while: the
// results arrive in the items' order, and no more than the window is ever
// taken ahead of the next to deliver.
TEST(OrderedWork, DeliversInOrderWithinItsWindowWhateverOrderTheThreadsFinishIn) {
  constexpr size_t kItems = 200, kWindow = 3;
  OrderedWork<size_t> work(kItems, kWindow);
  std::vector<size_t> delivered;
  std::mutex counting;
  size_t taken = 0, most_ahead = 0;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937 random(t);
      std::uniform_int_distribution<int> pause_us(0, 300);
      while (const std::optional<size_t> item = work.take()) {
        {
          const std::lock_guard<std::mutex> lock(counting);
          ++taken;
          most_ahead = std::max(most_ahead, taken - delivered.size());
        }
        std::this_thread::sleep_for(std::chrono::microseconds(pause_us(random)));
        work.finish(*item, *item * 10, [&](size_t result) {
          const std::lock_guard<std::mutex> lock(counting);
          delivered.push_back(result);
        });
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  ASSERT_EQ(delivered.size(), kItems);
  for (size_t i = 0; i < kItems; ++i) ASSERT_EQ(delivered[i], i * 10);
  EXPECT_LE(most_ahead, kWindow);
  EXPECT_NO_THROW(work.rethrowFirstFailure());
}

TEST(OrderedWork, StopsHandingOutAfterAFailureAndRethrowsTheFirstInOrder) {
  OrderedWork<int> work(10, 4);
  std::vector<int> delivered;
  const auto deliver = [&](int result) { delivered.push_back(result); };
  ASSERT_EQ(work.take(), std::optional<size_t>(0));
  ASSERT_EQ(work.take(), std::optional<size_t>(1));
  ASSERT_EQ(work.take(), std::optional<size_t>(2));
  work.finish(0, 0, deliver);
  work.fail(2, std::make_exception_ptr(std::runtime_error("item 2")));
  work.fail(1, std::make_exception_ptr(std::runtime_error("item 1")));
  EXPECT_EQ(work.take(), std::nullopt);
  EXPECT_EQ(delivered, std::vector<int>{0});
  try {
    work.rethrowFirstFailure();
    FAIL() << "no failure rethrown";
  } catch (const std::runtime_error& failure) {
    EXPECT_STREQ(failure.what(), "item 1");
  }
  // A delivery that fails counts as its item's.
  OrderedWork<int> writing(2, 2);
  ASSERT_TRUE(writing.take() && writing.take());
  writing.finish(1, 1, deliver);
  writing.finish(0, 0, [](int) { throw std::runtime_error("disk full"); });
  EXPECT_EQ(writing.take(), std::nullopt);
  EXPECT_THROW(writing.rethrowFirstFailure(), std::runtime_error);
}

}  // namespace
}  // namespace hullmap
