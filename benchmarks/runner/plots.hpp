#pragma once
/// \file plots.hpp
/// Benchmark plots, drawn with Cairo to PNG or SVG (by extension): per planner, the distribution of
/// planning times and path lengths (box 25-75 %, whiskers 5-95 %, median bar, every run as a point),
/// and success over time (fraction of runs solved within each time budget, as a step curve).

#include <string>
#include <vector>

#include "runner/record.hpp"

namespace holoplan::bench {

struct PixelRect {
  double left = 0, top = 0, width = 0, height = 0;
};

struct Rgb {
  double r = 0, g = 0, b = 0;  ///< 0..1
};
/// The colour of the i-th planner (a 10-colour cycle).
Rgb series_color(std::size_t index);

/// One planner's values in a distribution panel.
struct Series {
  std::string name;
  std::vector<double> values;  ///< NaN entries are skipped
  std::string note;            ///< under the category label, e.g. "5/6 solved"
};

struct Panel {
  std::string y_title;
  std::vector<Series> series;
  bool log_scale = false;  ///< log10 axis (used when all values are positive)
};

/// Where a panel landed: plot area, data range, each category's centre u and median v (NaN when empty).
struct PanelLayout {
  PixelRect area;
  double y_min = 0, y_max = 1;  ///< data units (log10 of them when log_scale)
  bool log_scale = false;
  std::vector<double> category_u;
  std::vector<double> median_v;
};

/// Panels side by side under `title`. Throws std::invalid_argument for another extension than .png
/// or .svg, std::runtime_error naming the file when it cannot be written (written atomically).
std::vector<PanelLayout> render_distributions(const std::string& path, const std::string& title,
                                              const std::vector<Panel>& panels, int width_px = 1100, int height_px = 520);

/// One planner's curve: solved fraction(t) = #(solved runs with time <= t) / runs.
struct SuccessCurve {
  std::string name;
  std::vector<double> solve_times_s;  ///< of the solved runs
  int runs = 0;
};

struct SuccessLayout {
  PixelRect area;
  double t_max = 1;                  ///< s, right end of the x axis
  std::vector<double> final_fraction;  ///< per curve, at t_max
};

SuccessLayout render_success(const std::string& path, const std::string& title, const std::vector<SuccessCurve>& curves,
                             double time_limit_s, int width_px = 800, int height_px = 520);

/// The panels and curves of the rows of one map (or all rows when `map` is empty).
std::vector<Panel> distribution_panels(const std::vector<RunRecord>& rows, const std::string& map,
                                       const std::vector<std::string>& planners);
std::vector<SuccessCurve> success_curves(const std::vector<RunRecord>& rows, const std::string& map,
                                         const std::vector<std::string>& planners);

}  // namespace holoplan::bench
