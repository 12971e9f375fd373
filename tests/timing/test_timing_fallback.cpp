// time_path's fallbacks are an enum with a reason (TimingResult::fallback, fallback_reason), so that a
// caller need not parse the `solver` text. (In its own file to keep clear of the time_path tests'
// assertions; the same cases as TimePath.IpoptFailureFallsBackToReachabilityAndSaysSo and
// TimePath.WhenIpoptsLargestGridIsTooCoarseTheFineGridsProfileIsReturned.)
#include "holoplan/timing/timing.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <string>

namespace holoplan::timing {
namespace {
using namespace holoplan::timing::testing;

// Ipopt (the default solver) on `path` for factory-agv, jerk limits off, at most `ipopt_iterations`.
TimingResult time_with_ipopt(const kinematics::Path& path, int ipopt_iterations = TimingRequest{}.ipopt_max_iterations) {
  TimingRequest req;
  req.path = path;
  req.vehicle = factory_agv();
  req.enforce_jerk = false;
  req.ipopt_max_iterations = ipopt_iterations;
  return time_path(req);
}

TEST(TimingFallback, NoneWhenIpoptAnswers) {
  const TimingResult r = time_with_ipopt(arc(1.0, 1.5, 60));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.solver, "ipopt");
  EXPECT_EQ(r.fallback, TimingFallback::None);
  EXPECT_EQ(r.fallback_reason, "");
  EXPECT_STREQ(to_string(r.fallback), "none");
}

TEST(TimingFallback, IpoptFailedNamesIpoptsStatus) {
  const TimingResult r = time_with_ipopt(arc(1.0, 1.5, 60), 1);  // Ipopt cannot converge in one iteration
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fallback, TimingFallback::IpoptFailed);
  EXPECT_EQ(r.fallback_reason, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.solver, "reachability (ipopt failed: Maximum_Iterations_Exceeded)");
  EXPECT_STREQ(to_string(r.fallback), "ipopt failed");
}

TEST(TimingFallback, IpoptGridTooCoarseSaysHowMuchSlowerItWas) {
  const TimingResult r = time_with_ipopt(
      kin::read_path_csv(std::string(HOLOPLAN_SOURCE_DIR) + "/tests/timing/data/planner_dock_3_mill_3.csv"));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.fallback, TimingFallback::IpoptGridTooCoarse);
  EXPECT_EQ(r.fallback_reason.rfind("the Ipopt grid, 600 points at most, was ", 0), 0u) << r.fallback_reason;
  EXPECT_EQ(r.solver, "reachability (" + r.fallback_reason + ")");
  EXPECT_EQ(r.ipopt_iterations, 0);
}

}  // namespace
}  // namespace holoplan::timing
