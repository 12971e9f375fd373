// OMPL side of the planner: SE(2) problem on the footprint checker, the slip objective, the
// planners by name, and the hand-written baseline. The only translation unit with OMPL planners.
#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/samplers/InformedStateSampler.h>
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
#include <ompl/util/Exception.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "context_impl.hpp"
#include "holoplan/core/angles.hpp"
#include "holoplan/planner/path_postprocess.hpp"
#include "ompl_probe.hpp"
#include "ompl_space.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace holoplan::planner {
namespace detail {

InformedSuperset informed_superset(const maps::Pose2& s, const maps::Pose2& g, double rotation_weight, double cost) {
  InformedSuperset e;
  if (!std::isfinite(cost)) return e;
  const double focal = std::hypot(g.x - s.x, g.y - s.y);
  const double dtheta = std::fabs(core::wrap_angle(g.theta - s.theta));
  const double diameter = std::max(cost - rotation_weight * dtheta, focal * (1.0 + 1e-9) + 1e-9);
  e.bounded = true;
  e.semi_major = 0.5 * diameter;
  e.semi_minor = std::sqrt(std::max(0.0, e.semi_major * e.semi_major - 0.25 * focal * focal));
  e.cx = 0.5 * (s.x + g.x);
  e.cy = 0.5 * (s.y + g.y);
  e.ux = focal > 0.0 ? (g.x - s.x) / focal : 1.0;
  e.uy = focal > 0.0 ? (g.y - s.y) / focal : 0.0;
  e.mid_theta = s.theta + 0.5 * core::wrap_angle(g.theta - s.theta);
  // B + |dtheta| with the rotation bound B = (cost - focal) / w = (diameter - focal) / w + |dtheta|.
  if (rotation_weight > 0.0) e.arc = std::min(core::kTwoPi, 2.0 * dtheta + (diameter - focal) / rotation_weight);
  return e;
}

bool InformedSuperset::contains(const maps::Pose2& p) const {
  if (!bounded) return true;
  const double dx = p.x - cx, dy = p.y - cy;
  const double a = dx * ux + dy * uy, b = -dx * uy + dy * ux;
  const double in = (a * a) / (semi_major * semi_major) + (semi_minor > 0.0 ? (b * b) / (semi_minor * semi_minor) : (b == 0.0 ? 0.0 : 2.0));
  return in <= 1.0 + 1e-9 && std::fabs(core::wrap_angle(p.theta - mid_theta)) <= 0.5 * arc + 1e-9;
}

namespace {

using core::kPi;

// Into OMPL's SO2 interval [-pi, pi): SO2StateSpace::satisfiesBounds rejects +pi and its distance
// asserts on it. A station facing -x has heading pi; handing that over unwrapped aborted the
// process (RRT*, InformedRRT*, FMT*, KPIECE1) or made the goal invalid (PRM*, LazyPRM*, AIT*).
double wrap_so2(double a) {
  // [-pi, pi), not core's (-pi, pi]: OMPL's SO2 interval is open above.
  double w = core::wrap_angle(a);
  if (w >= kPi) w -= core::kTwoPi;
  return std::max(w, -kPi);
}

// SE(2) whose interpolation stays in [-pi, pi): SO2StateSpace::interpolate wraps with `v > pi`,
// so interpolating across the seam onto a heading of -pi can round to exactly +pi.
class BoundedSe2Space : public ob::SE2StateSpace {
 public:
  void interpolate(const ob::State* from, const ob::State* to, double t, ob::State* state) const override {
    ob::SE2StateSpace::interpolate(from, to, t, state);
    auto* s = state->as<StateType>();
    if (!(s->getYaw() < kPi)) s->setYaw(wrap_so2(s->getYaw()));
  }
};

class FootprintValidity : public ob::StateValidityChecker {
 public:
  FootprintValidity(const ob::SpaceInformationPtr& si, const maps::FootprintChecker& checker, CheckCounter* counter)
      : ob::StateValidityChecker(si), checker_(checker), counter_(counter) {}
  bool isValid(const ob::State* state) const override {
    if (counter_) counter_->count_check();
    return checker_.is_free(to_pose(state));
  }

