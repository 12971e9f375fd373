// `holoplan view`: the page it writes (one file, everything inline, its data as written) and how it
// refuses bad input. The page in a real browser is view_browser_test.py's.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/kinematics/vehicle.hpp"
#include "render_test_util.hpp"

#include <dirent.h>
#include <sys/stat.h>

#include <fstream>
#include <set>
#include <sstream>

namespace holoplan::testing {
namespace {
namespace kin = holoplan::kinematics;

const std::string kMap = source_path("data/factory/factory.yaml");
const std::string kStations = source_path("data/factory/stations.yaml");
const std::string kVehicle = source_path("vehicles/factory-agv.yaml");

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::set<std::string> entries(const std::string& dir) {
  std::set<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") names.insert(e->d_name);
    ::closedir(d);
  }
  return names;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The page's data: the JSON in its <script id="holoplan-data"> element.
nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"holoplan-data\">";
  const std::size_t from = page.find(open);
  if (from == std::string::npos) return nullptr;
  const std::size_t start = from + open.size();
  return nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
}

// A column of the page's data, decoded: {per_unit, delta} -> the values (view.js does the same).
std::vector<double> column(const nlohmann::json& c) {
  std::vector<double> values;
  long long steps = 0;
  for (const nlohmann::json& d : c["delta"]) {
    steps += d.get<long long>();
    values.push_back(static_cast<double>(steps) / c["per_unit"].get<double>());
  }
  return values;
}

class ViewCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("view_cli");
    ASSERT_FALSE(dir_.empty());
    const kin::Vehicle vehicle = kin::load_vehicle_file(kVehicle);
    // Along the aisle at y = 14 m of the bundled factory, turning slowly.
    trajectory_ = render::test::constant_velocity(vehicle.geometry, {5.0, 14.0, 0.0}, {0.5, 0.0, 0.05}, 20.0, 0.05);
    kin::write_trajectory_csv(file("planned.csv"), trajectory_);
    kin::Path path;
    for (int i = 0; i <= 20; ++i) path.push_back({5.0 + 0.5 * i, 14.0, 0.05 * i});
    kin::write_path_csv(file("path.csv"), path);
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }
  std::string base_args() const { return "view --map " + kMap + " --trajectory " + file("planned.csv"); }

  std::string dir_;
  kin::TimedTrajectory trajectory_;
};

TEST_F(ViewCli, WritesOneSelfContainedPageWithTheInputsAsItsData) {
  const CliRun r = run_cli(base_args() + " --stations " + kStations + " --path " + file("path.csv") + " --executed " +
                           file("planned.csv") + " --vehicle " + kVehicle + " --title 'Aisle run' --out " +
                           file("page.html") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  const std::string page = read_text(file("page.html"));
  EXPECT_EQ(report["bytes"].get<std::size_t>(), page.size());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(page.find("@HOLOPLAN_"), std::string::npos) << "a template marker was left unfilled";
  // Nothing is fetched at view time: no URL but data: ones, and a policy that forbids requests.
  EXPECT_EQ(page.find("http:"), std::string::npos);
  EXPECT_EQ(page.find("https:"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
  EXPECT_EQ(count_of(page, "<script"), 2u);

  const nlohmann::json data = page_data(page);
  ASSERT_TRUE(data.is_object());
  EXPECT_EQ(data["title"], "Aisle run");
  EXPECT_EQ(data["map"]["width"], 800);
  EXPECT_EQ(data["map"]["height"], 600);
  EXPECT_EQ(data["map"]["png"].get<std::string>().rfind("data:image/png;base64,iVBORw0KGgo", 0), 0u);
  EXPECT_EQ(data["stations"].size(), report["stations"].get<std::size_t>());
  EXPECT_GT(data["stations"].size(), 10u);
  EXPECT_EQ(column(data["path"]["x"]).size(), 21u);
  EXPECT_NEAR(column(data["path"]["theta"]).back(), 1.0, 1e-5);
  EXPECT_EQ(data["vehicle"]["footprint_length"], 1.2);
  EXPECT_EQ(data["vehicle"]["limits"]["rod_speed"], 48.0);
  const nlohmann::json& t = data["trajectory"];
  for (const char* name : {"t", "x", "y", "theta", "speed", "vx", "vy", "omega", "phi_dot", "psi_f_dot", "psi_r_dot", "slip"})
    EXPECT_EQ(column(t[name]).size(), trajectory_.samples.size()) << name;
  // Every sample of the file, to the page's precision (0.1 mm, 0.1 ms, 1e-5 rad, 1e-4 rad/s and m/s).
  const kin::TimedTrajectory read = kin::read_trajectory_csv(file("planned.csv"));
  constexpr double kSlack = 1e-9;  // the rounding's own
  const std::vector<double> ts = column(t["t"]), xs = column(t["x"]), thetas = column(t["theta"]),
                            rods = column(t["phi_dot"]), speeds = column(t["speed"]), omegas = column(t["omega"]),
                            slips = column(t["slip"]);
  for (std::size_t i = 0; i < trajectory_.samples.size(); ++i) {
    const kin::TrajectorySample& s = read.samples[i];
    ASSERT_NEAR(ts[i], s.t, 0.5e-4 + kSlack) << i;
    ASSERT_NEAR(xs[i], s.pose.x, 0.5e-4 + kSlack) << i;
    ASSERT_NEAR(thetas[i], s.pose.theta, 0.5e-5 + kSlack) << i;
    ASSERT_NEAR(rods[i], s.actuators.phi_dot, 0.5e-4 + kSlack) << i;
    ASSERT_NEAR(speeds[i], 0.5, 0.5e-4 + kSlack) << i;
    ASSERT_NEAR(omegas[i], 0.05, 0.5e-4 + kSlack) << i;
    ASSERT_NEAR(slips[i], 0.05 * 0.7 / 2, 0.5e-4 + kSlack) << i;
  }
  EXPECT_EQ(column(data["executed"]["t"]).size(), trajectory_.samples.size());
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"page.html", "path.csv", "planned.csv"}));
}

