// The simulated vehicle's physics: encoders, local loops, J, backlash, watchdog, stop and e-stop,
// and the friction-dependent drift of the centre of rotation.
#include "holoplan/executor/protocol.hpp"
#include "holoplan/executor/vehicle_plant.hpp"
#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}
void run(ex::VehiclePlant& p, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / 0.001));
  for (int i = 0; i < n; ++i) p.step(0.001);
}
void command(ex::VehiclePlant& p, const kin::MotorRates& m) { p.command(m.rate); }
}  // namespace

TEST(VehiclePlant, LocalLoopsTrackTheReferenceAndEncodersCountPerRevolution) {
  const kin::Vehicle v = prototype();
  ex::VehiclePlant p(v, ex::PlantParams{});
  const double w = 10.0;  // rad/s on every shaft
  kin::MotorRates m;
  for (double& r : m.rate) r = w;
  for (int i = 0; i < 1000; ++i) {  // 1 s, refreshing the command (watchdog)
    if (i % 10 == 0) command(p, m);
    p.step(0.001);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.true_velocity(i), w, 0.05 * w) << i;
    EXPECT_NEAR(p.measured_velocity(i), w, 0.1 * w) << i;
    // ~1 s at w (minus the spin-up): counts = angle * cpr / 2 pi, with 2000 counts per revolution.
    const double revolutions = p.encoder_count(i) / 2000.0;
    EXPECT_NEAR(revolutions * 2 * M_PI, w * 1.0, 0.05 * w) << i;
  }
}

TEST(VehiclePlant, TranslationFollowsTheJacobianWithoutSlip) {
  const kin::Vehicle v = prototype();
  ex::PlantParams pp;
  pp.body_noise = 0;
  pp.motor_noise = 0;
  ex::VehiclePlant p(v, pp);
  const kin::BodyTwist twist{0.1, -0.05, 0.0};
  const kin::MotorRates m = kin::motor_rates(kin::actuator_rates(v.geometry, twist));
  for (int i = 0; i < 2000; ++i) {
    if (i % 10 == 0) command(p, m);
    p.step(0.001);
  }
  // 2 s, less the loops' lag of a few ms.
  EXPECT_NEAR(p.pose().x, 0.2, 0.005);
  EXPECT_NEAR(p.pose().y, -0.1, 0.003);
  EXPECT_NEAR(p.pose().theta, 0.0, 1e-3);
  EXPECT_NEAR(p.pose().y / p.pose().x, -0.5, 0.01);  // direction exact: no coupling
}

TEST(VehiclePlant, UniformFrictionRotatesAboutTheCentreAndVariedFrictionMakesItDrift) {
  const kin::Vehicle v = prototype();
  const kin::BodyTwist spin{0, 0, 0.5};
  const kin::MotorRates m = kin::motor_rates(kin::actuator_rates(v.geometry, spin));
  auto spin_for = [&](double friction) {
    ex::PlantParams pp;
    pp.friction_variation = friction;
    pp.seed = 5;
    ex::VehiclePlant p(v, pp);
    for (int i = 0; i < 6000; ++i) {
      if (i % 10 == 0) command(p, m);
      p.step(0.001);
    }
    return p.pose();
  };
  const kin::Pose uniform = spin_for(0.0);
  const kin::Pose varied = spin_for(0.3);
  EXPECT_NEAR(uniform.theta, 3.0, 0.05);
  EXPECT_LT(std::hypot(uniform.x, uniform.y), 0.002);
  EXPECT_GT(std::hypot(varied.x, varied.y), 0.005);   // the centre of rotation wandered
  EXPECT_LT(varied.theta, uniform.theta - 0.02);      // the weaker track lost rotation
}

