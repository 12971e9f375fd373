// The bench runner's file formats: runs CSV, OMPL benchmark log, Markdown summary, progress line, plots.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench_test_util.hpp"
#include "runner/ompl_log.hpp"
#include "runner/plots.hpp"
#include "runner/progress.hpp"
#include "runner/record.hpp"
#include "runner/summary.hpp"

namespace holoplan::bench {
namespace {

using holoplan::testing::fresh_dir;
using holoplan::testing::read_text;

RunRecord sample_record(const std::string& map, int query, const std::string& planner, int run, bool solved) {
  RunRecord r;
  r.key = {map, query, planner, run};
  r.query_label = "scen:" + std::to_string(query + 1);
  r.start_x = 1.5, r.start_y = 2.5, r.start_theta = 0.25;
  r.goal_x = 10.5, r.goal_y = 3.5, r.goal_theta = -1.0;
  r.seed = 1234567u + query;
  r.status = solved ? "Solved" : "Timeout";
  r.ompl_status = solved ? OmplStatus::ExactSolution : OmplStatus::Timeout;
  r.solved = solved;
  r.time_s = 0.01 * (1 + query + run);
  if (solved) {
    r.path_length_m = 10.0 + query + 0.5 * run + (planner == "ompl-baseline" ? 1.0 : 0.0);
    r.rotation_rad = 1.25;
    r.slip_distance_m = 0.4375;
    r.min_clearance_m = 0.125;
    r.waypoints = 7;
    r.reference_length_m = 10.0;
    r.reference_kind = "movingai";
    r.length_ratio = r.path_length_m / 10.0;
    r.timed = true;
    r.timing_status = "ok";
    r.trajectory_duration_s = 2.0 * r.path_length_m;
    r.timing_solve_time_s = 0.05;
    r.peak_motor_speed_ratio = 0.999;
    r.slip_margin = 0.25;
  }
  r.wall_time_s = r.time_s + 0.06;
  return r;
}

TEST(BenchCsv, RowsRoundTripAndAQuotedLabel) {
  RunRecord r = sample_record("m", 2, "RRT*", 1, true);
  r.query_label = "a,\"b\"";
  const RunRecord back = parse_csv_row(csv_split(csv_header()), csv_split(to_csv_row(r)));
  EXPECT_EQ(back.key, r.key);
  EXPECT_EQ(back.query_label, r.query_label);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.ompl_status, OmplStatus::ExactSolution);
  EXPECT_TRUE(back.solved && back.timed);
  EXPECT_DOUBLE_EQ(back.path_length_m, r.path_length_m);
  EXPECT_DOUBLE_EQ(back.peak_motor_speed_ratio, 0.999);
  const RunRecord unsolved = parse_csv_row(csv_split(csv_header()), csv_split(to_csv_row(sample_record("m", 0, "x", 0, false))));
  EXPECT_TRUE(std::isnan(unsolved.path_length_m));
  EXPECT_FALSE(unsolved.solved);
}

TEST(BenchCsv, AppenderWritesTheHeaderOnceAndReadDropsATornLastLine) {
  const std::string path = fresh_dir("csv") + "/runs.csv";
  {
    CsvAppender csv(path);
    csv.append(sample_record("m", 0, "a", 0, true));
  }
  {
    CsvAppender csv(path);  // reopened: no second header
    csv.append(sample_record("m", 1, "a", 0, false));
  }
  std::ofstream(path, std::ios::app) << "m,2,a,0,scen:3,1.5";  // a row cut off by a kill
  EXPECT_EQ(read_runs_csv(path).size(), 2u);
  EXPECT_EQ(read_runs_csv(path, /*repair=*/true).size(), 2u);
  const std::string text = read_text(path);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.find("map,query"), 0u);
  EXPECT_EQ(text.find("map,query", 1), std::string::npos);
  EXPECT_TRUE(read_runs_csv(path + ".missing").empty());
}

TEST(BenchCsv, BadRowNamesFileAndLine) {
  const std::string path = fresh_dir("badcsv") + "/runs.csv";
  std::ofstream(path) << csv_header() << "\n" << "m,notanumber\n";
  try {
    read_runs_csv(path);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("runs.csv: line 2"), std::string::npos) << e.what();
  }
}

OmplExperiment sample_experiment() {
  std::vector<RunRecord> rows;
  for (int q = 0; q < 3; ++q)
    for (const char* p : {"RRTConnect", "ompl-baseline"}) rows.push_back(sample_record("maze", q, p, 0, q != 2));
  ExperimentInfo info{"host1", "2026-12-12 06:00:00", "cpu x 2 cores\n", "setup line\n", 7u, 0.5, 1};
  return make_experiment("maze", rows, {"RRTConnect", "ompl-baseline", "unused"}, 3, info,
                         {{"map_format", "TEXT", "movingai"}, {"map_width", "INTEGER", "32"}});
}

