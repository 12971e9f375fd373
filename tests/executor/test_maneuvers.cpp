// The fig10 manoeuvres: inside the limits, rest to rest, back where they started.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/kinematics/feasible_twist.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle load(const char* name) {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
}
}  // namespace

TEST(Maneuvers, Fig10HasThePapersFivePartsInsideTheLimits) {
  for (const char* name : {"west-asada-prototype", "factory-agv"}) {
    const kin::Vehicle v = load(name);
    const ex::ManeuverParams p;
    const ex::Maneuver m = ex::fig10_maneuver(v, p);
    ASSERT_EQ(m.parts.size(), 5u);
    EXPECT_EQ(m.parts[0].name, "forwards_back");
    EXPECT_EQ(m.parts[2].name, "diamond");
    EXPECT_EQ(m.parts[4].name, "circle");
    const auto& s = m.trajectory.samples;
    ASSERT_GT(s.size(), 100u);
    EXPECT_EQ(s.front().t, 0.0);
    double max_ratio = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i > 0) ASSERT_GT(s[i].t, s[i - 1].t);
      max_ratio = std::max(max_ratio, kin::twist_limit_ratio(v, kin::to_body(s[i].velocity, s[i].pose.theta)));
    }
    EXPECT_LE(max_ratio, p.limit_margin + 1e-9) << name;
    EXPECT_GT(max_ratio, 0.5 * p.limit_margin) << name;  // not needlessly slow
    // Back at the start (heading after a full circle: +2 pi), at rest.
    EXPECT_NEAR(s.back().pose.x, 0, 1e-9);
    EXPECT_NEAR(s.back().pose.y, 0, 1e-9);
    EXPECT_NEAR(s.back().pose.theta, 2 * M_PI, 1e-9);
    EXPECT_EQ(s.back().velocity.x_dot, 0.0);
    // One uniform step throughout, dwells included: the executor's pre-flight demands it.
    EXPECT_EQ(ex::trajectory_problem(m.trajectory), "") << name;
    EXPECT_NEAR(s[1].t - s[0].t, p.sample_dt_s, 1e-12);
  }
}

TEST(Maneuvers, RotationPartTurnsInPlaceAndTheDiamondMovesBothAxesAtOnce) {
  const kin::Vehicle v = load("west-asada-prototype");
  const ex::Maneuver rot = ex::fig10_maneuver(v, ex::ManeuverParams{}, "rotation");
  ASSERT_EQ(rot.parts.size(), 1u);
  double max_theta = 0;
  for (const auto& s : rot.trajectory.samples) {
    EXPECT_NEAR(s.pose.x, 0, 1e-12);
    EXPECT_NEAR(s.pose.y, 0, 1e-12);
    max_theta = std::max(max_theta, s.pose.theta);
  }
  EXPECT_NEAR(max_theta, M_PI, 1e-9);
  const ex::Maneuver diamond = ex::fig10_maneuver(v, ex::ManeuverParams{}, "diamond");
  int both = 0;
  for (const auto& s : diamond.trajectory.samples)
    if (std::abs(s.velocity.x_dot) > 1e-3 && std::abs(s.velocity.y_dot) > 1e-3) ++both;
  EXPECT_GT(both, 100);
  EXPECT_THROW(ex::fig10_maneuver(v, ex::ManeuverParams{}, "figure-eight"), std::invalid_argument);
}

TEST(Maneuvers, RestToRestMoveIsSmoothAndAccelerationLimited) {
  const kin::Vehicle v = load("factory-agv");
  ex::ManeuverParams p;
  const kin::TimedTrajectory t = ex::rest_to_rest_move(v, {0, 0, 0}, {3, 2, 1.5}, p);
  const auto& s = t.samples;
  EXPECT_EQ(s.front().velocity.x_dot, 0.0);
  EXPECT_NEAR(s.back().velocity.y_dot, 0.0, 1e-12);
  EXPECT_NEAR(s.back().pose.x, 3, 1e-12);
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double h = s[i].t - s[i - 1].t;
    EXPECT_LE(std::abs(s[i].actuators.phi_dot - s[i - 1].actuators.phi_dot) / h, p.limit_margin * v.limits.rod_accel + 1e-9);
    EXPECT_LE(std::abs(s[i].actuators.psi_f_dot - s[i - 1].actuators.psi_f_dot) / h,
              p.limit_margin * v.limits.sprocket_accel + 1e-9);
  }
}
