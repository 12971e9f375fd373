// Runs the holoplan binary in a shell and captures its exit code, stdout and stderr.
#pragma once

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace holoplan::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `command` in a shell (as written), capturing its stdout and stderr separately.
inline CliRun run_command(const std::string& command) {
  static int counter = 0;
  // ctest runs test processes in parallel: the pid keeps their stderr files apart.
  const std::string err_path = ::testing::TempDir() + "cli_stderr_" + std::to_string(::getpid()) + "_" +
                               std::to_string(++counter) + ".txt";
  CliRun run;
  FILE* pipe = ::popen(("( " + command + " ) 2>" + err_path).c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer{};
  size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_path);
  std::stringstream ss;
  ss << err.rdbuf();
  run.err = ss.str();
  std::remove(err_path.c_str());
  return run;
}

/// Runs `holoplan <args>` (args are passed to the shell as written).
inline CliRun run_cli(const std::string& args) { return run_command(std::string(HOLOPLAN_CLI) + " " + args); }

/// A new empty folder under the test temp dir, unique per call (mkdtemp), so that tests run in
/// parallel never share one.
inline std::string make_temp_dir(const std::string& name) {
  std::string templ = ::testing::TempDir() + "holoplan_" + name + "_XXXXXX";
  if (!::mkdtemp(templ.data())) return {};
  return templ;
}

/// A folder nobody may create files in: /proc for root (which ignores permission bits), otherwise
/// a fresh folder with its write permission removed.
inline std::string read_only_dir(const std::string& name) {
  if (::geteuid() == 0) return "/proc";
  const std::string dir = make_temp_dir(name);
  ::chmod(dir.c_str(), 0555);
  return dir;
}

inline std::string source_path(const std::string& relative) { return std::string(HOLOPLAN_SOURCE_DIR) + "/" + relative; }

}  // namespace holoplan::testing
