// Path geometry for the timing: interpolation, derivatives, C2 continuity, corners, validation.
#include "path_spline.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace holoplan::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing::testing;

PathGeometryOptions options(double w = 0.35) {
  PathGeometryOptions o;
  o.rotation_weight = w;
  return o;
}

TEST(PathSpline, PassesThroughThePosesAtTheirChordLengths) {
  const kin::Path path = s_curve(3.0, 1.0, 40);
  const PathSpline sp(path, 0.35);
  ASSERT_EQ(sp.knots().size(), path.size());
  double s = 0.0;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const double dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y;
      const double dt = 0.35 * (path[i].theta - path[i - 1].theta);
      s += std::sqrt(dx * dx + dy * dy + dt * dt);
    }
    EXPECT_NEAR(sp.knots()[i], s, 1e-12);
    const Eigen::Vector3d q = sp.position(s);
    EXPECT_NEAR(q.x(), path[i].x, 1e-12);
    EXPECT_NEAR(q.y(), path[i].y, 1e-12);
    EXPECT_NEAR(q.z(), path[i].theta, 1e-12);
  }
}

TEST(PathSpline, DerivativesMatchFiniteDifferencesAndAreContinuousAtKnots) {
  const PathSpline sp(arc(1.0, 2.0, 25), 0.2);
  const double h = 1e-6;
  for (double s = 0.01; s < sp.length() - 0.01; s += 0.037) {
    Eigen::Vector3d q, dq, ddq, qp, dqp, ddqp, qm, dqm, ddqm;
    sp.evaluate(s, q, dq, ddq);
    sp.evaluate(s + h, qp, dqp, ddqp);
    sp.evaluate(s - h, qm, dqm, ddqm);
    EXPECT_LT((dq - (qp - qm) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((ddq - (dqp - dqm) / (2 * h)).norm(), 1e-4);
  }
  for (size_t k = 1; k + 1 < sp.knots().size(); ++k) {
    Eigen::Vector3d q0, d0, dd0, q1, d1, dd1;
    sp.evaluate(sp.knots()[k] - 1e-9, q0, d0, dd0);
    sp.evaluate(sp.knots()[k] + 1e-9, q1, d1, dd1);
    EXPECT_LT((d1 - d0).norm(), 1e-6);
    EXPECT_LT((dd1 - dd0).norm(), 1e-6);
  }
}

TEST(PathSpline, StraightLineHasConstantTangentAndNoCurvature) {
  const PathSpline sp(straight(2.0, 0.4, 0.3, 7), 0.5);
  for (double s = 0.0; s <= sp.length(); s += 0.1) {
    Eigen::Vector3d q, dq, ddq;
    sp.evaluate(s, q, dq, ddq);
    EXPECT_NEAR(dq.x(), std::cos(0.3), 1e-12);
    EXPECT_NEAR(dq.y(), std::sin(0.3), 1e-12);
    EXPECT_NEAR(dq.z(), 0.0, 1e-12);
    EXPECT_LT(ddq.norm(), 1e-9);
  }
}

TEST(PathSpline, SpinInPlaceHasTheSlipLengthAndAUnitTangentInTheMetric) {
  const double w = 0.08;
  const PathSpline sp(spin(3.0), w);
  EXPECT_NEAR(sp.length(), w * 3.0, 1e-12);
  Eigen::Vector3d q, dq, ddq;
  sp.evaluate(0.5 * sp.length(), q, dq, ddq);
  EXPECT_NEAR(dq.z() * w, 1.0, 1e-12);
}

TEST(PathGeometry, SharpCornersSplitThePathIntoPiecesThatMeetAtRest) {
  const kin::Path path = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0}};
  const PathGeometry g = build_path_geometry(path, options());
  ASSERT_EQ(g.pieces.size(), 2u);
  EXPECT_EQ(g.piece_first_pose[1], 2);
  // Split pieces are straight: the spline does not overshoot the corner.
  EXPECT_LT(g.max_deviation, 1e-12);
  // Without the split (corner angle pi) a single spline overshoots.
  PathGeometryOptions o = options();
  o.corner_angle = 3.14159265358979323846;
  const PathGeometry one = build_path_geometry(path, o);
  ASSERT_EQ(one.pieces.size(), 1u);
  EXPECT_GT(one.max_deviation, 0.01);
}

TEST(PathGeometry, RestPosesSplitTheSplineAndStraightenTheSegmentBetweenThem) {
  const kin::Path path = {{0, 0, 0}, {0.5, 0, 0}, {1.0, 0.05, 0}, {1.5, 0, 0}, {2.0, 0, 0}};
  const PathGeometry one = build_path_geometry(path, options());
  ASSERT_EQ(one.pieces.size(), 1u);  // the kinks are below the corner angle
  EXPECT_GT(one.max_deviation, 1e-3);
  PathGeometryOptions o = options();
  o.rest_poses = {1, 2, 3};
  const PathGeometry split = build_path_geometry(path, o);
  ASSERT_EQ(split.pieces.size(), 4u);
  EXPECT_EQ(split.piece_first_pose, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LT(split.max_deviation, 1e-12);  // every piece is a straight segment
  o.rest_poses = {2, 1};
  EXPECT_THROW(build_path_geometry(path, o), std::invalid_argument);
}

TEST(PathGeometry, SpinThenSlideIsACorner) {
  const PathGeometry g = build_path_geometry({{0, 0, 0}, {0, 0, 1.0}, {1, 0, 1.0}}, options());
  EXPECT_EQ(g.pieces.size(), 2u);
}

TEST(PathGeometry, DensePlannerPathStaysCloseToItsPolyline) {
  std::mt19937_64 rng(7);
  const PathGeometry g = build_path_geometry(planner_like(rng), options());
  EXPECT_EQ(g.pieces.size(), 1u);
  EXPECT_LT(g.max_deviation, 0.002);
  EXPECT_GT(g.max_deviation, 0.0);
  EXPECT_LT(g.max_heading_deviation, 0.01);
}

TEST(PathGeometry, BadPathsNameTheRow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto message = [](const kin::Path& p) {
    try {
      build_path_geometry(p, options());
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{0, 0, 0}}).find("at least two poses"), std::string::npos);
  EXPECT_NE(message({}).find("at least two poses"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, nan, 0}}).find("row 2: non-finite"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}).find("rows 2 and 3: repeated pose"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {2, 0, 4.0}}).find("rows 2 and 3: heading jumps"), std::string::npos);
  EXPECT_EQ(validate_path({{0, 0, 0}, {1, 0, 3.0}}), "");
  PathGeometryOptions bad = options();
  bad.rotation_weight = 0.0;
  EXPECT_THROW(build_path_geometry(straight(1.0), bad), std::invalid_argument);
}

}  // namespace
}  // namespace holoplan::timing
