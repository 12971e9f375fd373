#include "runner/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace holoplan::bench {

std::string format_progress(int done, int total, double runs_per_s, double seconds_left, const std::string& label,
                            int width) {
  char counts[96];
  std::string left = "--:-- left";
  if (std::isfinite(seconds_left) && seconds_left >= 0.0) {
    const long s = std::lround(seconds_left);
    char buffer[32];
    if (s >= 3600) std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld left", s / 3600, s / 60 % 60, s % 60);
    else std::snprintf(buffer, sizeof buffer, "%ld:%02ld left", s / 60, s % 60);
    left = buffer;
  }
  std::snprintf(counts, sizeof counts, "  %d/%d  %.1f run/s  %s", done, total, std::isfinite(runs_per_s) ? runs_per_s : 0.0,
                left.c_str());
  const int bar = std::clamp(width / 3, 10, 40);
  const double fraction = total > 0 ? std::clamp(static_cast<double>(done) / total, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::floor(fraction * bar));
  std::string out = "[" + std::string(filled, '#') + std::string(bar - filled, '.') + "]" + counts;
  if (!label.empty()) out += "  " + label;
  if (static_cast<int>(out.size()) > width) out.resize(std::max(0, width));
  return out;
}

ProgressBar::ProgressBar(int total, bool enabled)
    : total_(total), enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::set_total(int total) { total_ = total; }

void ProgressBar::show(const std::string& label) { draw(label); }

void ProgressBar::tick(const std::string& label) {
  ++done_;
  draw(label);
}

void ProgressBar::draw(const std::string& label) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // At most ~10 redraws per second, but always the last one.
  if (drawn_ && done_ < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? done_ / elapsed : 0.0;
  const double left = rate > 0.0 ? (total_ - done_) / rate : NAN;
  int width = 100;
  winsize ws{};
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) width = ws.ws_col - 1;
  const std::string line = format_progress(done_, total_, rate, left, label, width);
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace holoplan::bench
