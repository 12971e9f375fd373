// The Fig. 8 control law without I/O: limits, acceleration limits, dead reckoning and fusion.
#include "holoplan/executor/controller.hpp"
#include "holoplan/executor/random.hpp"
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
kin::TrajectorySample sample(double x, double y, double th, double xd = 0, double yd = 0, double thd = 0) {
  kin::TrajectorySample s;
  s.pose = {x, y, th};
  s.velocity = {xd, yd, thd};
  return s;
}
}  // namespace

TEST(TrackingController, NeverSendsAReferenceBeyondTheLimits) {
  for (const char* name : {"west-asada-prototype", "factory-agv"}) {
    const kin::Vehicle v = load(name);
    ex::ControllerParams p;
    p.gain = 20;
    ex::TrackingController c(v, p);
    c.reset({0, 0, 0});
    ex::Random rng(17);
    for (int i = 0; i < 20000; ++i) {
      // Wild references: far away, fast, any heading; the estimate stays at the origin.
      const kin::TrajectorySample ref = sample(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-7, 7),
                                               rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
      const ex::ControlOutput out = c.compute(ref, ref, 0.0);
      EXPECT_LE(std::abs(out.motor[kin::Motor::RodFront]), v.limits.rod_speed);
      EXPECT_LE(std::abs(out.motor[kin::Motor::RodRear]), v.limits.rod_speed);
      EXPECT_LE(std::abs(out.motor[kin::Motor::SprocketFront]), v.limits.sprocket_speed);
      EXPECT_LE(std::abs(out.motor[kin::Motor::SprocketRear]), v.limits.sprocket_speed);
      ASSERT_TRUE(kin::within_limits(v, out.twist)) << name << " cycle " << i;  // slip speed too
    }
  }
}

TEST(TrackingController, ScalesTheWholeTwistKeepingItsDirection) {
  const kin::Vehicle v = load("west-asada-prototype");
  ex::ControllerParams p;
  p.gain = 0;
  p.rate_hz = 1;  // one period of 1 s: the acceleration limit does not bind
  p.feedforward_lead_s = 0;
  ex::TrackingController c(v, p);
  c.reset({0, 0, 0});
  const kin::TrajectorySample ref = sample(0, 0, 0, 1.0, 0.5, 0.2);  // 5x too fast
  const ex::ControlOutput out = c.compute(ref, ref, 0.0);
  EXPECT_LT(out.speed_scale, 1.0);
  EXPECT_NEAR(kin::twist_limit_ratio(v, out.twist), 1.0, 1e-6);
  // The body twist is the world command through T(theta) at mid-period (theta = 0.2 * 1 s / 2).
  const kin::BodyTwist wanted = kin::to_body(ref.velocity, 0.1);
  EXPECT_NEAR(out.twist.vy / out.twist.vx, wanted.vy / wanted.vx, 1e-9);
  EXPECT_NEAR(out.twist.omega / out.twist.vx, wanted.omega / wanted.vx, 1e-9);
}

TEST(TrackingController, RateLimitsTheTwistToTheAccelerationLimits) {
  const kin::Vehicle v = load("factory-agv");
  ex::ControllerParams p;
  p.gain = 0;
  p.rate_hz = 100;
  ex::TrackingController c(v, p);
  c.reset({0, 0, 0});
  const kin::TrajectorySample ref = sample(0, 0, 0, 1.0, 0, 0);  // a step to 1 m/s along x
  double previous = 0;
  for (int i = 0; i < 10; ++i) {
    const ex::ControlOutput out = c.compute(ref, ref, 0.0);
    EXPECT_TRUE(out.accel_limited);
    const double rate = out.motor[kin::Motor::RodFront];
    EXPECT_NEAR(rate - previous, v.limits.rod_accel * 0.01, 1e-9);
    previous = rate;
  }
}

