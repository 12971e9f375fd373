// Helpers for the map I/O tests: a fresh temporary folder per test and small file writers.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps::testing {

inline std::string shared_maps(const std::string& relative) {
  return std::string(HOLOPLAN_SHARED_DIR) + "/maps/" + relative;
}

/// A fresh folder under the GoogleTest temp dir, named after the running test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = ::testing::TempDir() + "holoplan_maps_io_" + info->test_suite_name() + "_" + info->name() + "/";
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + name; }
  /// Writes `content` to `name` in the folder and returns its path.
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream out(path_ + name, std::ios::binary);
    out << content;
    return path_ + name;
  }

 private:
  std::string path_;
};

/// The MapFileError message `fn` throws; fails the test if it throws nothing or something else.
template <typename Fn>
std::string map_error_of(Fn&& fn) {
  try {
    fn();
  } catch (const MapFileError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected MapFileError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected MapFileError, nothing thrown";
  return "";
}

}  // namespace holoplan::maps::testing
