// render_profiles: motor, slip and twist curves land where the panels' frames say, limits are lines.
#include "render/profiles.hpp"

#include "holoplan/kinematics/jacobian.hpp"
#include "holoplan/kinematics/slip.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace holoplan::render {
namespace {
namespace kin = holoplan::kinematics;
using test::nearest_distance;
using test::Picture;

class RenderProfiles : public ::testing::Test {
 protected:
  void SetUp() override {
    vehicle_ = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/factory-agv.yaml");
    // Translating and turning at once: the body-frame rates swing with the heading.
    trajectory_ = test::constant_velocity(vehicle_.geometry, {0.0, 0.0, 0.0}, {0.3, 0.2, 0.3}, 12.0, 0.02);
  }
  std::string out(const std::string& ext = "png") {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    files_.push_back(test::temp_dir() + "/holoplan_profiles_" + name + "_" + std::to_string(::getpid()) + "." + ext);
    return files_.back();
  }
  void TearDown() override {
    if (!std::getenv("HOLOPLAN_KEEP_PICTURES")) for (const std::string& f : files_) std::remove(f.c_str());
  }
  kin::Vehicle vehicle_;
  kin::TimedTrajectory trajectory_;
  std::vector<std::string> files_;
};

// Some pixel of a dashed line within `half` pixels left or right of (u, v) has colour `c`.
bool dashed_line_near(const Picture& pic, double u, double v, const Rgb& c, int half = 7, int tolerance = 10) {
  for (int du = -half; du <= half; ++du) {
    if (nearest_distance(pic, u + du, v, c, 1) <= tolerance) return true;
  }
  return false;
}

TEST_F(RenderProfiles, CurvesAndLimitsLandWhereTheFramesSay) {
  const std::string file = out();
  const ProfileLayout layout = render_profiles(trajectory_, vehicle_, file);
  const Picture pic = test::read_png(file);
  ASSERT_EQ(pic.width, ProfileOptions{}.width_px);
  ASSERT_EQ(pic.height, ProfileOptions{}.height_px);
  const kin::Limits& lim = vehicle_.limits;

  // Every limit is inside its panel's range and drawn as a (dashed, black) line.
  for (const auto& [frame, limit] : {std::pair{&layout.rod, lim.rod_speed}, {&layout.sprocket, lim.sprocket_speed}}) {
    EXPECT_GT(frame->y_max, limit);
    EXPECT_LT(frame->y_min, -limit);
    for (double t : {2.0, 6.0, 10.0}) {
      EXPECT_TRUE(dashed_line_near(pic, frame->u(t), frame->v(limit), colors::kLimit)) << "+limit at t = " << t;
      EXPECT_TRUE(dashed_line_near(pic, frame->u(t), frame->v(-limit), colors::kLimit)) << "-limit at t = " << t;
    }
  }
  EXPECT_DOUBLE_EQ(layout.slip.y_min, 0.0);
  for (double t : {2.0, 6.0, 10.0}) {
    EXPECT_TRUE(dashed_line_near(pic, layout.slip.u(t), layout.slip.v(lim.slip_speed), colors::kLimit)) << t;
  }

  int checked = 0;
  for (std::size_t i = 25; i + 25 < trajectory_.samples.size(); i += 37) {
    const kin::TrajectorySample& s = trajectory_.samples[i];
    const kin::BodyTwist b = kin::to_body(s.velocity, s.pose.theta);
    // Both rod motors run at phi_dot: the rear's dashes lie over the front's line and blend with it,
    // hence the wider tolerance (the background is white or light grey, far from both).
    const double ur = layout.rod.u(s.t), vr = layout.rod.v(s.actuators.phi_dot);
    EXPECT_LE(std::min(nearest_distance(pic, ur, vr, colors::kRodFront), nearest_distance(pic, ur, vr, colors::kRodRear)), 40)
        << "rod at t = " << s.t;
    // Sprocket curves, where they are apart (the later curve covers the earlier where they cross).
    const double vf = layout.sprocket.v(s.actuators.psi_f_dot), vq = layout.sprocket.v(s.actuators.psi_r_dot);
    if (std::fabs(vf - vq) > 5.0) {
      EXPECT_LE(nearest_distance(pic, layout.sprocket.u(s.t), vf, colors::kSprocketFront), 20) << "front at t = " << s.t;
      EXPECT_LE(nearest_distance(pic, layout.sprocket.u(s.t), vq, colors::kSprocketRear), 20) << "rear at t = " << s.t;
      ++checked;
    }
    EXPECT_LE(nearest_distance(pic, layout.slip.u(s.t), layout.slip.v(kin::slip_speed(vehicle_.geometry, b.omega)),
                               colors::kSlip), 20)
        << "slip at t = " << s.t;
    EXPECT_LE(nearest_distance(pic, layout.twist.u(s.t), layout.twist.v(b.omega), colors::kTwistOmega), 20) << s.t;
    const double vx = layout.twist.v(b.vx), vy = layout.twist.v(b.vy);
    if (std::fabs(vx - vy) > 5.0 && std::fabs(vx - layout.twist.v(b.omega)) > 5.0 &&
        std::fabs(vy - layout.twist.v(b.omega)) > 5.0) {
      EXPECT_LE(nearest_distance(pic, layout.twist.u(s.t), vx, colors::kTwistVx), 20) << "v_x at t = " << s.t;
      EXPECT_LE(nearest_distance(pic, layout.twist.u(s.t), vy, colors::kTwistVy), 20) << "v_y at t = " << s.t;
    }
  }
  EXPECT_GT(checked, 5);
  // Panels are stacked without overlap, sharing the time axis.
  EXPECT_LT(layout.rod.area.top + layout.rod.area.height, layout.sprocket.area.top);
  EXPECT_LT(layout.slip.area.top + layout.slip.area.height, layout.twist.area.top);
  EXPECT_DOUBLE_EQ(layout.rod.u(3.0), layout.twist.u(3.0));
}

TEST_F(RenderProfiles, ExecutedIsDrawnOverThePlan) {
  // An executed run that turned faster: its slip speed sits above the plan's.
  const kin::TimedTrajectory executed =
      test::constant_velocity(vehicle_.geometry, {0.0, 0.0, 0.0}, {0.3, 0.2, 0.6}, 12.0, 0.02);
  ProfileOptions options;
  options.executed = &executed;
  options.width_px = 1400;
  options.height_px = 1100;
  const std::string file = out();
  const ProfileLayout layout = render_profiles(trajectory_, vehicle_, file, options);
  const Picture pic = test::read_png(file);
  EXPECT_EQ(pic.width, 1400);
  const double slip_exec = kin::slip_speed(vehicle_.geometry, 0.6), slip_plan = kin::slip_speed(vehicle_.geometry, 0.3);
  EXPECT_GT(layout.slip.y_max, slip_exec);
  for (double t : {3.0, 7.0}) {
    EXPECT_TRUE(dashed_line_near(pic, layout.slip.u(t), layout.slip.v(slip_exec), colors::kSlip, 5, 25)) << t;
    EXPECT_LE(nearest_distance(pic, layout.slip.u(t), layout.slip.v(slip_plan), colors::kSlip), 20) << t;
  }
}

TEST_F(RenderProfiles, SvgAndBadInput) {
  EXPECT_NO_THROW(render_profiles(trajectory_, vehicle_, out("svg")));
  kin::TimedTrajectory one;
  one.samples.push_back(trajectory_.samples.front());
  const std::string file = out();
  try {
    render_profiles(one, vehicle_, file);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  kin::Vehicle broken = vehicle_;
  broken.limits.rod_speed = -1.0;
  EXPECT_THROW(render_profiles(trajectory_, broken, file), std::invalid_argument);
  ProfileOptions tiny;
  tiny.height_px = 100;
  EXPECT_THROW(render_profiles(trajectory_, vehicle_, file, tiny), std::invalid_argument);
  EXPECT_THROW(render_profiles(trajectory_, vehicle_, "profiles.gif"), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::render