 private:
  const maps::FootprintChecker& checker_;
  CheckCounter* counter_;
};

// The checker's swept motion check (never tunnels), shortest-arc heading as SE2StateSpace interpolates.
class FootprintMotion : public ob::MotionValidator {
 public:
  FootprintMotion(const ob::SpaceInformationPtr& si, const maps::FootprintChecker& checker, CheckCounter* counter)
      : ob::MotionValidator(si), checker_(checker), counter_(counter) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    if (counter_) counter_->count_check();
    const maps::MotionCheckResult r = checker_.motion_free(to_pose(s1), to_pose(s2));
    r.free ? ++valid_ : ++invalid_;
    return r.free;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (counter_) counter_->count_check();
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
  CheckCounter* counter_;
};

// Direct informed sampling for the slip objective. OMPL's default for an objective without its own
// sampler is rejection from the whole map, and AIT* and BIT* ask it with no attempt limit: on a
// short, nearly straight query the informed set is a sliver and AIT* never returned (a 0.2 s limit
// ran for minutes). Every pose x with h(s, x) + h(x, g) <= c has its position in the ellipse with
// foci s, g and transverse diameter c - w |dtheta(s, g)| (the rotation term is at least w
// |dtheta(s, g)|) and its heading within (B + |dtheta(s, g)|) / 2 of the middle m of the short arc
// from s to g, where B = (c - |s g|) / w bounds the rotation (by the triangle inequality on the
// circle, d(th, s) + d(th, g) >= 2 d(th, m) - |dtheta(s, g)|). Uniform samples of that superset,
// kept when inside the set, are uniform in it;
// after kMaxAttempts misses the last superset sample is returned (still in the map, just not informed).
class SlipInformedSampler : public ob::InformedSampler {
 public:
  SlipInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls, double rotation_weight,
                      const ob::State* start, const ob::State* goal)
      : ob::InformedSampler(pdef, max_calls),
        fallback_(space_->allocDefaultStateSampler()),
        rotation_weight_(rotation_weight),
        s_(to_pose(start)),
        g_(to_pose(goal)),
        bounds_(space_->as<ob::SE2StateSpace>()->getBounds()),
        map_area_((bounds_.high[0] - bounds_.low[0]) * (bounds_.high[1] - bounds_.low[1])) {}

  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    const Shape e = shape(max_cost.value());
    for (unsigned i = 0; i < attempts(); ++i) {
      if (!e.bounded) {
        fallback_->sampleUniform(state);
      } else {
        double x, y;
        do {  // a point of the unit disc, mapped into the ellipse; redrawn while off the map
          const double r = std::sqrt(rng_.uniform01()), phi = rng_.uniformReal(-kPi, kPi);
          const double a = e.semi_major * r * std::cos(phi), b = e.semi_minor * r * std::sin(phi);
          x = e.cx + a * e.ux - b * e.uy;
          y = e.cy + a * e.uy + b * e.ux;
        } while (!(x >= bounds_.low[0] && x <= bounds_.high[0] && y >= bounds_.low[1] && y <= bounds_.high[1]) &&
                 ++i < attempts());
        from_pose({x, y, e.mid_theta + (rng_.uniform01() - 0.5) * e.arc}, state);
      }
      if (!opt_->isCostBetterThan(max_cost, heuristicSolnCost(state))) return true;
    }
    return false;
  }
  bool sampleUniform(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (unsigned i = 0; i < attempts(); ++i)
      if (sampleUniform(state, max_cost) && !opt_->isCostBetterThan(heuristicSolnCost(state), min_cost)) return true;
    return false;
  }
  bool hasInformedMeasure() const override { return true; }
  double getInformedMeasure(const ob::Cost& cost) const override {
    const Shape e = shape(cost.value());
    const double all = space_->getMeasure();
    if (!e.bounded) return all;
    return std::clamp(kPi * e.semi_major * e.semi_minor * e.arc, 1e-12 * all, all);
  }