TEST_F(ViewCli, WithoutAVehicleThePageHasNoFootprintLimitsOrSlip) {
  const CliRun r = run_cli(base_args() + " --out " + file("page.html"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + file("page.html")), std::string::npos) << r.out;
  const nlohmann::json data = page_data(read_text(file("page.html")));
  EXPECT_TRUE(data["vehicle"].is_null());
  EXPECT_TRUE(data["executed"].is_null());
  EXPECT_TRUE(data["path"].is_null());
  EXPECT_FALSE(data["trajectory"].contains("slip"));
  EXPECT_TRUE(data["stations"].empty());
}

// A station's name is the user's text: inside the page's data it must not end the <script> element.
TEST_F(ViewCli, AStationNameCannotCloseThePagesScript) {
  std::ofstream(file("stations.yaml")) << "stations:\n  - name: \"</script><script>alert(1)</script><!--\"\n"
                                          "    pose: [6, 14, 0]\n";
  const CliRun r = run_cli(base_args() + " --stations " + file("stations.yaml") + " --out " + file("page.html"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = read_text(file("page.html"));
  EXPECT_EQ(count_of(page, "</script>"), 2u);
  EXPECT_EQ(count_of(page, "<!--"), 1u);  // the template's own comment
  const nlohmann::json data = page_data(page);
  EXPECT_EQ(data["stations"][0]["name"], "</script><script>alert(1)</script><!--");
}

TEST_F(ViewCli, ReplacesAPreviousPageAndKeepsItWhenARunFails) {
  std::ofstream(file("page.html")) << "old page";
  ASSERT_EQ(run_cli(base_args() + " --out " + file("page.html")).exit_code, 0);
  EXPECT_NE(read_text(file("page.html")), "old page");
  const std::string written = read_text(file("page.html"));
  std::ofstream(file("bad.csv")) << "t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot\n0,1,2,nope,0,0,0,0,0,0\n";
  const CliRun r = run_cli("view --map " + kMap + " --trajectory " + file("bad.csv") + " --out " + file("page.html"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(file("page.html")), written);
  EXPECT_EQ(entries(dir_), (std::set<std::string>{"bad.csv", "page.html", "path.csv", "planned.csv"}));
}

TEST_F(ViewCli, BadInputExitsTwoNamingTheOptionAndWritesNothing) {
  ASSERT_EQ(::mkdir(file("folder.html").c_str(), 0755), 0);
  ASSERT_EQ(::mkfifo(file("pipe.html").c_str(), 0644), 0);
  const std::set<std::string> before = entries(dir_);
  struct Case {
    std::string args, names;
  };
  const std::vector<Case> cases = {
      {"view --trajectory " + file("planned.csv") + " --out " + file("p.html"), "--map"},
      {"view --map " + kMap + " --out " + file("p.html"), "--trajectory"},
      {base_args(), "--out"},
      {base_args() + " --out " + file("folder.html"), "--out " + file("folder.html") + ": is a folder"},
      {base_args() + " --out " + file("pipe.html"), "--out " + file("pipe.html") + ": exists and is not a regular file"},
      {base_args() + " --out " + file("page.png"), "--out " + file("page.png") + ": the page is HTML"},
      {base_args() + " --out " + file("missing/page.html"), "--out " + file("missing/page.html")},
      {base_args() + " --vehicle " + file("none.yaml") + " --out " + file("p.html"), "none.yaml"},
      {base_args() + " --executed " + file("none.csv") + " --out " + file("p.html"), "none.csv"},
      {base_args() + " --path " + file("none.csv") + " --out " + file("p.html"), "none.csv"},
      {base_args() + " --stations " + file("none.yaml") + " --out " + file("p.html"), "none.yaml"},
      {"view --map " + file("none.yaml") + " --trajectory " + file("planned.csv") + " --out " + file("p.html"), "none.yaml"},
      {base_args() + " --unknown sometimes --out " + file("p.html"), "--unknown"},
  };
  for (const Case& c : cases) {
    const CliRun r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_EQ(entries(dir_), before) << c.args;
  }
  struct stat st {};
  ASSERT_EQ(::stat(file("pipe.html").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

}  // namespace
}  // namespace holoplan::testing