TEST(BenchOmplLog, HeaderAndPlannerBlocksFollowOmplsLayout) {
  const std::string text = format_ompl_log(sample_experiment());
  const std::string expected_head =
      "holoplan version 0.1.0\nExperiment maze\n2 experiment properties\nmap_format TEXT = movingai\n"
      "map_width INTEGER = 32\nRunning on host1\nStarting at 2026-12-12 06:00:00\n<<<|\nsetup line\n|>>>\n"
      "<<<|\ncpu x 2 cores\n|>>>\n7 is the random seed\n0.5 seconds per run\n0 MB per run\n3 runs per planner\n";
  EXPECT_EQ(text.substr(0, expected_head.size()), expected_head);
  EXPECT_NE(text.find("1 enum type\nstatus|Unknown status|Invalid start|Invalid goal|Unrecognized goal type|Timeout|"
                      "Approximate solution|Exact solution|Crash|Abort\n2 planners\nRRTConnect\n2 common properties\n"),
            std::string::npos);
  EXPECT_NE(text.find("solved BOOLEAN\n"), std::string::npos);
  EXPECT_NE(text.find("time REAL\n"), std::string::npos);
  EXPECT_NE(text.find("status ENUM\n"), std::string::npos);
  EXPECT_NE(text.find("trajectory duration REAL\n"), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 2), ".\n");
}

TEST(BenchOmplLog, ParseReadsBackWhatFormatWrote) {
  const OmplExperiment e = sample_experiment();
  const OmplExperiment back = parse_ompl_log(format_ompl_log(e));
  EXPECT_EQ(back.name, "maze");
  EXPECT_EQ(back.host, "host1");
  EXPECT_EQ(back.seed, 7u);
  EXPECT_DOUBLE_EQ(back.time_limit_s, 0.5);
  ASSERT_EQ(back.planners.size(), 2u);
  EXPECT_EQ(back.planners[1].name, "ompl-baseline");
  ASSERT_EQ(back.planners[0].runs.size(), 3u);
  EXPECT_EQ(back.planners[0].properties, e.planners[0].properties);
  EXPECT_TRUE(std::is_sorted(back.planners[0].properties.begin(), back.planners[0].properties.end()));
  // The unsolved third query has no length: an empty value.
  const auto& props = back.planners[0].properties;
  const std::size_t length = std::find(props.begin(), props.end(), "solution length REAL") - props.begin();
  ASSERT_LT(length, props.size());
  EXPECT_EQ(back.planners[0].runs[0][length], "10");
  EXPECT_EQ(back.planners[0].runs[2][length], "");
  EXPECT_THROW(parse_ompl_log("OMPL version 1\nExperiment x\n"), std::runtime_error);
}

TEST(BenchOmplLog, OmplsStatisticsScriptLoadsASyntheticLog) {
  const std::string dir = fresh_dir("omplsynthetic");
  write_file_atomic(dir + "/maze.log", format_ompl_log(sample_experiment()));
  const auto load = holoplan::testing::load_into_database(dir + "/maze.log", dir + "/bench.db");
  ASSERT_EQ(load.exit_code, 0) << load.out;
  const std::string db = dir + "/bench.db";
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT COUNT(*) FROM runs"), "6\n");
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT name FROM plannerConfigs ORDER BY id"), "RRTConnect\nompl-baseline\n");
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT SUM(solved) FROM runs"), "4\n");
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT map_format, runcount FROM experiments"), "movingai|3\n");
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT description FROM enums WHERE value=6"), "Exact solution\n");
  EXPECT_EQ(holoplan::testing::sql(db, "SELECT COUNT(*) FROM runs WHERE solution_length IS NULL"), "2\n");
}

TEST(BenchOmplLog, ValuesThatWouldBreakTheFormatAreRejected) {
  OmplExperiment e = sample_experiment();
  e.planners[0].runs[0][0] = "a; b";
  EXPECT_THROW(format_ompl_log(e), std::invalid_argument);
}

TEST(BenchSummary, PercentilesInterpolateAndSkipNaN) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4, kNaN}, 100), 4.0);
  EXPECT_NEAR(percentile({0, 10}, 95), 9.5, 1e-12);
  EXPECT_TRUE(std::isnan(percentile({kNaN}, 50)));
}