TEST(TrackingController, FeedbackPullsTowardsTheReference) {
  const kin::Vehicle v = load("west-asada-prototype");
  ex::TrackingController c(v, ex::ControllerParams{});
  c.reset({0, 0, 0});
  for (int i = 0; i < 50; ++i) c.compute(sample(0.01, -0.02, 0.03), sample(0.01, -0.02, 0.03), 0.0);
  const ex::ControlOutput out = c.compute(sample(0.01, -0.02, 0.03), sample(0.01, -0.02, 0.03), 0.0);
  EXPECT_NEAR(out.twist.vx, 3.0 * 0.01, 1e-3);  // K = 3/s, heading ~0 so body ~ world
  EXPECT_NEAR(out.twist.vy, 3.0 * -0.02, 2e-3);
  EXPECT_NEAR(out.twist.omega, 3.0 * 0.03, 1e-9);
  // Heading error is wrapped: a reference at +pi-0.1 seen from -pi+0.1 is 0.2 rad away the short way.
  c.reset({0, 0, -M_PI + 0.1});
  const ex::ControlOutput wrapped = c.compute(sample(0, 0, M_PI - 0.1), sample(0, 0, M_PI - 0.1), 0.0);
  EXPECT_NEAR(wrapped.error.theta, -0.2, 1e-9);
}

TEST(TrackingController, DeadReckonsFromEncoderCounts) {
  const kin::Vehicle v = load("west-asada-prototype");
  ex::TrackingController c(v, ex::ControllerParams{});
  c.reset({1, 2, 0});
  ex::TelemetryPayload t;
  c.on_telemetry(t);  // baseline
  // Sprockets turned in opposite senses by 500 counts: a pure rotation (eq. 29).
  t.encoder_counts[2] = 500;
  t.encoder_counts[3] = -500;
  c.on_telemetry(t);
  const double dpsi = 500 * 2 * M_PI / 2000.0;
  const double expected = kin::heading_change_from_sprockets(v.geometry, dpsi, -dpsi);
  EXPECT_NEAR(c.estimate().theta, expected, 1e-12);
  EXPECT_NEAR(c.estimate().x, 1, 1e-12);
  EXPECT_NEAR(c.estimate().y, 2, 1e-12);
  // Both rods by 1000 counts: x along the (rotated) body x by r * dphi.
  t.encoder_counts[0] = t.encoder_counts[1] = 1000;
  c.on_telemetry(t);
  const double dx = v.geometry.rod_radius * 1000 * 2 * M_PI / 2000.0;
  EXPECT_NEAR(c.estimate().x, 1 + dx * std::cos(expected), 1e-12);
  EXPECT_NEAR(c.estimate().y, 2 + dx * std::sin(expected), 1e-12);
}

TEST(TrackingController, FusesThePoseSensorWhenDeadReckoningHasDrifted) {
  const kin::Vehicle v = load("west-asada-prototype");
  ex::TrackingController c(v, ex::ControllerParams{});
  c.reset({0, 0, 0});
  ex::TelemetryPayload t;
  c.on_telemetry(t);
  for (int i = 1; i <= 100; ++i) {  // drive 1.57 m along x by the encoders
    t.sim_time_ns = static_cast<std::uint64_t>(i) * 10'000'000;
    t.encoder_counts[0] = t.encoder_counts[1] = i * 1000;
    c.on_telemetry(t);
  }
  const double x_dr = c.estimate().x;
  // The sensor says we are 5 cm short; repeated readings pull the estimate there.
  ex::PosePayload p{t.sim_time_ns, x_dr - 0.05, 0.0, 0.0, 0.002, 0.01};
  c.on_pose_measurement(p);
  const double after_one = c.estimate().x;
  EXPECT_LT(after_one, x_dr - 0.025);  // first reading: DR variance >> sensor variance
  for (int i = 0; i < 20; ++i) c.on_pose_measurement(p);
  EXPECT_NEAR(c.estimate().x, x_dr - 0.05, 0.002);
  EXPECT_NEAR(c.estimate().y, 0.0, 1e-9);
}

TEST(TrackingController, RejectsBadParams) {
  ex::ControllerParams p;
  p.rate_hz = 5000;
  EXPECT_FALSE(p.validate().empty());
  EXPECT_THROW(ex::TrackingController(load("factory-agv"), p), std::invalid_argument);
}
