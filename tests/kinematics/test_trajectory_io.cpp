#include "holoplan/kinematics/trajectory_io.hpp"

#include "vehicles_for_tests.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <stdlib.h>

namespace holoplan::kinematics {
namespace {

TimedTrajectory circle(const Geometry& g) {
  TimedTrajectory t;
  for (int i = 0; i <= 100; ++i) {
    const double time = 0.01 * i, a = 0.5 * time;
    TrajectorySample s;
    s.t = time;
    s.pose = {std::cos(a), std::sin(a), a};
    s.velocity = {-0.5 * std::sin(a), 0.5 * std::cos(a), 0.5};
    t.samples.push_back(s);
  }
  fill_actuator_rates(g, t);
  return t;
}

TEST(TrajectoryIo, CsvRoundTripKeepsEveryColumn) {
  const Vehicle v = testing::prototype();
  const TimedTrajectory t = circle(v.geometry);
  const std::string path = ::testing::TempDir() + "traj.csv";
  write_trajectory_csv(path, t);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot");
  const TimedTrajectory back = read_trajectory_csv(path);
  ASSERT_EQ(back.samples.size(), t.samples.size());
  for (size_t i = 0; i < t.samples.size(); ++i) {
    EXPECT_NEAR(back.samples[i].pose.y, t.samples[i].pose.y, 1e-8);
    EXPECT_NEAR(back.samples[i].actuators.psi_r_dot, t.samples[i].actuators.psi_r_dot, 1e-6);
  }
}

TEST(TrajectoryIo, InterpolationIsExactAtSamplesAndSmoothBetween) {
  const TimedTrajectory t = circle(testing::prototype().geometry);
  const TrajectorySample s = t.at(0.505);
  EXPECT_NEAR(s.pose.x, std::cos(0.2525), 1e-7);
  EXPECT_NEAR(s.pose.theta, 0.2525, 1e-9);
  EXPECT_DOUBLE_EQ(t.at(0.3).pose.y, t.samples[30].pose.y);
  EXPECT_DOUBLE_EQ(t.at(-1.0).t, 0.0);
  EXPECT_DOUBLE_EQ(t.at(9.0).t, 1.0);
}

TEST(TrajectoryIo, JsonCarriesVehicleAndLimits) {
  const Vehicle v = testing::prototype();
  const std::string path = ::testing::TempDir() + "traj.json";
  write_trajectory_json(path, circle(v.geometry), v);
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  EXPECT_EQ(j["vehicle"], "west-asada-prototype");
  EXPECT_EQ(j["limits"]["slip_speed"], v.limits.slip_speed);
  EXPECT_EQ(j["columns"].size(), 10u);
  EXPECT_EQ(j["samples"].size(), 101u);
}

// Issue 22 item 16: read what you write; the JSON reads back exactly, and its errors name the sample.
TEST(TrajectoryIo, JsonRoundTripAndErrorsNameTheSample) {
  const Vehicle v = testing::prototype();
  const TimedTrajectory t = circle(v.geometry);
  const std::string path = ::testing::TempDir() + "traj_round.json";
  write_trajectory_json(path, t, v);
  for (const TimedTrajectory& back : {read_trajectory_json(path), read_trajectory_file(path)}) {
    ASSERT_EQ(back.samples.size(), t.samples.size());
    for (size_t i = 0; i < t.samples.size(); ++i) {
      EXPECT_EQ(back.samples[i].t, t.samples[i].t);
      EXPECT_EQ(back.samples[i].pose.theta, t.samples[i].pose.theta);
      EXPECT_EQ(back.samples[i].actuators.phi_dot, t.samples[i].actuators.phi_dot);
    }
  }
  auto error_of = [](const std::string& name, const std::string& text) {
    const std::string file = ::testing::TempDir() + name;
    std::ofstream(file) << text;
    try {
      read_trajectory_file(file);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string columns = R"("columns":["t","x","y","theta","xdot","ydot","thetadot","phi_dot","psi_f_dot","psi_r_dot"])";
  EXPECT_NE(error_of("bad1.json", "{\"samples\": []}").find("\"columns\""), std::string::npos);
  EXPECT_NE(error_of("bad2.json", R"({"columns":["t","x"],"samples":[]})").find("'y'"), std::string::npos);
  EXPECT_NE(error_of("bad3.json", "{" + columns + R"(,"samples":[[0,0,0,0,0,0,0,0,0,0],[1,0,null,0,0,0,0,0,0,0]]})")
                .find("samples[1][2] is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("bad4.json", "{" + columns + R"(,"samples":[[1,0,0,0,0,0,0,0,0,0],[1,0,0,0,0,0,0,0,0,0]]})")
                .find("samples[1]: time does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("bad5.json", "{\"columns\": [").find("not valid JSON"), std::string::npos);
}

TEST(TrajectoryIo, PathCsvRoundTripAndErrorsNameTheLine) {
  const std::string path = ::testing::TempDir() + "path.csv";
  write_path_csv(path, {{0, 0, 0}, {1, 2, 3.5}});
  const Path p = read_path_csv(path);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p[1].theta, 3.5);

  const std::string bad = ::testing::TempDir() + "bad_path.csv";
  std::ofstream(bad) << "x,y,theta\n0,0,0\n1,nan,0\n";
  try {
    read_path_csv(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3: column 'y'"), std::string::npos) << e.what();
  }
  std::ofstream(bad) << "x,theta\n0,0\n";
  EXPECT_THROW(read_path_csv(bad), std::runtime_error);
  std::ofstream(bad) << "t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot\n1,0,0,0,0,0,0,0,0,0\n0.5,0,0,0,0,0,0,0,0,0\n";
  EXPECT_THROW(read_trajectory_csv(bad), std::runtime_error);
}

// Regression: a subnormal value (4.9e-324, from a spline's round-off) was rejected as "not a number".
TEST(TrajectoryIo, SubnormalValuesAreNumbers) {
  const std::string path = ::testing::TempDir() + "subnormal.csv";
  std::ofstream(path) << "t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot\n"
                      << "0,0,0,0,0,0,4.9e-324,0,0,0\n0.01,0,0,0,0,0,0,0,0,0\n";
  const TimedTrajectory t = read_trajectory_csv(path);
  EXPECT_GT(t.samples[0].velocity.theta_dot, 0.0);
  EXPECT_LT(t.samples[0].velocity.theta_dot, 1e-300);
}

TEST(TrajectoryIo, NumbersAreWrittenAsPrintfsNineSignificantDigits) {
  const std::vector<double> values = {0.0, -0.0, 0.1, -2.5, 1.0 / 3.0, 123456789012.0, 1e-10, 4.9e-324,
                                      6.283185307179586, 1e300};
  Path poses;
  std::string expected = "x,y,theta\n";
  for (double v : values) {
    poses.push_back({v, -v, 2.0 * v});
    char line[128];
    std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g\n", v, -v, 2.0 * v);
    expected += line;
  }
  const std::string path = ::testing::TempDir() + "digits.csv";
  write_path_csv(path, poses);
  std::ifstream in(path);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, expected);
}

// Issue 22 (class of items 5-7): a NaN heading was written as "-nan" (CSV) or null (JSON).
TEST(TrajectoryIo, Issue22WritersRefuseNonFiniteValuesAndWriteNothing) {
  const Vehicle v = testing::prototype();
  char name[] = "/tmp/holoplan_traj_io_XXXXXX";
  ASSERT_NE(::mkdtemp(name), nullptr);
  const std::string dir = name;
  TimedTrajectory t = circle(v.geometry);
  t.samples[7].pose.theta = std::nan("");
  EXPECT_EQ(find_non_finite(t), "sample 8: theta is not finite");
  EXPECT_THROW(write_trajectory_csv(dir + "/t.csv", t), std::domain_error);
  EXPECT_THROW(write_trajectory_json(dir + "/t.json", t, v), std::domain_error);
  t.samples[7].pose.theta = 0.0;
  t.samples[3].actuators.psi_r_dot = INFINITY;
  EXPECT_THROW(write_trajectory_csv(dir + "/t.csv", t), std::domain_error);
  Path poses = {{0, 0, 0}, {1, -INFINITY, 0}};
  EXPECT_EQ(find_non_finite(poses), "pose 2: y is not finite");
  EXPECT_THROW(write_path_csv(dir + "/p.csv", poses), std::domain_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

// Issue 22, item 7 (class): a finite but absurd pose in a path file gave a NaN duration downstream.
TEST(TrajectoryIo, Issue22PosesAndTimesOutOfRangeAreRejectedWithTheLine) {
  char name[] = "/tmp/holoplan_traj_io_range_XXXXXX";
  ASSERT_NE(::mkdtemp(name), nullptr);
  const std::string dir = name;
  auto error_of = [](auto&& read) {
    try {
      read();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::ofstream(dir + "/p.csv") << "x,y,theta\n0,0,0\n1e300,0,0\n";
  EXPECT_EQ(error_of([&] { read_path_csv(dir + "/p.csv"); }),
            dir + "/p.csv: line 3: pose (1e+300, 0, 0) is out of range (|x|, |y| <= 1e+06 m, |theta| <= 1000 rad)");
  std::ofstream(dir + "/h.csv") << "x,y,theta\n0,0,5000\n1,0,5000\n";
  EXPECT_NE(error_of([&] { read_path_csv(dir + "/h.csv"); }).find("line 2: pose (0, 0, 5000) is out of range"),
            std::string::npos);
  std::ofstream(dir + "/t.csv") << "t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot\n"
                                   "0,0,0,0,0,0,0,0,0,0\n1e300,0,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(error_of([&] { read_trajectory_csv(dir + "/t.csv"); }).find("line 3: time"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryIo, FailedWriteLeavesNothingBehind) {
  EXPECT_THROW(write_path_csv("/nonexistent/dir/p.csv", {{0, 0, 0}}), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists("/nonexistent/dir/p.csv"));
}

}  // namespace
}  // namespace holoplan::kinematics
