#pragma once
/// \file path_postprocess.hpp
/// Post-processing that keeps a path collision-free: fixed-heading shortcutting, corner rounding,
/// the heading pass (rotate only where the free heading set forces it) and densifying.
/// Every step re-checks what it changes with the footprint checker.

#include <limits>
#include <optional>

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/planner/objective.hpp"
#include "holoplan/planner/stop_condition.hpp"

namespace holoplan::maps {
class FootprintChecker;
}

namespace holoplan::planner {

/// Poses every <= `spacing` metres of translation and <= `rotation_step` radians of rotation
/// (linear in x, y and unwrapped theta along each segment). Keeps the input poses.
kinematics::Path densify(const kinematics::Path& path, double spacing, double rotation_step);

/// Rewrites theta so consecutive headings differ by less than pi (keeps the first heading).
void unwrap_headings(kinematics::Path& path);

/// Greedy shortcut: from each kept waypoint, jump to the farthest later waypoint reachable by one
/// straight collision-free motion (headings interpolated). Never lengthens the path's cost. Returns
/// an empty path when `stop` fires first.
kinematics::Path shortcut(const kinematics::Path& waypoints, const maps::FootprintChecker& checker,
                          const CostParams& cost, const StopCondition& stop = StopCondition::never());

/// String pulling: moves each interior waypoint straight towards the chord of its neighbours as far
/// as both adjacent motions stay free (bisection), for up to `passes` sweeps. Keeps headings and the
/// end points; never lengthens the path. Returns an empty path when `stop` fires first.
kinematics::Path tighten(const kinematics::Path& waypoints, const maps::FootprintChecker& checker, int passes = 4,
                         const StopCondition& stop = StopCondition::never());

/// Corner refinement, for up to `rounds` rounds while the path gets shorter: splits every segment
/// at its midpoint, tightens, moves each point by a pattern search (8 directions, steps from `step`
/// m halved down to 5 mm) while that shortens its two segments and keeps them free, and drops the
/// points left in line with their neighbours. Frees the corners that tighten() leaves on a wall's
/// face (one corner where the taut path has two, at the ends of the face). Keeps headings and the
/// end points; never lengthens the path; when `stop` fires, returns what it has by then.
/// Not part of plan(): its corners touch the obstacles, which leaves round_corners() no room, and
/// the sharper corners cost more time than the length saves (the demo's dock_1 -> dock_4: 0.09 %
/// shorter, 11.5 % longer to drive; conveyor_9 -> lathe_2: Ipopt no longer converged).
kinematics::Path refine_corners(const kinematics::Path& waypoints, const maps::FootprintChecker& checker, int rounds,
                                double step, const StopCondition& stop = StopCondition::never());

struct HeadingPassParams {
  int headings = 72;             ///< discrete headings on the circle (aligned with the start heading)
  double sample_spacing = 0.05;  ///< m between the samples headings are chosen at
  double max_step = 0.27;        ///< rad, largest heading change between two samples
  int max_repairs = 0;           ///< re-solves without a turn found to collide between two samples
  double max_rotation = std::numeric_limits<double>::infinity();  ///< rad; nothing when more is needed
  /// m; > 0: where no headings get through a gap at most 2 x this wider than the footprint, a fine
  /// search passes it along a line through its middle, shifted by up to this in 1 mm steps, turning
  /// in 1/16 heading steps. 0: no fine search.
  double pinch_shift = 0.0;
  const StopCondition* stop = nullptr;  ///< nothing when it fires first (not owned)
};

/// The heading pass: keeps the x-y track of `path` and chooses headings that make every sample's
/// footprint free with the least total rotation (dynamic programming over discrete headings, rotation
/// bounded per sample so turns spread out), starting at start_theta and ending exactly at goal_theta.
/// The motions between samples are checked (swept); a turn that collides there is excluded and the
/// headings are solved again, up to max_repairs times. A gap about as wide as the footprint, where
/// the solve dies, is passed by a fine search (see pinch_shift), when enabled. Returns a path sampled every <= sample_spacing
/// whose motions are free (up to the final turn onto goal_theta), or nothing.
std::optional<kinematics::Path> assign_headings(const kinematics::Path& path, const maps::FootprintChecker& checker,
                                                double start_theta, double goal_theta,
                                                const HeadingPassParams& params = {});

/// Rounds the corners of a waypoint path with quadratic Bezier arcs (cut distance up to
/// `max_cut` m each side, halved until the arc is free at its poses' headings, or the corner kept),
/// then moves each rounded corner towards its neighbours' chord while the arcs and legs stay free
/// (the arc, not the corner, is what has to clear the obstacle). Returns a dense path (samples
/// <= `spacing` apart on the arcs).
kinematics::Path round_corners(const kinematics::Path& waypoints, const maps::FootprintChecker& checker,
                               double max_cut, double spacing);

/// Smooths the headings of a dense path: each heading becomes the mean over the `half_window` poses
/// on either side (fewer near the ends, which stay exact). Where a smoothed motion collides, the
/// headings within half_window poses of it are the original ones again, blending back to the smoothed
/// ones over the next half_window poses; up to `rounds` times, then the input is returned. Keeps x-y.
/// Why: the heading pass turns at constant rates that jump from pose to pose, and the timing's spline
/// through such jumps is slow (acceleration and jerk limits) and leaves the checked path.
kinematics::Path smooth_headings(const kinematics::Path& path, const maps::FootprintChecker& checker, int half_window,
                                 int rounds = 8);

/// Index of the first pose of `path` that collides or whose motion from the previous pose collides
/// (swept check, unwrapped headings); -1 when all free.
long first_collision(const kinematics::Path& path, const maps::FootprintChecker& checker);

}  // namespace holoplan::planner
