#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

#include <filesystem>
#include <fstream>

namespace holoplan::testing {
namespace {
namespace fs = std::filesystem;

// The README's main job: plan, time, simulate and execute over UDP on the bundled factory map.
TEST(DemoCli, WholeChainMeetsTheNominalTrackingBounds) {
  const std::string out = ::testing::TempDir() + "holoplan_demo";
  const CliRun r = run_cli("demo --json --out " + out + " --map " + source_path("data/factory/factory.yaml") +
                           " --stations " + source_path("data/factory/stations.yaml") + " --vehicle " +
                           source_path("vehicles/factory-agv.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["plan"]["status"], "solved");
  EXPECT_GT(j["plan"]["path_length"].get<double>(), 10.0);
  EXPECT_LE(j["timing"]["max_limit_ratio"].get<double>(), 1.0 + 1e-6);
  EXPECT_EQ(j["execution"]["status"], "completed");
  EXPECT_TRUE(j["execution"]["errors_from_ground_truth"].get<bool>());
  // Issue 6's nominal bounds for the demo route.
  EXPECT_LE(j["execution"]["final_position_error_m"].get<double>(), 0.005);
  EXPECT_LE(j["execution"]["final_heading_error_deg"].get<double>(), 0.5);
  EXPECT_LE(j["execution"]["rms_tracking_error_m"].get<double>(), 0.010);
  for (const auto& f : j["files"]) EXPECT_GT(fs::file_size(fs::path(out) / f.get<std::string>()), 100u) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary, j);
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(DemoCli, UnknownStationIsBadInputAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "holoplan_demo_bad";
  fs::remove_all(out);
  const CliRun r = run_cli("demo --out " + out + " --from nowhere --map " + source_path("data/factory/factory.yaml") +
                           " --stations " + source_path("data/factory/stations.yaml") + " --vehicle " +
                           source_path("vehicles/factory-agv.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no station named 'nowhere'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

}  // namespace
}  // namespace holoplan::testing
