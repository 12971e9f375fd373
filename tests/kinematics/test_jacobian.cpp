#include "holoplan/kinematics/jacobian.hpp"

#include "vehicles_for_tests.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <cmath>
#include <random>

namespace holoplan::kinematics {
namespace {

TEST(Jacobian, MatchesEquation16Entries) {
  const Geometry g = testing::prototype().geometry;
  const double k = g.sprocket_radius * g.contact_height / (g.contact_height - g.ball_radius);
  const Eigen::Matrix3d j = jacobian(g);
  EXPECT_DOUBLE_EQ(j(0, 0), g.rod_radius);
  EXPECT_DOUBLE_EQ(j(1, 1), -k / 2);
  EXPECT_DOUBLE_EQ(j(1, 2), -k / 2);
  EXPECT_DOUBLE_EQ(j(2, 1), -k / g.wheelbase);
  EXPECT_DOUBLE_EQ(j(2, 2), k / g.wheelbase);
  EXPECT_EQ(j(0, 1), 0.0);
  EXPECT_EQ(j(1, 0), 0.0);
}

TEST(Jacobian, InverseTimesJacobianIsIdentityForRandomGeometries) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const Geometry g = testing::random_geometry(rng);
    EXPECT_TRUE((jacobian(g) * inverse_jacobian(g)).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_TRUE((inverse_jacobian(g) * jacobian(g)).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_TRUE(inverse_jacobian(g).isApprox(jacobian(g).inverse(), 1e-12));
  }
}

TEST(Jacobian, ScalarFormsAgreeWithMatricesOnRandomTwists) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const Geometry g = testing::random_geometry(rng);
    const BodyTwist v{u(rng), u(rng), u(rng)};
    const ActuatorRates a = actuator_rates(g, v);
    EXPECT_TRUE(to_vector(a).isApprox(inverse_jacobian(g) * to_vector(v), 1e-12));
    const BodyTwist back = body_twist(g, a);
    EXPECT_NEAR(back.vx, v.vx, 1e-12);
    EXPECT_NEAR(back.vy, v.vy, 1e-12);
    EXPECT_NEAR(back.omega, v.omega, 1e-12);
  }
}

TEST(Jacobian, PureMotionsUseTheRightActuators) {
  const Geometry g = testing::prototype().geometry;
  // Along body x only the rods turn (eq. 10).
  const ActuatorRates x = actuator_rates(g, {0.1, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(x.phi_dot, 0.1 / g.rod_radius);
  EXPECT_EQ(x.psi_f_dot, 0.0);
  EXPECT_EQ(x.psi_r_dot, 0.0);
  // Along body y both belts run together (eq. 13), against the sign of v_y.
  const ActuatorRates y = actuator_rates(g, {0.0, 0.1, 0.0});
  EXPECT_EQ(y.phi_dot, 0.0);
  EXPECT_DOUBLE_EQ(y.psi_f_dot, y.psi_r_dot);
  EXPECT_LT(y.psi_f_dot, 0.0);
  // Rotation drives the belts in opposite directions (eq. 15).
  const ActuatorRates w = actuator_rates(g, {0.0, 0.0, 0.5});
  EXPECT_DOUBLE_EQ(w.psi_f_dot, -w.psi_r_dot);
}

TEST(Transform, IsOrthonormalAndMapsWorldToBody) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 200; ++i) {
    const double th = u(rng);
    const Eigen::Matrix3d t = world_to_body(th);
    EXPECT_TRUE((t * t.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(t.determinant(), 1.0, 1e-12);
    const WorldTwist w{u(rng), u(rng), u(rng)};
    const BodyTwist b = to_body(w, th);
    EXPECT_TRUE(to_vector(b).isApprox(t * to_vector(w), 1e-12));
    const WorldTwist back = to_world(b, th);
    EXPECT_NEAR(back.x_dot, w.x_dot, 1e-12);
    EXPECT_NEAR(back.y_dot, w.y_dot, 1e-12);
  }
  // At theta = 90 deg the body x axis points along world y.
  const BodyTwist b = to_body(WorldTwist{0.0, 1.0, 0.0}, M_PI / 2);
  EXPECT_NEAR(b.vx, 1.0, 1e-12);
  EXPECT_NEAR(b.vy, 0.0, 1e-12);
}

TEST(Transform, WorldToActuatorDerivativeMatchesFiniteDifference) {
  const Geometry g = testing::factory_agv().geometry;
  for (double th : {-2.0, 0.0, 0.3, 1.7, 4.0}) {
    const double h = 1e-6;
    const Eigen::Matrix3d fd = (world_to_actuator(g, th + h) - world_to_actuator(g, th - h)) / (2 * h);
    EXPECT_TRUE(world_to_actuator_derivative(g, th).isApprox(fd, 1e-6));
    EXPECT_TRUE(world_to_actuator(g, th).isApprox(inverse_jacobian(g) * world_to_body(th), 1e-14));
  }
}

TEST(Motors, FourMotorsFromThreeActuatorRates) {
  const ActuatorRates u{1.5, -2.0, 3.0};
  const MotorRates m = motor_rates(u);
  EXPECT_EQ(m[Motor::RodFront], 1.5);
  EXPECT_EQ(m[Motor::RodRear], 1.5);
  EXPECT_EQ(m[Motor::SprocketFront], -2.0);
  EXPECT_EQ(m[Motor::SprocketRear], 3.0);
  const ActuatorRates back = actuator_rates(m);
  EXPECT_EQ(back.phi_dot, 1.5);
  EXPECT_EQ(back.psi_r_dot, 3.0);
  EXPECT_STREQ(to_string(Motor::SprocketRear), "sprocket_rear");
}

}  // namespace
}  // namespace holoplan::kinematics
