#pragma once
/// \file simulator.hpp
/// The vehicle simulator process: a VehiclePlant behind the UDP link (docs/protocol.md). In real
/// time it steps the physics at a fixed rate and streams telemetry to the sender of the last
/// authenticated packet of the current session; in lock-step mode simulated time advances only on Step messages, each answered by
/// telemetry and then a Heartbeat that marks the step done, and a Heartbeat is answered by one
/// telemetry (so that an executor in real time learns the mode). It honours Reset (docs/protocol.md). It can act as the absolute pose sensor,
/// and can inject packet loss and delay jitter (seeded) to test the executor against a poor link.

#include "holoplan/executor/obstacles.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/executor/udp_link.hpp"
#include "holoplan/executor/vehicle_plant.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace holoplan::executor {

/// The simulated safety scanner and tracker (docs/protocol.md, ObstacleTrack): every period it
/// reports each obstacle whose centre is within range of the vehicle's centre, as it was at the
/// detection, delivered latency_s later; a track that leaves the range is reported once as gone.
struct TrackerParams {
  double rate_hz = 20;            ///< frames per second of simulated time
  double latency_s = 0.03;        ///< from detection to sending
  double range_m = 8;             ///< sensor range from the vehicle's centre
  double noise_m = 0;             ///< 1-sigma on each reported coordinate (velocity: noise_m * rate_hz / 4)
  double miss_probability = 0;    ///< a detection is missed (no report in that frame) with this probability
  std::string validate() const;
};

struct SimulatorParams {
  PlantParams plant;
  bool lockstep = false;
  double physics_rate_hz = 1000;    ///< physics step rate (real time); lock-step steps use 1 ms substeps
  double telemetry_rate_hz = 1000;  ///< real time; lock-step sends one telemetry per Step
  double pose_sensor_rate_hz = 0;   ///< 0: no absolute pose sensor
  double pose_sensor_noise_m = 0.002;       ///< 1-sigma on x and y
  double pose_sensor_noise_rad = 0.002;     ///< 1-sigma on theta
  bool send_ground_truth = true;    ///< GroundTruth with each telemetry (for logs and scoring only)
  double packet_loss = 0;           ///< probability of dropping each link packet, both ways
  double jitter_s = 0;              ///< vehicle -> executor packets delayed by U(0, jitter)
  double duration_s = 0;            ///< stop after this much simulated time; 0 = until asked
  std::uint64_t link_seed = 7;      ///< the link faults' own generator
  int realtime_priority = 0;        ///< > 0: run in SCHED_FIFO at this priority, if permitted
  LinkKey key;                      ///< the link's pre-shared key; default: none (insecure)
  ObstacleScene obstacles;          ///< people and boxes (routes resolved); empty: a static floor
  TrackerParams tracker;
  std::string validate() const;     ///< empty when valid
};

/// Something worth a log line: a plant event or a link event, at simulated time t.
struct SimulatorEvent {
  double t = 0;
  PlantEvent plant = PlantEvent::None;
  const char* what = "";  ///< e.g. "watchdog_tripped", "peer 127.0.0.1:5000"
  kinematics::Pose pose;  ///< true pose then
  double last_command_t = 0;  ///< simulated time of the last valid command
};

/// Counters of the simulator's side of the link.
struct SimulatorStats {
  DropCounters received;          ///< from the executor, after injected loss
  std::uint64_t commands = 0, steps = 0, telemetry_sent = 0, injected_drops = 0;
  std::uint64_t rejected_commands = 0;  ///< Commands with a non-finite or over-limit reference (dropped)
  std::uint64_t resets = 0;             ///< Reset messages honoured
  std::uint64_t rejected_steps = 0;     ///< lock-step Steps of 0 or more than 1 s (dropped, unanswered)
  std::uint64_t hellos = 0;             ///< authenticated Hellos answered with a Welcome
  double sim_time_s = 0;
  // Ground truth of the moving floor, checked at every physics step: the footprint's exact
  // rectangle against each person's disc and each box present.
  std::uint64_t collisions = 0;         ///< times the footprint came into contact with an obstacle
  /// ... of which the vehicle was moving (over 5 mm/s or 0.01 rad/s): the others are people walking
  /// into the standing vehicle (the simulated people do not dodge)
  std::uint64_t collisions_moving = 0;
  double min_separation_m = -1;         ///< smallest footprint-obstacle gap seen (-1: no obstacle ever present)
  std::uint64_t people = 0, boxes = 0;  ///< in the scene
  std::uint64_t people_seen = 0, boxes_seen = 0;  ///< reported by the tracker at least once
  std::uint64_t obstacle_reports = 0;   ///< ObstacleTrack messages sent (before injected loss)
};

class Simulator {
 public:
  /// Binds the UDP socket at `listen` (port 0: pick one; see endpoint()). Throws std::invalid_argument
  /// on bad params, std::runtime_error if the socket cannot bind.
  Simulator(const kinematics::Vehicle& vehicle, const SimulatorParams& params, const Endpoint& listen);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  Endpoint endpoint() const;
  /// Called (on the simulator's thread) for every event; keep it quick.
  void set_event_sink(std::function<void(const SimulatorEvent&)> sink);
  /// Runs until `stop` becomes true or duration_s of simulated time has passed.
  void run(const std::atomic<bool>& stop);
  SimulatorStats stats() const;
  kinematics::Pose true_pose() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A Simulator on its own thread, for tests and `holoplan demo`: starts in the constructor, stops
/// and joins in stop() or the destructor.
class SimulatorThread {
 public:
  SimulatorThread(const kinematics::Vehicle& vehicle, const SimulatorParams& params,
                  const Endpoint& listen = Endpoint{0x7F000001, 0},
                  std::function<void(const SimulatorEvent&)> sink = {});
  ~SimulatorThread();
  Endpoint endpoint() const { return sim_.endpoint(); }
  /// "udp://127.0.0.1:PORT" for the executor.
  std::string link_url() const;
  void stop();
  SimulatorStats stats() const { return sim_.stats(); }
  kinematics::Pose true_pose() const { return sim_.true_pose(); }

 private:
  Simulator sim_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace holoplan::executor