TEST(BenchSummary, RatiosToTheBaselineArePaired) {
  std::vector<RunRecord> rows;
  for (int q = 0; q < 4; ++q) {
    rows.push_back(sample_record("m", q, "holoplan", 0, true));
    rows.push_back(sample_record("m", q, "ompl-baseline", 0, q != 3));
  }
  const auto s = summarize(rows, {"holoplan", "ompl-baseline"}, "ompl-baseline");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].runs, 4);
  EXPECT_EQ(s[0].solved, 4);
  EXPECT_EQ(s[0].paired, 3);  // query 3: the baseline failed
  // holoplan 10+q, baseline 11+q over q = 0..2: ratios 10/11, 11/12, 12/13.
  EXPECT_NEAR(s[0].vs_baseline_length, 11.0 / 12.0, 1e-12);
  EXPECT_NEAR(s[0].vs_baseline_duration, 11.0 / 12.0, 1e-12);
  EXPECT_DOUBLE_EQ(s[1].vs_baseline_length, 1.0);
  EXPECT_DOUBLE_EQ(s[1].success_rate, 0.75);
  SummaryContext context;
  context.map_ids = {"m"};
  context.expected_runs = 10;
  const std::string md = summary_markdown(rows, {"holoplan", "ompl-baseline"}, context);
  EXPECT_NE(md.find("| holoplan | 4 | 100% |"), std::string::npos) << md;
  EXPECT_NE(md.find("| ompl-baseline | 4 | 75% |"), std::string::npos) << md;
  EXPECT_NE(md.find("8 of 10 (incomplete"), std::string::npos) << md;
  EXPECT_NE(md.find("| m | 4/4 ("), std::string::npos) << md;
}

TEST(BenchProgress, LineShowsCountsRateAndTimeLeft) {
  const std::string line = format_progress(30, 120, 1.5, 60.0, "room RRT*", 200);
  EXPECT_EQ(line.find("[##########"), 0u) << line;
  EXPECT_NE(line.find(" 30/120 "), std::string::npos) << line;
  EXPECT_NE(line.find("1.5 run/s"), std::string::npos) << line;
  EXPECT_NE(line.find("1:00 left"), std::string::npos) << line;
  EXPECT_NE(line.find("room RRT*"), std::string::npos) << line;
  EXPECT_LE(format_progress(1, 2, 1.0, NAN, std::string(300, 'x'), 80).size(), 80u);
}

/// The colour of pixel (u, v) of a PNG.
Rgb pixel(const std::string& png, double u, double v) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  const auto* p = reinterpret_cast<const std::uint32_t*>(data + static_cast<int>(v) * stride) + static_cast<int>(u);
  const Rgb c{((*p >> 16) & 255) / 255.0, ((*p >> 8) & 255) / 255.0, (*p & 255) / 255.0};
  cairo_surface_destroy(s);
  return c;
}

bool close(const Rgb& a, const Rgb& b) {
  return std::abs(a.r - b.r) < 0.05 && std::abs(a.g - b.g) < 0.05 && std::abs(a.b - b.b) < 0.05;
}

TEST(BenchPlots, MedianBarsSitAtTheMedianInThePlannersColour) {
  const std::string dir = fresh_dir("plots");
  std::vector<Panel> panels = {{"time (s)", {{"a", {1, 2, 3, 4, 5}, "5/5"}, {"b", {10, 20, 30}, "3/4"}}, false},
                               {"length (m)", {{"a", {5, 6, 7}, ""}, {"b", {}, "0/4"}}, false}};
  const auto layout = render_distributions(dir + "/d.png", "title", panels);
  ASSERT_EQ(layout.size(), 2u);
  const PanelLayout& p = layout[0];
  ASSERT_EQ(p.median_v.size(), 2u);
  // Median of b (20) lies at the same height as 20 on the axis, above a's (3).
  const double v20 = p.area.top + (p.y_max - 20.0) / (p.y_max - p.y_min) * p.area.height;
  EXPECT_NEAR(p.median_v[1], v20, 1e-9);
  EXPECT_LT(p.median_v[1], p.median_v[0]);
  EXPECT_TRUE(close(pixel(dir + "/d.png", p.category_u[1], p.median_v[1]), series_color(1)));
  EXPECT_TRUE(close(pixel(dir + "/d.png", p.category_u[0], p.median_v[0]), series_color(0)));
  EXPECT_TRUE(std::isnan(layout[1].median_v[1]));  // an empty series draws no box
  render_distributions(dir + "/d.svg", "title", panels);
  EXPECT_NE(read_text(dir + "/d.svg").find("<svg"), std::string::npos);
  EXPECT_THROW(render_distributions(dir + "/d.pdf", "t", panels), std::invalid_argument);
}

TEST(BenchPlots, SuccessCurveEndsAtTheSolvedFraction) {
  const std::string dir = fresh_dir("success");
  const auto layout = render_success(dir + "/s.png", "success", {{"a", {0.1, 0.2, 0.3}, 4}, {"b", {}, 4}}, 1.0);
  ASSERT_EQ(layout.final_fraction.size(), 2u);
  EXPECT_DOUBLE_EQ(layout.final_fraction[0], 0.75);
  EXPECT_DOUBLE_EQ(layout.final_fraction[1], 0.0);
  // Just left of the right edge, curve a is at 3/4 height.
  const double u = layout.area.left + layout.area.width - 3;
  const double v = layout.area.top + 0.25 * layout.area.height;
  EXPECT_TRUE(close(pixel(dir + "/s.png", u, v), series_color(0)));
  render_success(dir + "/s.svg", "success", {{"a", {0.1}, 1}}, 1.0);
  EXPECT_GT(std::filesystem::file_size(dir + "/s.svg"), 1000u);
}

}  // namespace
}  // namespace holoplan::bench
