#include <gtest/gtest.h>

#include "tl/config/scenario.h"
#include "tl/sim/simulator.h"

TEST(Smoke, PaperRuns) {
  tl::Scenario s = tl::LoadScenario("paper");
  tl::RunResult r = tl::Simulate(s, nullptr);
  EXPECT_TRUE(r.ok) << r.reason;
}
