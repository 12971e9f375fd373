// fleet::temporal_plan_graph on hand-made trajectories: a follower on the same line, and a vehicle
// that parks where another one passed before.
#include <gtest/gtest.h>

#include <cmath>

#include "holoplan/fleet/order.hpp"

namespace holoplan::fleet {
namespace {

using kinematics::TimedTrajectory;
using kinematics::TrajectorySample;

// A straight drive at constant speed from (x0, y0) at t0 to (x1, y1) at t1, at rest before and after.
TimedTrajectory drive(double t0, double x0, double y0, double t1, double x1, double y1) {
  TimedTrajectory t;
  const double vx = (x1 - x0) / (t1 - t0), vy = (y1 - y0) / (t1 - t0);
  if (t0 > 0.0) t.samples.push_back({0.0, {x0, y0, 0.0}, {}, {}});
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    TrajectorySample s;
    s.t = t0 + u * (t1 - t0);
    s.pose = {x0 + u * (x1 - x0), y0 + u * (y1 - y0), 0.0};
    s.velocity = {vx, vy, 0.0};
    t.samples.push_back(s);
  }
  return t;
}

const std::vector<Shape> kSquares{Shape::rectangle(1, 1), Shape::rectangle(1, 1)};

TEST(TemporalPlanGraph, AFollowerPassesEachPlaceAfterTheLeader) {
  // B trails A by 3 m at 1 m/s on the same line: every place both cover, A is there first. B is
  // within the margin (0.2 m) of A's place x once |x_b - x| < 1.2, about 1.8 s after A left it.
  const TimedTrajectory a = drive(0, 0, 0, 10, 10, 0), b = drive(0, -3, 0, 10, 7, 0);
  const auto order = temporal_plan_graph({a, b}, kSquares, 0.2);
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0].first, 0u);
  EXPECT_EQ(order[0].second, 1u);
  EXPECT_NEAR(order[0].slack(), 1.8, 0.1 + 1e-9);  // the graph samples every 0.1 s
  EXPECT_TRUE(std::isfinite(order[0].first_leave));
}

TEST(TemporalPlanGraph, ParkingWhereAnotherPassedComesSecond) {
  // A drives along y = 0 and passes x = 5 at t = 5; B comes from below afterwards and parks on A's line.
  const TimedTrajectory a = drive(0, 0, 0, 10, 10, 0), b = drive(8, 5, -3, 11, 5, 0);
  const auto order = temporal_plan_graph({a, b}, kSquares, 0.2);
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0].first, 0u);
  EXPECT_EQ(order[0].second, 1u);
  EXPECT_GE(order[0].slack(), 0.0);
  EXPECT_TRUE(std::isinf(order[0].second_leave)) << "B stays there for good";
  EXPECT_LE(order[0].first_enter, 5.0 - 1.2 + 0.1);
}

TEST(TemporalPlanGraph, NoSharedPlaceNoConstraint) {
  const TimedTrajectory a = drive(0, 0, 0, 10, 10, 0), b = drive(0, 0, 5, 10, 10, 5);
  EXPECT_TRUE(temporal_plan_graph({a, b}, kSquares, 0.2).empty());
  EXPECT_THROW(temporal_plan_graph({a}, kSquares, 0.2), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::fleet