 private:
  static constexpr unsigned kMaxAttempts = 1000;
  using Shape = InformedSuperset;
  unsigned attempts() const { return std::min(numIters_, kMaxAttempts); }
  Shape shape(double cost) const {
    Shape e = informed_superset(s_, g_, rotation_weight_, cost);
    e.bounded = e.bounded && kPi * e.semi_major * e.semi_minor < map_area_;
    return e;
  }

  ob::StateSamplerPtr fallback_;
  ompl::RNG rng_;
  double rotation_weight_;
  maps::Pose2 s_, g_;
  ob::RealVectorBounds bounds_;
  double map_area_;
};

// J = translation + w (l_t / 2) |rotation| (+ clearance term), eq. (27). Admissible heuristic: the
// same without the clearance term (a straight SE(2) edge is the cheapest way between two poses).
class SlipObjective : public ob::OptimizationObjective {
 public:
  SlipObjective(const ob::SpaceInformationPtr& si, const CostParams& params, const maps::FootprintChecker& checker,
                CheckCounter* counter = nullptr)
      : ob::OptimizationObjective(si), params_(params), checker_(checker), counter_(counter) {
    description_ = "translation + slip";
    setCostToGoHeuristic([this](const ob::State* s, const ob::Goal* g) {
      const auto* gs = dynamic_cast<const ob::GoalState*>(g);
      return gs ? motionCostHeuristic(s, gs->getState()) : identityCost();
    });
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    const auto* goal = dynamic_cast<const ob::GoalState*>(pdef->getGoal().get());
    if (!goal || pdef->getStartStateCount() != 1) return ob::OptimizationObjective::allocInformedStateSampler(pdef, max_calls);
    return std::make_shared<SlipInformedSampler>(pdef, max_calls, params_.rotation_weight(), pdef->getStartState(0),
                                                 goal->getState());
  }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    if (counter_) counter_->count_work();
    const maps::Pose2 a = to_pose(s1), b = to_pose(s2);
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double c = len + params_.rotation_weight() * std::fabs(core::wrap_angle_open_below(b.theta - a.theta));
    if (params_.clearance_weight > 0.0 && len > 0.0) {
      const maps::Pose2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.theta + 0.5 * core::wrap_angle_open_below(b.theta - a.theta)};
      const double d = std::max(0.0, checker_.clearance(m).distance);
      c += params_.clearance_weight * len * std::max(0.0, 1.0 - d / params_.clearance_distance);
    }
    return ob::Cost(c);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    if (counter_) counter_->count_work();
    const maps::Pose2 a = to_pose(s1), b = to_pose(s2);
    return ob::Cost(std::hypot(b.x - a.x, b.y - a.y) + params_.rotation_weight() * std::fabs(core::wrap_angle_open_below(b.theta - a.theta)));
  }

 private:
  CostParams params_;
  const maps::FootprintChecker& checker_;
  CheckCounter* counter_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "RRT*") return std::make_shared<og::RRTstar>(si);
  if (name == "InformedRRT*") return std::make_shared<og::InformedRRTstar>(si);
  // BIT* and ABIT* without graph pruning: pruning removes vertices from OMPL's GNAT, which rebuilds
  // itself whole whenever a removed vertex is a pivot, between two looks at the termination
  // condition (measured: 4-6 s stalls on maze-128-128-2 with a 1 s limit; without pruning the
  // longest stall was 6 ms and the path lengths were the same or shorter).
  if (name == "BIT*") {
    auto p = std::make_shared<og::BITstar>(si);
    p->setPruning(false);
    return p;
  }
  if (name == "ABIT*") {
    auto p = std::make_shared<og::ABITstar>(si);
    p->setPruning(false);
    return p;
  }
  if (name == "AIT*") return std::make_shared<og::AITstar>(si);
  if (name == "PRM*") return std::make_shared<og::PRMstar>(si);
  if (name == "LazyPRM*") return std::make_shared<StoppableLazyPrmStar>(si);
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