TEST(VehiclePlant, BacklashHidesAReversalFromTheBody) {
  const kin::Vehicle v = prototype();
  ex::PlantParams pp;
  pp.backlash_rad = 0.05;  // exaggerated
  pp.motor_noise = 0;
  pp.body_noise = 0;
  ex::VehiclePlant p(v, pp);
  kin::MotorRates fwd = kin::motor_rates(kin::actuator_rates(v.geometry, {0.05, 0, 0}));
  kin::MotorRates back = kin::motor_rates(kin::actuator_rates(v.geometry, {-0.05, 0, 0}));
  double lead_forwards = 0;
  for (int i = 0; i < 1000; ++i) {
    if (i % 10 == 0) command(p, i < 500 ? fwd : back);
    p.step(0.001);
    if (i == 450) lead_forwards = p.encoder_count(0) * 2 * M_PI / 2000.0 * v.geometry.rod_radius - p.pose().x;
  }
  // The encoders sit on the motor side: the body trails them by half the dead band, on the side of
  // the motion, so each reversal costs the body one whole backlash (0.05 rad * r) that they do not see.
  const double lead_backwards = p.encoder_count(0) * 2 * M_PI / 2000.0 * v.geometry.rod_radius - p.pose().x;
  const double half = 0.5 * 0.05 * v.geometry.rod_radius;
  const double quantum = 2 * M_PI / 2000.0 * v.geometry.rod_radius;
  EXPECT_NEAR(lead_forwards, half, quantum);
  EXPECT_NEAR(lead_backwards, -half, quantum);
}

TEST(VehiclePlant, WatchdogRampsToZeroWithoutCommands) {
  const kin::Vehicle v = prototype();
  ex::VehiclePlant p(v, ex::PlantParams{});
  kin::MotorRates m;
  for (double& r : m.rate) r = 10;
  command(p, m);
  bool tripped = false, rested = false;
  double trip_time = 0, rest_time = 0;
  for (int i = 0; i < 1000; ++i) {
    const ex::PlantEvent e = p.step(0.001);
    if (e == ex::PlantEvent::WatchdogTripped) {
      tripped = true;
      trip_time = p.time();
    }
    if (e == ex::PlantEvent::AtRestAfterWatchdog) {
      rested = true;
      rest_time = p.time();
    }
  }
  ASSERT_TRUE(tripped);
  ASSERT_TRUE(rested);
  EXPECT_NEAR(trip_time, 0.1, 0.0015);
  EXPECT_GT(rest_time, trip_time);
  EXPECT_LT(rest_time, trip_time + 0.2);
  EXPECT_TRUE(p.status() & ex::flag(ex::StatusFlag::WatchdogTripped));
  EXPECT_TRUE(p.at_rest());
  command(p, m);  // a new command clears the watchdog
  EXPECT_FALSE(p.status() & ex::flag(ex::StatusFlag::WatchdogTripped));
}

TEST(VehiclePlant, EStopLatchesUntilCleared) {
  const kin::Vehicle v = prototype();
  ex::VehiclePlant p(v, ex::PlantParams{});
  kin::MotorRates m;
  for (double& r : m.rate) r = 10;
  command(p, m);
  run(p, 0.05);
  p.estop();
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) command(p, m);  // ignored while latched
    p.step(0.001);
  }
  EXPECT_TRUE(p.status() & ex::flag(ex::StatusFlag::EStopLatched));
  EXPECT_TRUE(p.at_rest());
  p.clear_estop();
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) command(p, m);
    p.step(0.001);
  }
  EXPECT_FALSE(p.status() & ex::flag(ex::StatusFlag::EStopLatched));
  EXPECT_NEAR(p.true_velocity(0), 10, 0.5);
}

TEST(VehiclePlant, SameSeedSameRunDifferentSeedDifferentRun) {
  const kin::Vehicle v = prototype();
  auto final_x = [&](std::uint64_t seed) {
    ex::PlantParams pp;
    pp.seed = seed;
    pp.friction_variation = 0.2;
    ex::VehiclePlant p(v, pp);
    const kin::MotorRates m = kin::motor_rates(kin::actuator_rates(v.geometry, {0.05, 0.02, 0.3}));
    for (int i = 0; i < 1000; ++i) {
      if (i % 10 == 0) command(p, m);
      p.step(0.001);
    }
    return p.pose().x;
  };
  EXPECT_EQ(final_x(3), final_x(3));
  EXPECT_NE(final_x(3), final_x(4));
}

TEST(VehiclePlant, RejectsBadParams) {
  ex::PlantParams pp;
  pp.friction_variation = 0.95;
  EXPECT_FALSE(pp.validate().empty());
  EXPECT_THROW(ex::VehiclePlant(prototype(), pp), std::invalid_argument);
}
