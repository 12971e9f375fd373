// Shared plumbing for the holoplan subcommands: error type with an exit code, parsing helpers.
#pragma once

#include <CLI/CLI.hpp>

#include <array>
#include <stdexcept>
#include <string>

namespace holoplan::cli {

/// Exit codes shared by all subcommands.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,       ///< an operation failed for a reason that is not the input's fault
  kExitBadInput = 2,      ///< bad arguments, bad files
  kExitNoPath = 3,        ///< planning found no path within its limits
  kExitTimingFailed = 4,  ///< time parameterisation failed
  kExitExecutionFailed = 5,  ///< the run started and the vehicle did not complete it
};

/// Thrown by a subcommand to stop with a message on stderr and an exit code.
struct CliError : std::runtime_error {
  CliError(int code, const std::string& message) : std::runtime_error(message), exit_code(code) {}
  int exit_code;
};

/// Parses "a,b,c" into three finite numbers; `what` names the option in the error.
std::array<double, 3> parse_triple(const std::string& text, const std::string& what);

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

}  // namespace holoplan::cli
