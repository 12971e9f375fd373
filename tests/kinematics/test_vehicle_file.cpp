#include "holoplan/kinematics/vehicle.hpp"

#include "vehicles_for_tests.hpp"

#include <gtest/gtest.h>
#include <cstdio>
#include <fstream>
#include <regex>
#include <string>

namespace holoplan::kinematics {
namespace {

const std::string kGood = R"(name: test
geometry: {rod_radius: 0.01, ball_radius: 0.02, contact_height: 0.03, sprocket_radius: 0.01,
           wheelbase: 0.2, track_length: 0.2, footprint: [0.3, 0.25]}
limits: {rod_speed: 10, sprocket_speed: 10, rod_accel: 5, sprocket_accel: 5, slip_speed: 0.1}
)";

std::string write_temp(const std::string& text) {
  const std::string path = ::testing::TempDir() + "vehicle_" +
                           std::to_string(std::hash<std::string>{}(text)) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

// Loading `text` fails with a message that names the file and matches `pattern`.
void expect_rejected(const std::string& text, const std::string& pattern) {
  const std::string path = write_temp(text);
  try {
    load_vehicle_file(path);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_TRUE(std::regex_search(msg, std::regex(pattern))) << msg << "  (wanted /" << pattern << "/)";
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(VehicleFile, ShippedPresetsLoad) {
  const Vehicle p = testing::prototype();
  EXPECT_EQ(p.name, "west-asada-prototype");
  EXPECT_NEAR(p.geometry.footprint_length, 8.5 * 0.0254, 1e-4);
  ASSERT_TRUE(p.motor.has_value());
  ASSERT_TRUE(p.encoders.has_value());
  const Vehicle f = testing::factory_agv();
  EXPECT_EQ(f.name, "factory-agv");
  EXPECT_TRUE(f.limits.rod_jerk.has_value());
  EXPECT_TRUE(f.validate().empty());
}

TEST(VehicleFile, GoodMinimalFileLoads) {
  const Vehicle v = load_vehicle_file(write_temp(kGood));
  EXPECT_DOUBLE_EQ(v.geometry.footprint_width, 0.25);
  EXPECT_FALSE(v.motor.has_value());
}

TEST(VehicleFile, RejectsBadFilesNamingTheKey) {
  expect_rejected(replace(kGood, "rod_speed: 10, ", ""), "limits.rod_speed: missing key");
  expect_rejected(replace(kGood, "wheelbase: 0.2", "wheelbase: wide"), "geometry.wheelbase: 'wide' is not a number");
  expect_rejected(replace(kGood, "slip_speed: 0.1", "slip_speed: .nan"), "limits.slip_speed: must be finite");
  expect_rejected(replace(kGood, "rod_accel: 5", "rod_accel: .inf"), "limits.rod_accel: must be finite");
  expect_rejected(replace(kGood, "rod_radius: 0.01", "rod_radius: 0"), "geometry.rod_radius must be > 0");
  expect_rejected(replace(kGood, "sprocket_accel: 5", "sprocket_accel: -1"), "limits.sprocket_accel must be > 0");
  expect_rejected(replace(kGood, "contact_height: 0.03", "contact_height: 0.02"), "contact_height.*greater than.*ball_radius");
  expect_rejected(replace(kGood, "footprint: [0.3, 0.25]", "footprint: [0.1, 0.25]"), "footprint\\[0\\].*wheelbase");
  expect_rejected(replace(kGood, "footprint: [0.3, 0.25]", "footprint: [0.3, 0.1]"), "footprint\\[1\\].*track length");
  expect_rejected(replace(kGood, "footprint: [0.3, 0.25]", "footprint: 0.3"), "geometry.footprint: must be a list");
  expect_rejected(replace(kGood, "name: test\n", ""), "name: missing key");
  expect_rejected("geometry: [1, 2", "not valid YAML");
  expect_rejected(kGood + "motor: {back_emf_constant: 0.01}\n", "motor.armature_resistance: missing key");
}

// Issue 22, item 5: h_r barely above R made k = r_s h_r / (h_r - R) explode and the timing write NaN.
TEST(VehicleFile, Issue22ContactHeightTooCloseToBallRadiusIsRejected) {
  expect_rejected(replace(kGood, "contact_height: 0.03", "contact_height: 0.0200000001"),
                  "geometry.contact_height .* too close to geometry.ball_radius .*sprocket gain k");
  expect_rejected(replace(kGood, "contact_height: 0.03", "contact_height: 0.04"),
                  "geometry.contact_height .*below the top of the ball");
}

// Issue 22, item 7: every limit and size has a physically sensible range, not only > 0.
TEST(VehicleFile, Issue22ValuesOutsideTheirSensibleRangeAreRejected) {
  expect_rejected(replace(kGood, "rod_speed: 10", "rod_speed: 1e300"),
                  "limits.rod_speed = 1e\\+300 rad/s is outside the sensible range");
  expect_rejected(replace(kGood, "rod_radius: 0.01", "rod_radius: 1e-300"),
                  "geometry.rod_radius = 1e-300 m is outside the sensible range");
  expect_rejected(replace(kGood, "slip_speed: 0.1", "slip_speed: 1e6"), "limits.slip_speed .* outside");
  expect_rejected(kGood + "inertia: {mass: 1e30, yaw_inertia: 1}\n", "inertia.mass .* outside");
  expect_rejected(kGood + "motor: {back_emf_constant: 0.01, armature_resistance: 1e-300, gear_ratio: 10, "
                          "supply_voltage: 12, current_limit: 2}\n",
                  "motor.armature_resistance .* outside");
  expect_rejected(replace(kGood, "rod_accel: 5", "rod_accel: 5, rod_jerk: 1e20"), "limits.rod_jerk .* outside");
}

// Derived quantities: each limit alone is sensible, the top speed they give is not.
TEST(VehicleFile, Issue22DerivedTopSpeedsAreChecked) {
  const std::string fast = replace(replace(kGood, "rod_radius: 0.01", "rod_radius: 0.1"), "rod_speed: 10", "rod_speed: 5000");
  expect_rejected(fast, "top speed along body x .* outside the sensible range \\[1e-06, 100\\] m/s");
}

// Issue 22, item 8: a typo, an unknown key or a repeated key was silently accepted.
TEST(VehicleFile, Issue22UnknownAndDuplicateKeysAreRejectedWithLineAndSuggestion) {
  expect_rejected(replace(kGood, "slip_speed: 0.1}", "slip_speed: 0.1, rod_jerks: 100}"),
                  ": line 4: unknown key 'rod_jerks' in limits \\(did you mean 'rod_jerk'\\?\\)");
  expect_rejected(kGood + "colour: red\n", ": line 5: unknown key 'colour' \\(known keys: name, geometry");
  expect_rejected(replace(kGood, "wheelbase: 0.2,", "wheelbase: 0.2, wheelbase: 0.3,"),
                  ": line 3: duplicate key 'wheelbase' in geometry \\(first on line 3\\)");
  expect_rejected(kGood + "limits: {rod_speed: 1}\n", ": line 5: duplicate key 'limits' \\(first on line 4\\)");
  expect_rejected(kGood + "motor:\n  back_emf_constant: 0.01\n  armature_resistance: 2\n  gear_ratio: 10\n"
                          "  supply_voltage: 12\n  current_limit: 2\n  gear_eficiency: 0.7\n",
                  ": line 11: unknown key 'gear_eficiency' in motor \\(did you mean 'gear_efficiency'\\?\\)");
  expect_rejected(kGood + "inertia: {mass: 3, yaw: 1}\n", "unknown key 'yaw' in inertia");
  expect_rejected(kGood + "encoders: {counts: 1}\n", "unknown key 'counts' in encoders");
}

// Issue 22, item 15: a folder gave "basic_filebuf::underflow".
TEST(VehicleFile, Issue22FolderIsNamedAsAFolder) {
  try {
    load_vehicle_file(::testing::TempDir());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(": is a folder, not a vehicle file"), std::string::npos) << e.what();
  }
}

TEST(VehicleFile, MissingFileIsNamed) {
  try {
    load_vehicle_file("/nonexistent/dir/v.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/v.yaml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace holoplan::kinematics
