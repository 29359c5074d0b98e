#include "camruler/server/request_gate.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace camruler::server {
namespace {

using std::chrono::milliseconds;

TEST(RequestGate, LetsInAsManyAsThereAreWorkers) {
  RequestGate gate({.workers = 2, .max_waiting = 0});
  auto a = gate.enter(milliseconds(0));
  auto b = gate.enter(milliseconds(0));
  ASSERT_TRUE(a && b);
  EXPECT_EQ(gate.running(), 2);
  RequestGate::Refusal why{};
  EXPECT_FALSE(gate.enter(milliseconds(0), &why));
  EXPECT_EQ(why, RequestGate::Refusal::kQueueFull);
  a.reset();
  EXPECT_EQ(gate.running(), 1);
  EXPECT_TRUE(gate.enter(milliseconds(0)));
}

TEST(RequestGate, AWaiterTimesOutAndLeavesTheQueue) {
  RequestGate gate({.workers = 1, .max_waiting = 1});
  auto held = gate.enter(milliseconds(0));
  ASSERT_TRUE(held);
  RequestGate::Refusal why{};
  EXPECT_FALSE(gate.enter(milliseconds(20), &why));
  EXPECT_EQ(why, RequestGate::Refusal::kTimedOut);
  EXPECT_EQ(gate.waiting(), 0);
}

TEST(RequestGate, AWaiterGetsTheTurnWhenItIsReleased) {
  RequestGate gate({.workers = 1, .max_waiting = 1});
  std::optional<RequestGate::Turn> held = gate.enter(milliseconds(0));
  ASSERT_TRUE(held);
  std::atomic<bool> got{false};
  std::thread waiter([&] { got = bool(gate.enter(milliseconds(10000))); });
  while (gate.waiting() < 1) std::this_thread::yield();
  EXPECT_FALSE(got);
  held.reset();
  waiter.join();
  EXPECT_TRUE(got);
  EXPECT_EQ(gate.running(), 0);
}

TEST(RequestGate, NeverRunsMoreThanItsWorkersUnderLoad) {
  RequestGate gate({.workers = 3, .max_waiting = 64});
  std::atomic<int> inside{0}, most{0}, done{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 32; ++i)
    threads.emplace_back([&] {
      auto turn = gate.enter(milliseconds(60000));
      if (!turn) return;
      const int now = ++inside;
      for (int seen = most; now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      std::this_thread::sleep_for(milliseconds(2));
      --inside;
      ++done;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(done, 32);
  EXPECT_LE(most, 3);
  EXPECT_EQ(gate.running(), 0);
  EXPECT_EQ(gate.waiting(), 0);
}

TEST(RequestGate, InvalidSizesAreClamped) {
  RequestGate gate({.workers = 0, .max_waiting = -3});
  EXPECT_EQ(gate.options().workers, 1);
  EXPECT_EQ(gate.options().max_waiting, 0);
}

}  // namespace
}  // namespace camruler::server
