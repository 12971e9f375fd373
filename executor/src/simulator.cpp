#include "holoplan/executor/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace holoplan::executor {
namespace kin = holoplan::kinematics;

namespace {
constexpr int kQueueSize = 512;  // delayed packets in flight (jitter); full queue drops the newest
constexpr std::uint64_t kSubstepNs = 1'000'000;
// A Step longer than this is invalid (dropped, counted): a wild dt would stall the simulator for hours.
constexpr std::uint64_t kMaxStepNs = 1'000'000'000;
std::uint64_t to_ns(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }
}  // namespace

std::string TrackerParams::validate() const {
  if (!std::isfinite(rate_hz) || rate_hz < 1 || rate_hz > 1000) return "tracker.rate_hz must be in [1, 1000]";
  if (!std::isfinite(latency_s) || latency_s < 0 || latency_s > 1) return "tracker.latency_s must be in [0, 1] s";
  if (!std::isfinite(range_m) || range_m <= 0) return "tracker.range_m must be > 0";
  if (!std::isfinite(noise_m) || noise_m < 0 || noise_m > 1) return "tracker.noise_m must be in [0, 1] m";
  if (!std::isfinite(miss_probability) || miss_probability < 0 || miss_probability >= 1)
    return "tracker.miss_probability must be in [0, 1)";
  return {};
}

std::string SimulatorParams::validate() const {
  if (std::string why = tracker.validate(); !why.empty()) return why;
  if (std::string why = plant.validate(); !why.empty()) return "plant." + why;
  auto rate_ok = [](double r) { return std::isfinite(r) && r >= 10 && r <= 20000; };
  if (!rate_ok(physics_rate_hz)) return "physics_rate_hz must be in [10, 20000]";
  if (!rate_ok(telemetry_rate_hz)) return "telemetry_rate_hz must be in [10, 20000]";
  if (!std::isfinite(pose_sensor_rate_hz) || pose_sensor_rate_hz < 0 || pose_sensor_rate_hz > 1000)
    return "pose_sensor_rate_hz must be in [0, 1000]";
  if (!std::isfinite(pose_sensor_noise_m) || pose_sensor_noise_m < 0) return "pose_sensor_noise_m must be >= 0";
  if (!std::isfinite(pose_sensor_noise_rad) || pose_sensor_noise_rad < 0) return "pose_sensor_noise_rad must be >= 0";
  if (!std::isfinite(packet_loss) || packet_loss < 0 || packet_loss >= 1) return "packet_loss must be in [0, 1)";
  if (!std::isfinite(jitter_s) || jitter_s < 0 || jitter_s > 1) return "jitter_s must be in [0, 1] s";
  if (!std::isfinite(duration_s) || duration_s < 0) return "duration_s must be >= 0";
  if (realtime_priority < 0 || realtime_priority > 99) return "realtime_priority must be in [0, 99]";
  return {};
}

struct Simulator::Impl {
  kin::Vehicle vehicle;
  SimulatorParams params;
  VehiclePlant plant;
  UdpSocket socket;
  VehicleLink link;
  PacketStamper stamper;
  bool told_bad_version = false, told_unauthenticated = false;
  Random link_rng;
  Random sensor_rng;
  std::function<void(const SimulatorEvent&)> sink;
  bool have_peer = false;
  Endpoint peer;
  std::uint32_t last_command_sequence = 0;
  std::uint64_t next_pose_ns = 0;
  // Delayed packets: release time (link clock) and bytes.
  struct Pending {
    bool used = false;
    std::uint64_t release_ns = 0;
    std::size_t size = 0;
    PacketBuffer bytes{};
  };
  Pending queue[kQueueSize];
  PacketBuffer rx{};
  PacketBuffer tx{};
  SimulatorStats stats;
  mutable std::mutex mutex;  // guards `shared` for other threads
  SimulatorStats shared_stats;
  kin::Pose shared_pose;
  // The moving floor, its ground truth and the tracker.
  ObstacleWorld world;
  std::vector<bool> in_contact, seen, reported;  // per obstacle: people first, then boxes
  kin::Pose contact_pose;  // the pose and time of the last contact check, for "moving"
  double contact_t = 0;
  Random tracker_rng;
  std::uint64_t next_track_ns = 0;
  struct PendingTrack {
    bool used = false;
    std::uint64_t release_ns = 0;
    ObstaclePayload payload;
  };
  std::vector<PendingTrack> track_queue;

