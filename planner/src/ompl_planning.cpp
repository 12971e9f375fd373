// OMPL side of the planner: SE(2) problem on the footprint checker, the slip objective, the
// planners by name, and the hand-written baseline. The only translation unit with OMPL planners.
#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "context_impl.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "ompl_space.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace holoplan::planner {
namespace detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  double w = std::remainder(a, 2.0 * kPi);
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

class FootprintValidity : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si, const maps::FootprintChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override { return checker_.is_free(to_pose(state)); }

 private:
  const maps::FootprintChecker& checker_;
};

// The checker's swept motion check (never tunnels), shortest-arc heading as SE2StateSpace interpolates.
class FootprintMotion : public ob::MotionValidator {
 public:
  FootprintMotion(const ob::SpaceInformationPtr& si, const maps::FootprintChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const maps::MotionCheckResult r = checker_.motion_free(to_pose(s1), to_pose(s2));
    r.free ? ++valid_ : ++invalid_;
    return r.free;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const maps::MotionCheckResult r = checker_.motion_free(to_pose(s1), to_pose(s2));
    if (r.free) {
      ++valid_;
      return true;
    }
    ++invalid_;
    // Back off a little from the first contact (it is reported at or before it).
    const double t = std::max(0.0, r.collision_fraction - 1e-3);
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
    last_valid.second = t;
    return false;
  }

 private:
  const maps::FootprintChecker& checker_;
};

// J = translation + w (l_t / 2) |rotation| (+ clearance term), eq. (27). Admissible heuristic: the
// same without the clearance term (a straight SE(2) edge is the cheapest way between two poses).
class SlipObjective : public ob::OptimizationObjective {
 public:
  SlipObjective(const ob::SpaceInformationPtr& si, const CostParams& params, const maps::FootprintChecker& checker)
      : ob::OptimizationObjective(si), params_(params), checker_(checker) {
    description_ = "translation + slip";
    setCostToGoHeuristic([this](const ob::State* s, const ob::Goal* g) {
      const auto* gs = dynamic_cast<const ob::GoalState*>(g);
      return gs ? motionCostHeuristic(s, gs->getState()) : identityCost();
    });
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const maps::Pose2 a = to_pose(s1), b = to_pose(s2);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double c = len + params_.rotation_weight() * std::fabs(wrap(b.theta - a.theta));
    if (params_.clearance_weight > 0.0 && len > 0.0) {
      const maps::Pose2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.theta + 0.5 * wrap(b.theta - a.theta)};
      const double d = std::max(0.0, checker_.clearance(m).distance);
      c += params_.clearance_weight * len * std::max(0.0, 1.0 - d / params_.clearance_distance);
    }
    return ob::Cost(c);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    const maps::Pose2 a = to_pose(s1), b = to_pose(s2);
    return ob::Cost(std::hypot(b.x - a.x, b.y - a.y) + params_.rotation_weight() * std::fabs(wrap(b.theta - a.theta)));
  }

 private:
  CostParams params_;
  const maps::FootprintChecker& checker_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRT*") return std::make_shared<og::RRTstar>(si);
  if (name == "InformedRRT*") return std::make_shared<og::InformedRRTstar>(si);
  if (name == "BIT*") return std::make_shared<og::BITstar>(si);
  if (name == "ABIT*") return std::make_shared<og::ABITstar>(si);
  if (name == "AIT*") return std::make_shared<og::AITstar>(si);
  if (name == "PRM*") return std::make_shared<og::PRMstar>(si);
  if (name == "LazyPRM*") return std::make_shared<og::LazyPRMstar>(si);
  if (name == "FMT*") return std::make_shared<og::FMT>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  return nullptr;
}

kinematics::Path to_path(const og::PathGeometric& path) {
  kinematics::Path out;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const maps::Pose2 p = to_pose(path.getState(i));
    out.push_back({p.x, p.y, p.theta});
  }
  unwrap_headings(out);
  return out;
}

std::once_flag quiet_once;

}  // namespace

