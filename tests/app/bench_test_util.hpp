// Helpers of the bench tests: temporary folders, running a shell command, reading files.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"

namespace holoplan::testing {

/// A fresh empty folder under the test temp dir, unique per call: test runs of other build trees
/// on the same machine neither share nor delete it.
inline std::string fresh_dir(const std::string& name) { return make_temp_dir("bench_" + name); }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct ShellRun {
  int exit_code = -1;
  std::string out;  ///< stdout and stderr
};

/// Runs `command` in a shell, capturing stdout with stderr merged in.
inline ShellRun shell(const std::string& command) {
  const CliRun r = run_command(command + " 2>&1");
  return {r.exit_code, r.out + r.err};
}

constexpr const char* kOmplStatistics = "/usr/bin/ompl_benchmark_statistics";

/// Loads `logs` (a shell word list) into `db` with OMPL's own script; returns its exit code and output.
inline ShellRun load_into_database(const std::string& logs, const std::string& db) {
  return shell(std::string("python3 ") + kOmplStatistics + " " + logs + " -d " + db);
}

/// Runs one SQL query on `db` with python3's sqlite3 and returns the rows, one per line,
/// columns separated by '|'.
inline std::string sql(const std::string& db, const std::string& query) {
  const std::string script = "import sqlite3,sys\nc=sqlite3.connect(sys.argv[1])\n"
                             "for row in c.execute(sys.argv[2]): print('|'.join(str(x) for x in row))\n";
  const std::string path = db + ".query.py";
  std::ofstream(path) << script;
  return shell("python3 " + path + " " + db + " \"" + query + "\"").out;
}

}  // namespace holoplan::testing