// LazyPRM retries a solution after this many new milestones in the solution's component once it
// has one (OMPL's magic::MIN_ADDED_SEGMENTS_FOR_LAZY_OPTIMIZATION, not in its installed headers).
constexpr unsigned kLazyRetryAfterSegments = 5;

// What plan() does after the OMPL planner (simplification here, then shortcut, smoothing, heading
// pass, densify: 1-20 ms measured on the 4-million-cell factory) gets this share of the time left,
// at most kPostprocessReserveMax, so that the whole call ends near the requested limit.
constexpr double kPostprocessReserveShare = 0.1;
constexpr double kPostprocessReserveMax = 0.05;  // s

}  // namespace

maps::Pose2 to_pose(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

void from_pose(const maps::Pose2& p, ob::State* state) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setXY(p.x, p.y);
  s->setYaw(wrap_so2(p.theta));
}

std::shared_ptr<ob::SE2StateSpace> make_space(const maps::OccupancyGrid& grid) {
  auto space = std::make_shared<BoundedSe2Space>();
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

ob::SpaceInformationPtr make_space_information(const maps::OccupancyGrid& grid, const maps::FootprintChecker& checker,
                                               CheckCounter* counter) {
  ensure_ompl_quiet();
  auto si = std::make_shared<ob::SpaceInformation>(make_space(grid));
  si->setStateValidityChecker(std::make_shared<FootprintValidity>(si, checker, counter));
  si->setMotionValidator(std::make_shared<FootprintMotion>(si, checker, counter));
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

ob::PlannerStatus StoppableLazyPrmStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  while (const ob::State* st = pis_.nextStart()) startM_.push_back(addMilestone(si_->cloneState(st)));
  if (startM_.empty()) return ob::PlannerStatus::INVALID_START;
  if (goalM_.empty()) {
    if (const ob::State* st = pis_.nextGoal(ptc)) goalM_.push_back(addMilestone(si_->cloneState(st)));
  }
  if (goalM_.empty()) return ob::PlannerStatus::INVALID_GOAL;

  bestCost_ = opt_->infiniteCost();
  ob::State* work = si_->allocState();
  ob::PathPtr best;
  bool found = false, optimised = false;
  unsigned added_since_try = 0;
  std::pair<std::size_t, std::size_t> pair;
  while (!ptc && !optimised) {
    ++iterations_;
    sampler_->sampleUniform(work);
    const Vertex added = addMilestone(si_->cloneState(work));
    const long component = solutionComponent(&pair);
    if (component < 0) continue;
    // With a solution, only growth of its component can improve it; retry every few milestones.
    if (found && (static_cast<long>(vertexComponentProperty_[added]) != component ||
                  ++added_since_try < kLazyRetryAfterSegments))
      continue;
    added_since_try = 0;
    const Vertex s = startM_[pair.first], g = goalM_[pair.second];
    ob::PathPtr path;
    while (!path && vertexComponentProperty_[s] == vertexComponentProperty_[g] && !ptc) path = constructSolution(s, g);
    if (!path) continue;
    found = true;
    const ob::Cost c = path->cost(opt_);
    if (opt_->isCostBetterThan(c, bestCost_)) best = path, bestCost_ = c;
    optimised = opt_->isSatisfied(c);
  }
  si_->freeState(work);
  if (!best) return ob::PlannerStatus::TIMEOUT;
  ob::PlannerSolution solution(best);
  solution.setPlannerName(getName());
  solution.setOptimized(opt_, bestCost_, optimised);
  pdef_->addSolutionPath(solution);
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void StoppableLazyPrmStar::grow(const ob::PlannerTerminationCondition& ptc) {
  ob::State* work = si_->allocState();
  while (!ptc) {
    sampler_->sampleUniform(work);
    addMilestone(si_->cloneState(work));
  }
  si_->freeState(work);
}

namespace {

OmplOutcome solve_ompl_impl(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                            const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed,
                            const StopCondition& stop, bool first_solution_only, bool simplify, SolveProbe* probe) {
  OmplOutcome out;
  ompl::RNG::setSeed(std::max<std::uint32_t>(1, seed));
  CheckCounter counter;
  if (probe) counter.budget = probe->stop_after_checks;
  ob::SpaceInformationPtr si = make_space_information(context.grid, context.checker, probe ? &counter : nullptr);
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(si->getStateSpace()), g(si->getStateSpace());
  from_pose(start, s.get());
  from_pose(goal, g.get());
  pdef->setStartAndGoalStates(s, g, 1e-9);
  auto objective = std::make_shared<SlipObjective>(si, cost, context.checker, probe ? &counter : nullptr);
  if (first_solution_only) objective->setCostThreshold(objective->infiniteCost());
  pdef->setOptimizationObjective(objective);
  ob::PlannerPtr planner = make_planner(name, si);
  if (!planner) {
    out.message = "unknown OMPL planner '" + name + "'";
    return out;
  }
  // The planner stops a little before the caller's deadline: the post-processing counts too.
  const auto now = std::chrono::steady_clock::now();
  auto planner_deadline = stop.deadline;
  if (stop.deadline != std::chrono::steady_clock::time_point::max() && stop.deadline > now) {
    const double reserve = std::min(kPostprocessReserveMax, kPostprocessReserveShare * stop.remaining_s());
    planner_deadline -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(reserve));
  }
  ob::PlannerTerminationCondition ptc([&] {
    const bool fire = counter.stopped || stop.should_stop() || std::chrono::steady_clock::now() >= planner_deadline;
    if (fire) counter.stopped = true;
    return fire;
  });
  ob::PlannerStatus status = ob::PlannerStatus::UNKNOWN;
  try {
    planner->setProblemDefinition(pdef);
    planner->setup();
    status = planner->solve(ptc);
  } catch (const ompl::Exception& e) {
    out.message = std::string("OMPL: ") + e.what();
  }
  const bool solved = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (solved) {
    og::PathGeometric copy(*pdef->getSolutionPath()->as<og::PathGeometric>());
    // OMPL's simplification only when there is time for it (plan()'s own shortcut follows anyway).
    if (simplify && !ptc()) {
      og::PathSimplifier simplifier(si, pdef->getGoal(), objective);
      simplifier.reduceVertices(copy);
      simplifier.shortcutPath(copy);
    }
    out.solved = true;
    out.path = to_path(copy);
    out.message = "solved";
  } else if (out.message.empty()) {
    out.message = std::string(status.asString());
  }
  if (probe) {
    probe->checks = counter.checks;
    probe->work_after_stop = counter.after_stop;
    probe->stop_fired = counter.stopped;
  }
  return out;
}

}  // namespace

OmplOutcome solve_ompl(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                       const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed, const StopCondition& stop,
                       bool first_solution_only, bool simplify) {
  return solve_ompl_impl(context, name, start, goal, cost, seed, stop, first_solution_only, simplify, nullptr);
}

OmplOutcome solve_ompl_probed(const PlannerContext::Impl& context, const std::string& name, const maps::Pose2& start,
                              const maps::Pose2& goal, const CostParams& cost, std::uint32_t seed,
                              const StopCondition& stop, bool first_solution_only, bool simplify, SolveProbe& probe) {
  return solve_ompl_impl(context, name, start, goal, cost, seed, stop, first_solution_only, simplify, &probe);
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