  Impl(const kin::Vehicle& v, const SimulatorParams& p, const Endpoint& listen)
      : vehicle(v), params(p), plant(v, p.plant), socket(listen), link(p.key, 500'000'000), stamper(0),
        link_rng(p.link_seed),
        sensor_rng(p.plant.seed * 7919u + 13u), world(p.obstacles), tracker_rng(p.plant.seed * 104729u + 71u) {
    const std::size_t n = world.people() + world.boxes();
    in_contact.assign(n, false);
    seen.assign(n, false);
    reported.assign(n, false);
    track_queue.resize(std::max<std::size_t>(64, 4 * n));
    stats.people = world.people();
    stats.boxes = world.boxes();
    shared_pose = plant.pose();
    contact_pose = plant.pose();
  }

  Rect footprint() const {
    const kin::Pose& p = plant.pose();
    return {p.x, p.y, p.theta, 0.5 * vehicle.geometry.footprint_length, 0.5 * vehicle.geometry.footprint_width};
  }

  // Ground truth after each physics step: the footprint against every obstacle present.
  void check_contacts() {
    const double t = plant.time();
    const Rect fp = footprint();
    const kin::Pose& now = plant.pose();
    const double dt = t - contact_t;
    const bool moving = dt > 0 && (std::hypot(now.x - contact_pose.x, now.y - contact_pose.y) > 0.005 * dt ||
                                   std::abs(now.theta - contact_pose.theta) > 0.01 * dt);
    contact_pose = now;
    contact_t = t;
    for (std::size_t i = 0; i < world.people() + world.boxes(); ++i) {
      double gap;
      if (i < world.people()) {
        Point pos, vel;
        world.person_at(i, t, pos, vel);
        gap = rect_disc_gap(fp, pos.x, pos.y, world.person_radius(i));
      } else {
        const std::size_t b = i - world.people();
        if (!world.box_present(b, t)) continue;
        gap = rect_rect_distance(fp, world.box_rect(b));
      }
      const bool contact = gap <= 0;
      if (contact && !in_contact[i]) {
        ++stats.collisions;
        if (moving) ++stats.collisions_moving;
        emit(PlantEvent::None, i < world.people() ? (moving ? "collision with a person (moving)" : "collision with a person (at rest)")
                                                  : (moving ? "collision with a box (moving)" : "collision with a box (at rest)"));
      }
      in_contact[i] = contact;
      const double sep = std::max(gap, 0.0);
      if (stats.min_separation_m < 0 || sep < stats.min_separation_m) stats.min_separation_m = sep;
    }
  }

  void queue_track(const ObstaclePayload& p, std::uint64_t release) {
    for (PendingTrack& q : track_queue) {
      if (q.used) continue;
      q.used = true;
      q.release_ns = release;
      q.payload = p;
      return;
    }
    ++stats.injected_drops;  // queue full
  }

