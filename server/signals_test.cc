// Termination signals are blocked, inherited by later threads, and collected by Wait/WaitFor.
#include "server/signals.h"

#include <pthread.h>

#include <csignal>
#include <thread>

#include <gtest/gtest.h>

namespace comot::server {
namespace {

TEST(SignalsTest, WaitReturnsTheSignalThatArrived) {
  const TerminationSignals signals;
  ASSERT_EQ(raise(SIGTERM), 0);  // pending, not fatal: it is blocked
  EXPECT_EQ(signals.Wait(), SIGTERM);
  ASSERT_EQ(raise(SIGINT), 0);
  EXPECT_EQ(signals.WaitFor(std::chrono::seconds(1)), SIGINT);
}

TEST(SignalsTest, WaitForGivesUpAfterTheTimeout) {
  const TerminationSignals signals;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(signals.WaitFor(std::chrono::milliseconds(30)), std::nullopt);
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(25));
}

TEST(SignalsTest, LaterThreadsInheritTheBlockAndSigpipeIsIgnored) {
  const TerminationSignals signals;
  bool blocked = false;
  std::thread([&] {
    sigset_t mask;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    blocked = sigismember(&mask, SIGTERM) == 1 && sigismember(&mask, SIGINT) == 1;
  }).join();
  EXPECT_TRUE(blocked);
  struct sigaction action {};
  sigaction(SIGPIPE, nullptr, &action);
  EXPECT_EQ(action.sa_handler, SIG_IGN);
}

}  // namespace
}  // namespace comot::server