maps::Pose2 to_pose(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void from_pose(const maps::Pose2& p, ob::State* state) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(p.x, p.y);
  s->setYaw(wrap(p.theta));
}

std::shared_ptr<ob::SE2StateSpace> make_space(const maps::OccupancyGrid& grid) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (double gx : {0.0, grid.width * grid.resolution}) {
    for (double gy : {0.0, grid.height * grid.resolution}) {
      const maps::Point2 p = grid.grid_to_map(gx, gy);
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
      lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    }
  }
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo_x), bounds.setHigh(0, hi_x);
  bounds.setLow(1, lo_y), bounds.setHigh(1, hi_y);
  space->setBounds(bounds);
  return space;
}

ob::SpaceInformationPtr make_space_information(const maps::OccupancyGrid& grid, const maps::FootprintChecker& checker) {
  ensure_ompl_quiet();
  auto si = std::make_shared<ob::SpaceInformation>(make_space(grid));
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, checker));
  si->setMotionValidator(std::make_shared<FootprintMotion>(si, checker));
  si->setup();
  return si;
}

void ensure_ompl_quiet() {
  std::call_once(quiet_once, [] { ompl::msg::noOutputHandler(); });
}

void set_ompl_verbose(bool verbose) {
  std::call_once(quiet_once, [] {});
  if (verbose) {
    ompl::msg::useOutputHandler(new ompl::msg::OutputHandlerSTD());  // OMPL keeps it for the process
    ompl::msg::setLogLevel(ompl::msg::LOG_INFO);
  } else {
    ompl::msg::noOutputHandler();
  }
}

OmplOutcome solve_ompl(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                       const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed, const StopCondition& stop,
                       bool first_solution_only, bool simplify) {
  OmplOutcome out;
  ompl::RNG::setSeed(std::max<std::uint32_t>(1, seed));
  ob::SpaceInformationPtr si = make_space_information(context.grid, context.checker);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  from_pose(start, s.get());
  from_pose(goal, g.get());
  pdef->setStartAndGoalStates(s, g, 1e-9);
  auto objective = std::make_shared<SlipObjective>(si, cost, context.checker);
  if (first_solution_only) objective->setCostThreshold(objective->infiniteCost());
  pdef->setOptimizationObjective(objective);
  ob::PlannerPtr planner = make_planner(name, si);
  if (!planner) {
    out.message = "unknown OMPL planner '" + name + "'";
    return out;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  ob::PlannerTerminationCondition ptc([&stop] { return stop.should_stop(); });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
    out.message = std::string(status.asString());
    return out;
  }
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathGeometric copy(*path);
  if (simplify) {
    og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
    simplifier.reduceVertices(copy);
    simplifier.shortcutPath(copy);
  }
  out.solved = true;
  out.path = to_path(copy);
  out.message = "solved";
  return out;
}

OmplOutcome solve_baseline(PlannerContext::Impl& context, const maps::Pose2& start, const maps::Pose2& goal,
                           std::uint32_t seed, const StopCondition& stop) {
  OmplOutcome out;
  ensure_ompl_quiet();
  ompl::RNG::setSeed(std::max<std::uint32_t>(1, seed));
  maps::FclGridChecker& fcl = context.fcl_checker();
  og::SimpleSetup ss(make_space(context.grid));
  ss.setStateValidityChecker([&fcl](const ob::State* st) { return fcl.is_free(to_pose(st)); });
  ob::ScopedState<> s(ss.getStateSpace()), g(ss.getStateSpace());
  from_pose(start, s.get());
  from_pose(goal, g.get());
  ss.setStartAndGoalStates(s, g);
  ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  const ob::PlannerStatus status = ss.solve(ob::PlannerTerminationCondition([&stop] { return stop.should_stop(); }));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    out.message = std::string(status.asString());
    return out;
  }
  ss.simplifySolution();
  out.solved = true;
  out.path = to_path(ss.getSolutionPath());
  out.message = "solved";
  return out;
}

}  // namespace detail

void set_ompl_log_output(bool enabled) { detail::set_ompl_verbose(enabled); }

}  // namespace holoplan::planner
