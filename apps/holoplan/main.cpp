// The holoplan command-line tool: one subcommand per job (see `holoplan --help`).
#include "cli_common.hpp"

#include <nlohmann/json.hpp>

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
    ++n;
  }
  if (n != 3) throw CliError(kExitBadInput, what + ": expected three comma-separated numbers, got '" + text + "'");
  return out;
}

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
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
