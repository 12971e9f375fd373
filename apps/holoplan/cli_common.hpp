// Shared plumbing for the holoplan subcommands: error type with an exit code, parsing helpers.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <stdexcept>
#include <string>

namespace holoplan::cli {

/// Exit codes shared by all subcommands (the README's CLI section states the same rule).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,       ///< an internal error that is nobody's input's fault
  kExitBadInput = 2,      ///< bad arguments or options; bad, missing or unreadable files; an output file or
                          ///< folder that cannot be written or that the tool refuses to write; a port in use
  kExitNoPath = 3,        ///< planning found no path within its limits
  kExitTimingFailed = 4,  ///< time parameterisation failed
  kExitExecutionFailed = 5,  ///< the run started and the vehicle did not complete it
};

/// Thrown by a subcommand to stop with a message on stderr and an exit code.
struct CliError : std::runtime_error {
  CliError(int code, const std::string& message) : std::runtime_error(message), exit_code(code) {}
  int exit_code;
  bool json_printed = false;  ///< the subcommand already printed its --json object for this error
};

/// Prints {"status": "error", "exit_code": code, "error": message} as one line on stdout.
void print_json_error(int code, const std::string& message);

/// Runs `body`; when it throws a CliError and `json` is set, first prints one JSON object
/// {"status": "error", "exit_code", "error"} on stdout, so that --json always yields an object.
template <class F>
void with_json_errors(bool json, F&& body) {
  try {
    body();
  } catch (const CliError& e) {
    if (json && !e.json_printed) print_json_error(e.exit_code, e.what());
    throw;
  } catch (const std::exception& e) {
    if (json) print_json_error(kExitBadInput, e.what());
    throw;
  }
}

/// Parses "a,b,c" into three finite numbers of magnitude <= core::kMaxAbsPosition (1e6; larger ones
/// overflow or lose all precision in what follows); `what` names the option in the error.
std::array<double, 3> parse_triple(const std::string& text, const std::string& what);
/// parse_triple for a pose x,y,theta: also |theta| <= core::kMaxAbsHeading (1e3 rad).
std::array<double, 3> parse_pose(const std::string& text, const std::string& what);

/// Registration of each subcommand family (one file each in apps/holoplan/).
void add_vehicle_commands(CLI::App& app);
void add_kinematics_command(CLI::App& app);
void add_map_commands(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_timing_command(CLI::App& app);
void add_execute_commands(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_fleet_commands(CLI::App& app);

/// Runs a loader and turns its exception into a bad-input error (the loaders' messages name the file).
template <class F>
auto load_or_fail(F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const CliError&) {
    throw;
  } catch (const std::exception& e) {
    throw CliError(kExitBadInput, e.what());
  }
}

}  // namespace holoplan::cli
