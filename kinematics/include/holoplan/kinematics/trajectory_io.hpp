#pragma once
/// \file trajectory_io.hpp
/// Files other tools read: path CSV (`x,y,theta`), trajectory CSV
/// (`t,x,y,theta,xdot,ydot,thetadot,phi_dot,psi_f_dot,psi_r_dot`, more columns may follow) and
/// trajectory JSON (the same columns, plus the vehicle's name and limits as metadata).
/// Writers write to a temporary file and rename it, so a failed write leaves nothing behind. They refuse
/// (std::domain_error, nothing written) to write a non-finite number: a reader would take it for data.

#include "holoplan/kinematics/trajectory.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <string>

namespace holoplan::kinematics {

/// The trajectory CSV's first ten columns, in the order the writers write them (JSON "columns" too).
inline constexpr const char* kTrajectoryColumns[] = {"t",        "x",        "y",         "theta",    "xdot",
                                                     "ydot",     "thetadot", "phi_dot",   "psi_f_dot", "psi_r_dot"};

/// Reads a path CSV with header `x,y,theta` (extra columns ignored). Throws std::runtime_error naming
/// the file and line on a missing column, a non-number, a non-finite value or a pose out of range
/// (|x|, |y| <= 1e6 m, |theta| <= 1000 rad; core/input_ranges.hpp).
Path read_path_csv(const std::string& path);
void write_path_csv(const std::string& path, const Path& poses);

/// Reads a trajectory CSV (header names as above, in any order; extra columns ignored). Throws
/// std::runtime_error naming the file and line on a bad row, non-finite values, a pose out of range (as
/// for paths), |t| > 1e9 s or decreasing time.
TimedTrajectory read_trajectory_csv(const std::string& path);
void write_trajectory_csv(const std::string& path, const TimedTrajectory& trajectory);
/// JSON: {"vehicle": name, "limits": {...}, "columns": [...], "samples": [[t, x, ...], ...]}.
void write_trajectory_json(const std::string& path, const TimedTrajectory& trajectory, const Vehicle& vehicle);
/// Reads what write_trajectory_json writes ("columns" in any order, extra columns ignored). Throws
/// std::runtime_error naming the file and sample on a missing column, a non-number, non-finite
/// values or decreasing time.
TimedTrajectory read_trajectory_json(const std::string& path);
/// Reads a trajectory in either format: JSON when the file's first non-blank character is '{',
/// CSV otherwise (the extension is not trusted).
TimedTrajectory read_trajectory_file(const std::string& path);

/// "" when every number in `poses` (or `trajectory`) is finite, else which one is not
/// ("sample 12: theta is not finite").
std::string find_non_finite(const Path& poses);
std::string find_non_finite(const TimedTrajectory& trajectory);

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace holoplan::kinematics
