// The preparation's parts that need no robot: the key-by-key comparison a resume is checked
// with, and the stop-on-signal helper the CLI and Python share.
#include "spec/prepare_exploration.h"

#include <gtest/gtest.h>

#include <csignal>

#include "spec/stop_on_signal.h"

namespace curious::spec {
namespace {

TEST(FirstDifferingKey, NamesTheFirstDottedKeyThatDiffers) {
  const std::string run = "seed: 1\nexplorer: {kind: curious, gamma: 0.9}\ntransitions: 20\n";
  EXPECT_EQ(first_differing_key(run, run), "");
  EXPECT_EQ(first_differing_key(run,
                                "seed: 9\nexplorer: {kind: random, gamma: 0.9}\n"
                                "transitions: 20\n"),
            "seed");
  EXPECT_EQ(first_differing_key(run,
                                "seed: 1\nexplorer: {kind: random, gamma: 0.9}\n"
                                "transitions: 20\n"),
            "explorer.kind");
}

TEST(FirstDifferingKey, WalksListsByIndexAndSeesKeysOnEitherSide) {
  EXPECT_EQ(
      first_differing_key("events: [{name: a}, {name: b}]\n", "events: [{name: a}, {name: c}]\n"),
      "events.1.name");
  EXPECT_EQ(first_differing_key("events: [a]\n", "events: [a, b]\n"), "events");
  EXPECT_EQ(first_differing_key("agents: {arm: {k: 16}}\n", "agents: {arm: {k: 16, grow: {}}}\n"),
            "agents.arm.grow");
  EXPECT_EQ(first_differing_key("a: 1\nb: 2\n", "a: 1\n"), "b");
  // A value and a map of values are not the same shape: the key itself differs.
  EXPECT_EQ(first_differing_key("a: 1\n", "a: {b: 1}\n"), "a");
  EXPECT_EQ(first_differing_key("disturbance: ~\n", "disturbance: left_arm\n"), "disturbance");
}

TEST(FirstDifferingKey, PassesOverTheIgnoredKeys) {
  EXPECT_EQ(first_differing_key("transitions: 20\nseed: 1\n", "transitions: 40\nseed: 1\n",
                                {"transitions"}),
            "");
  EXPECT_EQ(first_differing_key("transitions: 20\nseed: 1\n", "transitions: 40\nseed: 2\n",
                                {"transitions"}),
            "seed");
  EXPECT_EQ(first_differing_key("seed: 1\n", "seed: 1\ntransitions: 40\n", {"transitions"}), "");
  EXPECT_THROW(first_differing_key("a: [1\n", "a: 1\n"), std::invalid_argument);
}

int g_previous_calls = 0;
void count_previous(int) { ++g_previous_calls; }

TEST(StopOnSignal, SetsTheFlagChainsToThePreviousHandlerAndRestoresIt) {
  std::signal(SIGINT, count_previous);
  {
    StopOnSignal outer;
    EXPECT_FALSE(StopOnSignal::stop_requested());
    {
      StopOnSignal inner;  // a second user shares the installation
      std::raise(SIGINT);
      EXPECT_TRUE(StopOnSignal::stop_requested());
      EXPECT_EQ(g_previous_calls, 1);
    }
    // The first user is still there: its handler too.
    std::raise(SIGINT);
    EXPECT_EQ(g_previous_calls, 2);
  }
  // Gone: the previous handler alone, and a new user starts with the flag cleared.
  std::raise(SIGINT);
  EXPECT_EQ(g_previous_calls, 3);
  StopOnSignal again;
  EXPECT_FALSE(StopOnSignal::stop_requested());
  StopOnSignal::request_stop();
  EXPECT_TRUE(StopOnSignal::stop_requested());
  std::signal(SIGINT, SIG_DFL);
}

TEST(StopOnSignal, StopsOnSigtermInsteadOfEndingTheProcess) {
  StopOnSignal stop;
  std::raise(SIGTERM);  // with SIG_DFL before it, this would end the test
  EXPECT_TRUE(StopOnSignal::stop_requested());
}

}  // namespace
}  // namespace curious::spec
