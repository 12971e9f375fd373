// The holoplan command-line tool: one subcommand per job (see `holoplan --help`).
#include "cli_common.hpp"

#include <nlohmann/json.hpp>
#include "holoplan/core/input_ranges.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

namespace holoplan::cli {

void print_json_error(int code, const std::string& message) {
  std::cout << nlohmann::json{{"status", "error"}, {"exit_code", code}, {"error", message}}.dump() << "\n";
}

std::array<double, 3> parse_triple(const std::string& text, const std::string& what) {
  std::array<double, 3> out{};
  std::stringstream in(text);
  std::string item;
  int n = 0;
  while (std::getline(in, item, ',')) {
    if (n == 3) throw CliError(kExitBadInput, what + ": expected three comma-separated numbers, got '" + text + "'");
    try {
      size_t used = 0;
      out[n] = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CliError(kExitBadInput, what + ": '" + item + "' is not a number");
    }
    if (!std::isfinite(out[n])) throw CliError(kExitBadInput, what + ": '" + item + "' is not finite");
    if (std::abs(out[n]) > holoplan::core::kMaxAbsPosition)
      throw CliError(kExitBadInput, what + ": '" + item + "' is out of range (|value| <= 1e6)");
    ++n;
  }
  if (n != 3) throw CliError(kExitBadInput, what + ": expected three comma-separated numbers, got '" + text + "'");
  return out;
}

std::array<double, 3> parse_pose(const std::string& text, const std::string& what) {
  const std::array<double, 3> pose = parse_triple(text, what);
  if (std::abs(pose[2]) > holoplan::core::kMaxAbsHeading)
    throw CliError(kExitBadInput, what + ": heading " + std::to_string(pose[2]) + " rad is out of range (|theta| <= 1000 rad)");
  return pose;
}

namespace {

// The message for a word where a subcommand is expected that names none (CLI11 would only say that a
// subcommand is required), or "" when the command line names known subcommands only.
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  const CLI::App* level = &app;
  std::string path = "holoplan";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return "";
    const auto subcommands = level->get_subcommands([](const CLI::App*) { return true; });
    if (subcommands.empty()) return "";
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : subcommands)
      if (sub->check_name(word)) next = sub;
    if (!next) return path + ": unknown command '" + word + "' (see " + path + " --help)";
    level = next;
    path += " " + word;
  }
  return "";
}

}  // namespace

}  // namespace holoplan::cli

int main(int argc, char** argv) {
  using namespace holoplan::cli;
  CLI::App app{"holoplan: plan, time and execute motions of a West-Asada holonomic ball-track vehicle"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "holoplan 0.1.0");
  add_vehicle_commands(app);
  add_kinematics_command(app);
  add_map_commands(app);
  add_plan_command(app);
  add_timing_command(app);
  add_execute_commands(app);
  add_demo_command(app);
  add_bench_command(app);
  add_render_command(app);
  add_view_command(app);
  add_fleet_commands(app);
  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << unknown << "\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "holoplan: " << e.what() << " (see holoplan --help)\n";
    return kExitBadInput;
  } catch (const CliError& e) {
    std::cerr << "holoplan: " << e.what() << "\n";
    return e.exit_code;
  } catch (const std::exception& e) {
    std::cerr << "holoplan: " << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}
