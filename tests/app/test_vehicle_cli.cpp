#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace holoplan::testing {
namespace {

TEST(VehicleCli, HelpListsSubcommands) {
  const CliRun r = run_cli("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* sub : {"vehicle", "kinematics"}) EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  EXPECT_EQ(run_cli("kinematics --help").exit_code, 0);
}

TEST(VehicleCli, ShowPrintsDerivedNumbers) {
  const CliRun r = run_cli("vehicle show --json " + source_path("vehicles/west-asada-prototype.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // k = r_s h_r / (h_r - R) = 0.010 * 0.019 / 0.0063
  EXPECT_NEAR(j["sprocket_gain_m_per_rad"].get<double>(), 0.010 * 0.019 / 0.0063, 1e-12);
  EXPECT_NEAR(j["slip_ratio_m_per_rad"].get<double>(), 0.08, 1e-12);
  EXPECT_NEAR(j["top_speed_body_x_m_s"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["top_omega_rad_s"].get<double>(), 0.625, 1e-12);
  const CliRun text = run_cli("vehicle show " + source_path("vehicles/factory-agv.yaml"));
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("m/s"), std::string::npos);
}

TEST(VehicleCli, KinematicsMapsATwistToActuatorRates) {
  const CliRun r = run_cli("kinematics --vehicle " + source_path("vehicles/factory-agv.yaml") + " --twist 0.5,0.2,0.3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double k = 0.040 * 0.085 / 0.025;
  EXPECT_NEAR(j["phi_dot"].get<double>(), 0.5 / 0.025, 1e-9);
  EXPECT_NEAR(j["psi_f_dot"].get<double>(), -(0.2 + 0.45 * 0.3) / k, 1e-9);
  EXPECT_NEAR(j["psi_r_dot"].get<double>(), -(0.2 - 0.45 * 0.3) / k, 1e-9);
  EXPECT_NEAR(j["slip_speed"].get<double>(), 0.3 * 0.35, 1e-12);
  EXPECT_NEAR(j["icr"][0].get<double>(), -0.2 / 0.3, 1e-12);
  EXPECT_NEAR(j["icr"][1].get<double>(), 0.5 / 0.3, 1e-12);
  EXPECT_TRUE(j["within_limits"].get<bool>());
}

TEST(VehicleCli, WorldFrameAndOutOfLimitTwists) {
  const std::string v = source_path("vehicles/west-asada-prototype.yaml");
  // World +y at theta = 90 deg is body +x: only the rods turn.
  const CliRun r = run_cli("kinematics --vehicle " + v + " --twist 0,0.1,0 --frame world --theta 1.5707963267948966");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["phi_dot"].get<double>(), 20.0, 1e-9);
  EXPECT_NEAR(j["psi_f_dot"].get<double>(), 0.0, 1e-9);
  EXPECT_TRUE(j["icr"].is_null());
  const auto fast = nlohmann::json::parse(run_cli("kinematics --vehicle " + v + " --twist 1,0,0").out);
  EXPECT_FALSE(fast["within_limits"].get<bool>());
}

TEST(VehicleCli, BadInputIsExitTwoWithOneClearLine) {
  const std::string v = source_path("vehicles/west-asada-prototype.yaml");
  CliRun r = run_cli("kinematics --vehicle " + v + " --twist 1,nope,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--twist: 'nope' is not a number"), std::string::npos) << r.err;
  r = run_cli("kinematics --vehicle " + v + " --twist 1,2");
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("vehicle show /no/such/vehicle.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/no/such/vehicle.yaml"), std::string::npos);
  r = run_cli("kinematics --vehicle " + v);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
}

// Issue 22 item 17: with --json, stdout is one JSON object also when the command fails.
TEST(VehicleCli, ShowJsonPrintsAnObjectOnBadInput) {
  const CliRun r = run_cli("vehicle show /no/such/vehicle.yaml --json");
  EXPECT_EQ(r.exit_code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_NE(j["error"].get<std::string>().find("/no/such/vehicle.yaml"), std::string::npos) << r.out;
}

// Issue 22, item 7: a huge twist gave exit 0 with nulls in the JSON.
TEST(VehicleCli, Issue22TwistsOutOfRangeAreRefusedAndLargeOnesStayFinite) {
  const std::string v = source_path("vehicles/factory-agv.yaml");
  CliRun r = run_cli("kinematics --vehicle " + v + " --twist 1e308,1e308,1e308");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--twist: '1e308' is out of range"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = run_cli("kinematics --vehicle " + v + " --twist 1e6,-1e6,1e6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("null"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["within_limits"].get<bool>());
  EXPECT_TRUE(std::isfinite(j["limit_ratio"].get<double>()));
  r = run_cli("kinematics --vehicle " + v + " --twist 0,0,0 --frame world --theta 1e308");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--theta"), std::string::npos) << r.err;
}

// Issue 22, item 15: `vehicle show DIR` said "basic_filebuf::underflow"; an unknown command said only
// that a subcommand is required.
TEST(VehicleCli, Issue22MessagesNameTheFolderAndTheUnknownCommand) {
  const std::string dir = source_path("vehicles");
  CliRun r = run_cli("vehicle show " + dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "holoplan: " + dir + ": is a folder, not a vehicle file\n");
  r = run_cli("no-such-command");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "holoplan: unknown command 'no-such-command' (see holoplan --help)\n");
  r = run_cli("vehicle sh0w x.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "holoplan vehicle: unknown command 'sh0w' (see holoplan vehicle --help)\n");
  r = run_cli("kinematics --vehicle");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Issue 22, item 8: a typo in a vehicle file was silently accepted (its jerk limit not enforced).
TEST(VehicleCli, Issue22VehicleFileTypoIsOneLineWithTheKeyMeant) {
  char name[] = "/tmp/holoplan_vehicle_cli_XXXXXX";
  ASSERT_NE(::mkdtemp(name), nullptr);
  const std::string file = std::string(name) + "/v.yaml";
  std::ofstream(file) << "name: t\ngeometry: {rod_radius: 0.01, ball_radius: 0.02, contact_height: 0.03, sprocket_radius: 0.01,\n"
                         "  wheelbase: 0.2, track_length: 0.2, footprint: [0.3, 0.25]}\n"
                         "limits: {rod_speed: 10, sprocket_speed: 10, rod_accel: 5, sprocket_accel: 5, slip_speed: 0.1,\n"
                         "  rod_jerks: 50}\n";
  const CliRun r = run_cli("vehicle show " + file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "holoplan: " + file + ": line 5: unknown key 'rod_jerks' in limits (did you mean 'rod_jerk'?)\n");
  std::filesystem::remove_all(name);
}

}  // namespace
}  // namespace holoplan::testing
