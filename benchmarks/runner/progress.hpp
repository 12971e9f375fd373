#pragma once
/// \file progress.hpp
/// A one-line progress bar on stderr (done/total, runs per second, time left), redrawn in place;
/// silent unless enabled (the runner enables it when stderr is a terminal).

#include <chrono>
#include <string>

namespace holoplan::bench {

/// The bar's text for `width` columns, e.g.
/// "[#######.............]  35/120  1.8 run/s  0:47 left  room-64-64-8 BIT*".
std::string format_progress(int done, int total, double runs_per_s, double seconds_left, const std::string& label,
                            int width);

class ProgressBar {
 public:
  ProgressBar(int total, bool enabled);
  ~ProgressBar();
  void set_total(int total);
  /// Redraws with `label` as the current activity (no run finished).
  void show(const std::string& label);
  /// One run finished.
  void tick(const std::string& label);
  /// Clears the line (the next stderr text starts clean).
  void finish();
  bool enabled() const { return enabled_; }

 private:
  void draw(const std::string& label);
  int total_ = 0;
  int done_ = 0;
  bool enabled_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace holoplan::bench