  // One tracker frame when due: each obstacle in range (unless missed), and "gone" for those that left.
  void maybe_track() {
    const std::size_t n = world.people() + world.boxes();
    if (n == 0 || sim_ns() < next_track_ns) return;
    const std::uint64_t now = sim_ns();
    next_track_ns = now + to_ns(1.0 / params.tracker.rate_hz);
    const TrackerParams& tp = params.tracker;
    const double t = plant.time();
    const kin::Pose& v = plant.pose();
    std::uint16_t in_range = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ObstaclePayload p;
      p.sim_time_ns = now;
      p.track_id = static_cast<std::uint32_t>(i + 1);
      bool present = true;
      if (i < world.people()) {
        Point pos, vel;
        world.person_at(i, t, pos, vel);
        p.shape = static_cast<std::uint8_t>(ObstacleShape::Disc);
        p.x = pos.x;
        p.y = pos.y;
        p.vx = vel.x;
        p.vy = vel.y;
        p.radius = world.person_radius(i);
      } else {
        const std::size_t b = i - world.people();
        present = world.box_present(b, t);
        const BoxSpec& spec = world.scene().boxes[b];
        p.shape = static_cast<std::uint8_t>(ObstacleShape::Box);
        p.x = spec.x;
        p.y = spec.y;
        p.theta = spec.theta;
        p.length = spec.length;
        p.width = spec.width;
      }
      const bool visible = present && std::hypot(p.x - v.x, p.y - v.y) <= tp.range_m;
      if (!visible) {
        if (reported[i]) {
          reported[i] = false;
          p.flags = kObstacleGone;
          queue_track(p, now + to_ns(tp.latency_s));
        }
        continue;
      }
      ++in_range;
      if (tp.miss_probability > 0 && tracker_rng.uniform() < tp.miss_probability) continue;
      if (tp.noise_m > 0) {
        p.x += tracker_rng.normal(tp.noise_m);
        p.y += tracker_rng.normal(tp.noise_m);
        if (p.shape == static_cast<std::uint8_t>(ObstacleShape::Disc)) {
          p.vx += tracker_rng.normal(tp.noise_m * tp.rate_hz / 4);
          p.vy += tracker_rng.normal(tp.noise_m * tp.rate_hz / 4);
        }
        p.sigma = tp.noise_m;
      }
      reported[i] = true;
      seen[i] = true;
      queue_track(p, now + to_ns(tp.latency_s));
    }
    for (PendingTrack& q : track_queue)
      if (q.used && q.payload.sim_time_ns == now) q.payload.frame_tracks = in_range;
  }

  // Sends the tracker's reports whose latency has passed, oldest first (through the fault injector).
  void release_tracks() {
    const std::uint64_t now = sim_ns();
    for (;;) {
      PendingTrack* first = nullptr;
      for (PendingTrack& q : track_queue)
        if (q.used && q.release_ns <= now && (!first || q.release_ns < first->release_ns)) first = &q;
      if (!first) return;
      first->used = false;
      if (!have_peer) continue;
      Message m;
      m.obstacle = first->payload;
      ++stats.obstacle_reports;
      send_faulty(m, MessageType::ObstacleTrack);
    }
  }

  std::uint64_t sim_ns() const { return to_ns(plant.time()); }
  // The link's clock: simulated in lock-step, monotonic otherwise.
  std::uint64_t link_ns() const { return params.lockstep ? sim_ns() : monotonic_ns(); }

  void emit(PlantEvent e, const char* what) {
    if (!sink) return;
    SimulatorEvent ev;
    ev.t = plant.time();
    ev.plant = e;
    ev.what = what;
    ev.pose = plant.pose();
    ev.last_command_t = plant.last_command_time();
    sink(ev);
  }

  // Sends through the fault injector: dropped with packet_loss, delayed by U(0, jitter).
  void send_faulty(Message& m, MessageType type) {
    if (!have_peer) return;
    stamper.stamp(m, type, link_ns());
    if (params.packet_loss > 0 && link_rng.uniform() < params.packet_loss) {
      ++stats.injected_drops;
      return;
    }
    const std::size_t n = encode(m, tx, link.auth());
    if (params.jitter_s <= 0) {
      socket.send_to(peer, tx.data(), n);
      return;
    }
    const std::uint64_t release = link_ns() + to_ns(link_rng.uniform(0, params.jitter_s));
    for (Pending& p : queue) {
      if (p.used) continue;
      p.used = true;
      p.release_ns = release;
      p.size = n;
      std::copy(tx.begin(), tx.begin() + n, p.bytes.begin());
      return;
    }
    ++stats.injected_drops;  // queue full
  }

  void flush_queue() {
    const std::uint64_t now = link_ns();
    // Release in order of release time so that jitter reorders packets the way a network does.
    for (;;) {
      Pending* first = nullptr;
      for (Pending& p : queue)
        if (p.used && p.release_ns <= now && (!first || p.release_ns < first->release_ns)) first = &p;
      if (!first) return;
      socket.send_to(peer, first->bytes.data(), first->size);
      first->used = false;
    }
  }

  // Telemetry, then GroundTruth when enabled: through the fault injector, or straight to the peer.
  void send_telemetry(bool faulty = true) {
    Message m;
    TelemetryPayload& t = m.telemetry;
    t.sim_time_ns = sim_ns();
    for (int i = 0; i < 4; ++i) {
      t.encoder_counts[i] = plant.encoder_count(i);
      t.motor_velocity[i] = plant.measured_velocity(i);
    }
    t.status = plant.status() | (params.lockstep ? flag(StatusFlag::LockStep) : 0u);
    t.last_command_sequence = last_command_sequence;
    send_either(m, MessageType::Telemetry, faulty);
    ++stats.telemetry_sent;
    if (params.send_ground_truth) {
      Message g;
      g.pose.sim_time_ns = t.sim_time_ns;
      g.pose.x = plant.pose().x;
      g.pose.y = plant.pose().y;
      g.pose.theta = plant.pose().theta;
      send_either(g, MessageType::GroundTruth, faulty);
    }
  }

  void send_either(Message& m, MessageType type, bool faulty) {
    if (faulty) {
      send_faulty(m, type);
      return;
    }
    stamper.stamp(m, type, link_ns());
    const std::size_t n = encode(m, tx, link.auth());
    socket.send_to(peer, tx.data(), n);
  }

  void maybe_send_pose() {
    if (params.pose_sensor_rate_hz <= 0 || sim_ns() < next_pose_ns) return;
    next_pose_ns = sim_ns() + to_ns(1.0 / params.pose_sensor_rate_hz);
    Message m;
    PosePayload& p = m.pose;
    p.sim_time_ns = sim_ns();
    p.x = plant.pose().x + sensor_rng.normal(params.pose_sensor_noise_m);
    p.y = plant.pose().y + sensor_rng.normal(params.pose_sensor_noise_m);
    p.theta = plant.pose().theta + sensor_rng.normal(params.pose_sensor_noise_rad);
    p.sigma_xy = params.pose_sensor_noise_m;
    p.sigma_theta = params.pose_sensor_noise_rad;
    send_faulty(m, MessageType::PoseMeasurement);
  }

  void step_plant(double dt) {
    const PlantEvent e = plant.step(dt);
    if (e != PlantEvent::None) emit(e, to_string(e));
    check_contacts();
    maybe_track();
  }

  void advance(std::uint64_t dt_ns) {
    while (dt_ns > 0) {
      const std::uint64_t sub = std::min(dt_ns, kSubstepNs);
      step_plant(static_cast<double>(sub) * 1e-9);
      dt_ns -= sub;
    }
  }

  // Called only for an authenticated packet of the current session: its sender is the peer that
  // telemetry goes to, and the session is the one this end's packets carry.
  void handle(const Message& m, const Endpoint& from) {
    stamper.set_session(link.session());
    if (!have_peer || from.address != peer.address || from.port != peer.port) {
      have_peer = true;
      peer = from;
      emit(PlantEvent::None, "peer_connected");
    }
    switch (m.header.type) {
      case MessageType::Command:
        ++stats.commands;
        {
          const std::uint32_t before = plant.status();
          const bool was_idle = (before & (flag(StatusFlag::WatchdogTripped) | flag(StatusFlag::Stopped))) != 0;
          if (!plant.command(m.command.motor_velocity)) {
            // Dropped: it does not feed the watchdog. One line per run of invalid commands.
            ++stats.rejected_commands;
            if (!(before & flag(StatusFlag::CommandRejected))) emit(PlantEvent::None, "command_rejected");
            break;
          }
          last_command_sequence = m.header.sequence;
          if (was_idle) emit(PlantEvent::Resumed, to_string(PlantEvent::Resumed));
        }
        break;
      case MessageType::Reset:
        if (std::isfinite(m.reset.x) && std::isfinite(m.reset.y) && std::isfinite(m.reset.theta)) {
          plant.reset({m.reset.x, m.reset.y, m.reset.theta});
          ++stats.resets;
          emit(PlantEvent::None, "reset");
        }
        break;
      case MessageType::Stop:
        plant.stop();
        emit(PlantEvent::Stopped, to_string(PlantEvent::Stopped));
        break;
      case MessageType::EStop:
        plant.estop();
        emit(PlantEvent::EStop, to_string(PlantEvent::EStop));
        break;
      case MessageType::ClearEStop:
        plant.clear_estop();
        emit(PlantEvent::EStopCleared, to_string(PlantEvent::EStopCleared));
        break;
      case MessageType::Step:
        if (params.lockstep && (m.step.dt_ns == 0 || m.step.dt_ns > kMaxStepNs)) {
          ++stats.rejected_steps;
          break;
        }
        if (params.lockstep) {
          ++stats.steps;
          advance(m.step.dt_ns);
          send_telemetry();
          maybe_send_pose();
          release_tracks();
          flush_queue();
          // The step is done: a Heartbeat the link faults never touch (it is the simulation's clock).
          Message done;
          stamper.stamp(done, MessageType::Heartbeat, sim_ns());
          const std::size_t n = encode(done, tx, link.auth());
          socket.send_to(peer, tx.data(), n);
        }
        break;
      case MessageType::Heartbeat:
        // Real time: the peer is alive and telemetry flows anyway. Lock-step: one telemetry without
        // advancing time, whose LockStep bit tells an executor in real time that it must step.
        if (params.lockstep) send_telemetry(false);
        break;
      default:
        break;
    }
  }

  void drain() {
    for (;;) {
      Endpoint from;
      const std::size_t n = socket.receive(rx, from);
      if (n == 0) return;
      // Loss on the executor -> vehicle direction; lock-step Steps are the simulation's clock and
      // Hellos its start, not link traffic (the type is peeked at; the link authenticates below).
      const std::uint16_t type = n >= 8 ? static_cast<std::uint16_t>(rx[6] | (rx[7] << 8)) : 0;
      const bool exempt = type == static_cast<std::uint16_t>(MessageType::Step) ||
                          type == static_cast<std::uint16_t>(MessageType::Hello);
      if (!exempt && params.packet_loss > 0 && link_rng.uniform() < params.packet_loss) {
        ++stats.injected_drops;
        continue;
      }
      Message m;
      const std::uint64_t source = (static_cast<std::uint64_t>(from.address) << 16) | from.port;
      const LinkVerdict verdict = link.accept(rx.data(), n, m, source);
      if (verdict == LinkVerdict::Handshake) {
        // Answered to its sender only, and never through the fault injector (like a Step's reply).
        const std::size_t size = link.welcome(tx, stamper, link_ns());
        socket.send_to(from, tx.data(), size);
        continue;
      }
      if (verdict == LinkVerdict::Dropped) {
        tell_drop();
        continue;
      }
      handle(m, from);
    }
  }

  // One log line for the first packet of another protocol version and the first that fails
  // authentication: the operator's hint that the other end is outdated or has another key.
  void tell_drop() {
    if (link.last_status() == DecodeStatus::BadVersion && !told_bad_version) {
      told_bad_version = true;
      emit(PlantEvent::None, "dropped a packet of another protocol version (this simulator speaks version 4)");
    }
    if (link.last_status() == DecodeStatus::BadTag && !told_unauthenticated) {
      told_unauthenticated = true;
      emit(PlantEvent::None, "dropped a packet that fails authentication (another key, or forged)");
    }
  }

  void publish() {
    std::lock_guard<std::mutex> lock(mutex);
    stats.received = link.counters();
    stats.hellos = link.hellos();
    stats.sim_time_s = plant.time();
    stats.people_seen = stats.boxes_seen = 0;
    for (std::size_t i = 0; i < seen.size(); ++i) (i < world.people() ? stats.people_seen : stats.boxes_seen) += seen[i];
    shared_stats = stats;
    shared_pose = plant.pose();
  }

  bool done() const { return params.duration_s > 0 && plant.time() >= params.duration_s; }

  void run_lockstep(const std::atomic<bool>& stop) {
    while (!stop.load(std::memory_order_relaxed) && !done()) {
      if (socket.wait_readable(20'000'000)) drain();
      publish();
    }
  }

  void run_realtime(const std::atomic<bool>& stop) {
    const std::uint64_t period = to_ns(1.0 / params.physics_rate_hz);
    const std::uint64_t telemetry_period = to_ns(1.0 / params.telemetry_rate_hz);
    std::uint64_t deadline = monotonic_ns();
    std::uint64_t next_telemetry = deadline;
    int publish_count = 0;
    while (!stop.load(std::memory_order_relaxed) && !done()) {
      deadline += period;
      sleep_until_ns(deadline);
      drain();
      // Catch up (bounded) if the thread was descheduled, so simulated time tracks the wall clock.
      const std::uint64_t now = monotonic_ns();
      int steps = 1;
      if (now > deadline + period) {
        const std::uint64_t behind = (now - deadline) / period;
        steps += static_cast<int>(std::min<std::uint64_t>(behind, 20));
        deadline += std::min<std::uint64_t>(behind, 20) * period;
        if (now > deadline + period) deadline = now;  // too far behind: drop the lost time
      }
      for (int i = 0; i < steps; ++i) step_plant(static_cast<double>(period) * 1e-9);
      if (now >= next_telemetry) {
        next_telemetry += telemetry_period;
        if (next_telemetry < now) next_telemetry = now + telemetry_period;
        send_telemetry();
      }
      maybe_send_pose();
      release_tracks();
      flush_queue();
      if (++publish_count % 10 == 0) publish();
    }
    publish();
  }
};

