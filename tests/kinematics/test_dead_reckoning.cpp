#include "holoplan/kinematics/dead_reckoning.hpp"

#include "vehicles_for_tests.hpp"

#include <gtest/gtest.h>
#include <cmath>
#include <functional>
#include <iostream>

namespace holoplan::kinematics {
namespace {

// Actuator angles as smooth functions of time, and their rates.
struct Motion {
  std::function<ActuatorRates(double)> rates;
  std::function<ActuatorRates(double)> angles;  // integral of rates from 0
};

// Ground truth by RK4 on the world velocity with a step far below the control period.
Pose ground_truth(const Geometry& g, const Motion& m, double t_end) {
  const double h = 1e-5;
  Pose p;
  auto f = [&](double t, const Pose& q) {
    const WorldTwist w = to_world(body_twist(g, m.rates(t)), q.theta);
    return Pose{w.x_dot, w.y_dot, w.theta_dot};
  };
  const int n = static_cast<int>(std::round(t_end / h));
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Pose k1 = f(t, p);
    const Pose k2 = f(t + h / 2, {p.x + h / 2 * k1.x, p.y + h / 2 * k1.y, p.theta + h / 2 * k1.theta});
    const Pose k3 = f(t + h / 2, {p.x + h / 2 * k2.x, p.y + h / 2 * k2.y, p.theta + h / 2 * k2.theta});
    const Pose k4 = f(t + h, {p.x + h * k3.x, p.y + h * k3.y, p.theta + h * k3.theta});
    p.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    p.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    p.theta += h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
  }
  return p;
}

struct Errors {
  double trapezoidal = 0.0, exact = 0.0, heading = 0.0;
};

Errors dead_reckon(const Geometry& g, const Motion& m, double t_end, double dt) {
  Pose trap, exact;
  const ActuatorRates start = m.angles(0.0);
  const int n = static_cast<int>(std::round(t_end / dt));
  for (int i = 0; i < n; ++i) {
    const double t1 = i * dt, t2 = (i + 1) * dt;
    const ActuatorRates a1 = m.angles(t1), a2 = m.angles(t2);
    // Heading from absolute sprocket angles, eq. (29).
    const double theta2 = heading_change_from_sprockets(g, a2.psi_f_dot - start.psi_f_dot, a2.psi_r_dot - start.psi_r_dot);
    trap = dead_reckon_trapezoidal(trap, body_twist(g, m.rates(t1)), body_twist(g, m.rates(t2)), theta2, dt);
    exact = dead_reckon_exact(exact, g, a2.phi_dot - a1.phi_dot, a2.psi_f_dot - a1.psi_f_dot,
                              a2.psi_r_dot - a1.psi_r_dot);
  }
  const Pose truth = ground_truth(g, m, t_end);
  return {std::hypot(trap.x - truth.x, trap.y - truth.y), std::hypot(exact.x - truth.x, exact.y - truth.y),
          std::abs(exact.theta - truth.theta)};
}

TEST(DeadReckoning, HeadingFromSprocketsMatchesIntegratedOmega) {
  const Geometry g = testing::prototype().geometry;
  // Constant sprocket rates: theta(t) = omega t with omega from eq. (15).
  const ActuatorRates u{3.0, -2.0, 5.0};
  const double omega = body_twist(g, u).omega;
  for (double t : {0.1, 1.0, 7.5}) {
    EXPECT_NEAR(heading_change_from_sprockets(g, u.psi_f_dot * t, u.psi_r_dot * t), omega * t, 1e-12);
  }
}

TEST(DeadReckoning, ExactUpdateIsExactForConstantTwistAndTrapezoidIsNot) {
  const Geometry g = testing::prototype().geometry;
  const ActuatorRates u{20.0, -6.0, 4.0};  // a circle
  const Motion m{[u](double) { return u; },
                 [u](double t) { return ActuatorRates{u.phi_dot * t, u.psi_f_dot * t, u.psi_r_dot * t}; }};
  const Errors e = dead_reckon(g, m, 10.0, 0.01);
  std::cout << "[ circle 10 s, 100 Hz ] trapezoidal " << e.trapezoidal << " m, exact " << e.exact << " m\n";
  EXPECT_LT(e.exact, 1e-9);
  EXPECT_GT(e.trapezoidal, 10 * e.exact);
  EXPECT_LT(e.trapezoidal, 1e-3);
  EXPECT_LT(e.heading, 1e-9);
}

TEST(DeadReckoning, BothUpdatesTrackCurvedMotionsAndErrorsShrinkWithPeriod) {
  const Geometry g = testing::factory_agv().geometry;
  const Motion m{
      [](double t) { return ActuatorRates{30.0 * std::sin(0.7 * t), 4.0 * std::cos(0.5 * t), -3.0 + 2.0 * std::sin(1.3 * t)}; },
      [](double t) {
        return ActuatorRates{30.0 / 0.7 * (1 - std::cos(0.7 * t)), 4.0 / 0.5 * std::sin(0.5 * t),
                             -3.0 * t + 2.0 / 1.3 * (1 - std::cos(1.3 * t))};
      }};
  const Errors coarse = dead_reckon(g, m, 12.0, 0.02);
  const Errors fine = dead_reckon(g, m, 12.0, 0.005);
  std::cout << "[ curved 12 s, 50 Hz ] trapezoidal " << coarse.trapezoidal << " m, exact " << coarse.exact << " m\n"
            << "[ curved 12 s, 200 Hz ] trapezoidal " << fine.trapezoidal << " m, exact " << fine.exact << " m\n";
  EXPECT_LT(coarse.trapezoidal, 5e-3);
  EXPECT_LT(coarse.exact, 5e-3);
  EXPECT_LT(fine.trapezoidal, coarse.trapezoidal / 4);
  EXPECT_LT(fine.exact, coarse.exact / 4);
  EXPECT_LT(fine.heading, 1e-9);
}

TEST(DeadReckoning, TwistBetweenInvertsTheExponential) {
  const Pose a{1.0, -2.0, 0.7};
  for (const BodyTwist v : {BodyTwist{0.4, 0.1, 0.9}, BodyTwist{-0.2, 0.5, 0.0}, BodyTwist{0.0, 0.0, -2.5}}) {
    const Pose b = integrate_constant_twist(a, v, 1.0);
    const BodyTwist w = twist_between(a, b);
    EXPECT_NEAR(w.vx, v.vx, 1e-12);
    EXPECT_NEAR(w.vy, v.vy, 1e-12);
    EXPECT_NEAR(w.omega, v.omega, 1e-12);
  }
}

}  // namespace
}  // namespace holoplan::kinematics
