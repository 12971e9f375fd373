// The constraint objects are the one definition of each limit: the solver's rows and the final check
// of a timed sample agree, and check_limits reports whatever the constraints it is given report.
#include "constraint.hpp"
#include "profile.hpp"

#include "holoplan/kinematics/jacobian.hpp"

#include "timing_paths_for_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace holoplan::timing {
namespace {
namespace kin = holoplan::kinematics;
using namespace holoplan::timing::testing;

struct Noted {
  double ratio;
  LimitFamily family;
  std::string limit;
};

class RecordingSink final : public RatioSink {
 public:
  void note(double ratio, LimitFamily family, const char* limit) override { notes.push_back({ratio, family, limit}); }
  std::vector<Noted> notes;
};

// The timed sample at a path point moving with path acceleration a and sdot^2 = b.
SampleState sample_at(const kin::Geometry& g, const PathPoint& p, double a, double b) {
  SampleState s;
  const double sdot = std::sqrt(b);
  s.velocity = p.dq * sdot;
  s.acceleration = p.dq * a + p.ddq * b;
  s.body = kin::world_to_body(p.q.z());
  s.actuator_rate = kin::world_to_actuator(g, p.q.z()) * s.velocity;
  s.actuator_accel = kin::world_to_actuator(g, p.q.z()) * s.acceleration +
                     kin::world_to_actuator_derivative(g, p.q.z()) * s.velocity * s.velocity.z();
  return s;
}

// Each row's |ca a + cb b + cv sqrt(b)| / limit equals the ratio that the same constraint's check()
// reports for the sample moving that way (rows and notes in the same order), at random points and motions.
TEST(PathConstraint, RowsAndSampleCheckAgreeOnEveryLimit) {
  const kin::Vehicle v = factory_agv();
  ASSERT_TRUE(v.motor && v.inertia);
  const auto constraints = vehicle_constraints(v, true);
  ASSERT_EQ(constraints.size(), 4u);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PathPoint p;
    p.q = Eigen::Vector3d(u(rng), u(rng), 3.0 * u(rng));
    p.dq = Eigen::Vector3d(u(rng), u(rng), u(rng));
    p.ddq = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double a = u(rng), b = 0.5 * (u(rng) + 1.0);
    const SampleState s = sample_at(v.geometry, p, a, b);
    for (const auto& c : constraints) {
      RecordingSink sink;
      c->check(s, sink);
      std::vector<ConstraintRow> rows(c->row_count());
      c->rows(p, rows.data());
      if (c->row_count() == 0) {
        // Speed-type: the sample is at sdot^2 = b, so the ratio squared is b / max_b (the tightest limit).
        const char* key = "";
        const double max_b = c->max_b(p, &key);
        double worst = 0.0;
        for (const Noted& n : sink.notes) worst = std::max(worst, n.ratio);
        if (std::isfinite(max_b)) EXPECT_NEAR(worst * worst, b / max_b, 1e-9 * (1.0 + b / max_b)) << c->name();
        ++compared;
        continue;
      }
      ASSERT_EQ(sink.notes.size(), rows.size()) << c->name();
      // Motor: the check notes current and voltage per actuator, the rows are all currents then all voltages.
      const bool motor = rows.size() == 6;
      for (size_t i = 0; i < rows.size(); ++i) {
        const ConstraintRow& r = rows[i];
        const double value = r.ca * a + r.cb * b + r.cv * std::sqrt(b);
        const Noted& n = sink.notes[motor ? (i % 3) * 2 + i / 3 : i];
        EXPECT_EQ(n.limit, r.limit) << c->name() << " row " << i;
        EXPECT_NEAR(n.ratio, std::abs(value) / r.hi, 1e-9 * (1.0 + n.ratio)) << c->name() << " row " << i;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200 * 10);
}

// A limit added as a constraint object reaches the final check's report without touching check_limits.
class TestLimit final : public PathConstraint {
 public:
  const char* name() const override { return "test limit"; }
  void check(const SampleState& s, RatioSink& sink) const override {
    sink.note(std::abs(s.velocity.x()) / 0.1, LimitFamily::Speed, "test_limit");
  }
};

TEST(CheckLimits, ReportsTheRatiosOfTheConstraintsItIsGiven) {
  const kin::Vehicle v = factory_agv();
  kin::TimedTrajectory t;
  std::vector<Eigen::Vector3d> acceleration;
  for (int k = 0; k < 5; ++k) {
    kin::TrajectorySample s;
    s.t = 0.1 * k;
    s.velocity = kin::world_twist_from(Eigen::Vector3d(k == 3 ? 0.3 : 0.05, 0.0, 0.0));
    t.samples.push_back(s);
    acceleration.push_back(Eigen::Vector3d::Zero());
  }
  std::vector<std::unique_ptr<PathConstraint>> constraints;
  constraints.push_back(std::make_unique<TestLimit>());
  std::vector<double> slow;
  const LimitReport r = check_limits(t, acceleration, constraints, v, false, &slow);
  EXPECT_EQ(r.worst_limit, "test_limit");
  EXPECT_NEAR(r.max_ratio, 3.0, 1e-12);
  EXPECT_NEAR(r.speed, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.worst_time, 0.3);
  EXPECT_EQ(r.acceleration, 0.0);  // no acceleration constraint given
  ASSERT_EQ(slow.size(), 5u);
  EXPECT_NEAR(slow[3], 3.0, 1e-12);
  EXPECT_EQ(slow[2], 1.0);
}

}  // namespace
}  // namespace holoplan::timing