Simulator::Simulator(const kin::Vehicle& vehicle, const SimulatorParams& params, const Endpoint& listen) {
  if (const std::string why = params.validate(); !why.empty()) throw std::invalid_argument("simulator: " + why);
  impl_ = std::make_unique<Impl>(vehicle, params, listen);
}

Simulator::~Simulator() = default;

Endpoint Simulator::endpoint() const { return impl_->socket.local(); }

void Simulator::set_event_sink(std::function<void(const SimulatorEvent&)> sink) { impl_->sink = std::move(sink); }

void Simulator::run(const std::atomic<bool>& stop) {
  if (impl_->params.realtime_priority > 0) set_realtime_priority(impl_->params.realtime_priority);
  if (impl_->params.lockstep) {
    impl_->run_lockstep(stop);
  } else {
    impl_->run_realtime(stop);
  }
  impl_->publish();
}

SimulatorStats Simulator::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->shared_stats;
}

kin::Pose Simulator::true_pose() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->shared_pose;
}

SimulatorThread::SimulatorThread(const kin::Vehicle& vehicle, const SimulatorParams& params, const Endpoint& listen,
                                 std::function<void(const SimulatorEvent&)> sink)
    : sim_(vehicle, params, listen) {
  sim_.set_event_sink(std::move(sink));
  thread_ = std::thread([this] { sim_.run(stop_); });
}

SimulatorThread::~SimulatorThread() { stop(); }

void SimulatorThread::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string SimulatorThread::link_url() const { return "udp://" + endpoint().to_string(); }

}  // namespace holoplan::executor
