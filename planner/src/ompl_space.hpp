// Internal: the SE(2) space and conversions shared by the OMPL translation units. Includes OMPL.
#pragma once

#include <memory>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "holoplan/maps/footprint_checker.hpp"
#include "holoplan/maps/occupancy_grid.hpp"

namespace holoplan::planner::detail {

maps::Pose2 to_pose(const ompl::base::State* state);
void from_pose(const maps::Pose2& pose, ompl::base::State* state);
/// SE(2) over the map's bounding box in the map frame (origin yaw included).
std::shared_ptr<ompl::base::SE2StateSpace> make_space(const maps::OccupancyGrid& grid);
/// Space information with the footprint checker as validity checker and motion validator.
ompl::base::SpaceInformationPtr make_space_information(const maps::OccupancyGrid& grid,
                                                       const maps::FootprintChecker& checker);
/// Turns OMPL's console output off once per process unless set_ompl_verbose() chose otherwise.
void ensure_ompl_quiet();

}  // namespace holoplan::planner::detail
