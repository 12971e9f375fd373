// The link's soak (issue 21; a benchmark, not a unit test): the simulator and the executor in real
// time over loopback with 10 % loss and 20 ms jitter, through a tap that records every packet both
// ways, while a forger injects invalid packets and replays recorded ones at 1 kHz to both ends. It
// runs fig10 again and again (each run from a Reset) for --minutes, then floods a pair of link ends
// with --flood forged and replayed packets, and prints (and checks):
//   forged accepted (must be 0), tracking per run, RSS growth, missed watchdogs, cycle jitter p99.9.
// Exit 0 when every check holds, 1 otherwise.
//
//   soak_link [--minutes N] [--flood COUNT] [--forger 0|1] [--rt-priority P (0: normal scheduling)] [--seed S]
// The simulator, the tap and the control loop run in SCHED_FIFO at P (default 50) when permitted:
// on a loaded machine normal scheduling stalls a thread past the 100 ms stale-telemetry timeout.
#include "holoplan/executor/execution.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/executor/simulator.hpp"
#include "holoplan/executor/udp_link.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <algorithm>
#include <pthread.h>
#include <sched.h>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {

struct Datagram {
  ex::PacketBuffer bytes{};
  std::size_t size = 0;
};

long rss_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

std::uint16_t type_of(const Datagram& d) {
  return d.size >= 8 ? static_cast<std::uint16_t>(d.bytes[6] | (d.bytes[7] << 8)) : 0;
}

// Forwards executor <-> simulator, records both directions, and every millisecond sends one forged
// or replayed packet from its own socket to one of the two ends. Whatever that socket gets back is
// counted: the simulator answers only Hellos (with a Welcome); anything else means a forged or
// replayed packet was taken for the peer.
class Tap {
 public:
  Tap(const ex::Endpoint& sim, std::uint64_t seed, bool forge, int rt_priority) : sim_(sim), rng_(seed), forge_(forge) {
    thread_ = std::thread([this, rt_priority] {
      if (rt_priority > 0) ex::set_realtime_priority(rt_priority);
      run();
    });
  }
  ~Tap() {
    stop_ = true;
    thread_.join();
  }
  ex::Endpoint front() const { return front_.local(); }
  std::uint64_t forged_sent() const { return forged_sent_; }
  std::uint64_t replayed_sent() const { return replayed_sent_; }
  std::uint64_t welcomes_back() const { return welcomes_back_; }
  std::uint64_t other_back() const { return other_back_; }

 private:
  static constexpr std::size_t kRing = 4096;

  void record(std::vector<Datagram>& ring, std::size_t& next, const Datagram& d) {
    if (ring.size() < kRing) {
      ring.push_back(d);
    } else {
      ring[next++ % kRing] = d;
    }
  }

  void forge() {
    const ex::Endpoint to = (ticks_ & 1) && have_executor_ ? executor_ : sim_;
    const bool to_sim = !((ticks_ & 1) && have_executor_);
    Datagram d;
    const int kind = static_cast<int>(rng_() % 5);
    if (kind == 0) {  // random bytes, random length
      d.size = rng_() % d.bytes.size();
      for (std::size_t i = 0; i < d.size; ++i) d.bytes[i] = static_cast<std::uint8_t>(rng_());
      ++forged_sent_;
    } else if (kind <= 2) {  // a well-formed packet with a valid CRC: no tag, or another key's
      ex::Message m;
      const ex::MessageType types[] = {ex::MessageType::Command, ex::MessageType::Reset, ex::MessageType::EStop,
                                       ex::MessageType::Hello, ex::MessageType::Telemetry, ex::MessageType::Welcome};
      m.header = {types[rng_() % 6], static_cast<std::uint32_t>(1 + rng_() % 50), static_cast<std::uint32_t>(rng_()),
                  ex::monotonic_ns()};
      for (double& w : m.command.motor_velocity) w = 20;
      m.reset = {5, 5, 1};
      m.welcome = {rng_(), rng_()};
      d.size = ex::encode(m, d.bytes, kind == 1 ? ex::kInsecureAuth : wrong_);
      ++forged_sent_;
    } else {  // a recorded genuine packet, replayed to the end it was meant for
      const std::vector<Datagram>& ring = to_sim ? to_sim_ : to_executor_;
      if (ring.empty()) return;
      d = ring[rng_() % ring.size()];
      ++replayed_sent_;
    }
    forger_.send_to(to, d.bytes.data(), d.size);
  }

  void run() {
    std::uint64_t next_forge = ex::monotonic_ns();
    while (!stop_) {
      front_.wait_readable(200'000);
      Datagram d;
      ex::Endpoint from;
      while ((d.size = front_.receive(d.bytes, from)) > 0) {
        executor_ = from;
        have_executor_ = true;
        back_.send_to(sim_, d.bytes.data(), d.size);
        record(to_sim_, next_sim_, d);
      }
      while ((d.size = back_.receive(d.bytes, from)) > 0) {
        if (have_executor_) front_.send_to(executor_, d.bytes.data(), d.size);
        record(to_executor_, next_executor_, d);
      }
      while ((d.size = forger_.receive(d.bytes, from)) > 0) {
        if (type_of(d) == static_cast<std::uint16_t>(ex::MessageType::Welcome)) {
          ++welcomes_back_;
        } else {
          ++other_back_;
        }
      }
      const std::uint64_t now = ex::monotonic_ns();
      if (forge_ && now >= next_forge) {
        next_forge += 1'000'000;
        if (next_forge < now) next_forge = now + 1'000'000;  // after a stall: keep the rate, not a burst
        ++ticks_;
        forge();
      }
    }
  }

  ex::Endpoint sim_, executor_;
  bool have_executor_ = false;
  ex::UdpSocket front_{ex::Endpoint{0x7F000001, 0}}, back_{ex::Endpoint{0x7F000001, 0}},
      forger_{ex::Endpoint{0x7F000001, 0}};
  std::vector<Datagram> to_sim_, to_executor_;
  std::size_t next_sim_ = 0, next_executor_ = 0;
  std::mt19937_64 rng_;
  const ex::LinkAuth wrong_{ex::LinkKey::generate(), 0};
  bool forge_;
  std::uint64_t ticks_ = 0;
  std::atomic<std::uint64_t> forged_sent_{0}, replayed_sent_{0}, welcomes_back_{0}, other_back_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Both link ends in memory after a genuine session, flooded with `count` forged and replayed
// packets interleaved with fresh genuine ones: returns how many forged or replayed were accepted
// (and checks that every genuine one still was).
std::uint64_t flood(std::uint64_t count, std::uint64_t seed, std::uint64_t& genuine_missed) {
  const ex::LinkKey key = ex::LinkKey::generate();
  ex::VehicleLink vehicle(key);
  ex::ExecutorLink executor(key);
  ex::PacketStamper vstamp(0), estamp(0);
  Datagram d;
  ex::Message m, out;
  // The handshake.
  executor.hello(m);
  estamp.stamp(m, ex::MessageType::Hello, 0);
  d.size = ex::encode(m, d.bytes, executor.auth());
  vehicle.accept(d.bytes.data(), d.size, out);
  d.size = vehicle.welcome(d.bytes, vstamp, 0);
  executor.accept(d.bytes.data(), d.size, out);
  estamp.set_session(executor.session());
  vstamp.set_session(executor.session());
  // An earlier session of the same vehicle, and another vehicle start, recorded too.
  std::vector<Datagram> recorded;
  ex::VehicleLink other_start(key);
  std::mt19937_64 rng(seed);
  const ex::LinkAuth wrong{ex::LinkKey::generate(), vehicle.auth().link_nonce};
  std::uint64_t accepted_forged = 0, ts = 1'000'000;
  genuine_missed = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (i % 64 == 0) {  // a genuine Command and a genuine telemetry, which must be accepted
      ts += 1'000'000;
      estamp.stamp(m, ex::MessageType::Command, ts);
      d.size = ex::encode(m, d.bytes, executor.auth());
      if (vehicle.accept(d.bytes.data(), d.size, out) != ex::LinkVerdict::Accepted) ++genuine_missed;
      if (recorded.size() < 4096) recorded.push_back(d);
      vstamp.stamp(m, ex::MessageType::Telemetry, ts);
      d.size = ex::encode(m, d.bytes, vehicle.auth());
      if (executor.accept(d.bytes.data(), d.size, out) != ex::LinkVerdict::Accepted) ++genuine_missed;
      if (recorded.size() < 4096) recorded.push_back(d);
      continue;
    }
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0 && !recorded.empty()) {
      d = recorded[rng() % recorded.size()];  // replayed as it was
    } else if (kind == 1 && !recorded.empty()) {
      d = recorded[rng() % recorded.size()];  // its sequence moved on, the CRC made valid, the old tag kept
      ex::Message decoded;
      if (ex::decode(d.bytes.data(), d.size, decoded) == ex::DecodeStatus::Ok) {
        decoded.header.sequence += 1 + static_cast<std::uint32_t>(rng() % 1000);
        ex::PacketBuffer tag_of_original;
        std::copy(d.bytes.begin() + static_cast<std::ptrdiff_t>(d.size - ex::kTagSize), d.bytes.begin() + static_cast<std::ptrdiff_t>(d.size), tag_of_original.begin());
        d.size = ex::encode(decoded, d.bytes, ex::kInsecureAuth);
        std::copy(tag_of_original.begin(), tag_of_original.begin() + ex::kTagSize, d.bytes.begin() + static_cast<std::ptrdiff_t>(d.size - ex::kTagSize));
      }
    } else {  // forged with a valid CRC: another key, or no tag, for the current session
      ex::Message f;
      f.header = {rng() % 2 ? ex::MessageType::Command : ex::MessageType::Telemetry, executor.session() + static_cast<std::uint32_t>(rng() % 2),
                  static_cast<std::uint32_t>(rng()), ts};
      d.size = ex::encode(f, d.bytes, rng() % 2 ? wrong : ex::kInsecureAuth);
    }
    if (vehicle.accept(d.bytes.data(), d.size, out) == ex::LinkVerdict::Accepted) ++accepted_forged;
    if (executor.accept(d.bytes.data(), d.size, out) == ex::LinkVerdict::Accepted) ++accepted_forged;
    if (other_start.accept(d.bytes.data(), d.size, out) == ex::LinkVerdict::Accepted) ++accepted_forged;
  }
  return accepted_forged;
}

// One SCHED_FIFO thread per CPU, pinned there, that sleeps 1 ms again and again and records every
// wake-up that comes more than kStallS late: stalls of a CPU (a vCPU descheduled by its host), which no
// thread of this process can prevent, told apart from the link's own faults.
class StallMonitor {
 public:
  static constexpr double kStallS = 0.050;
  explicit StallMonitor(int rt_priority) {
    const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned cpu = 0; cpu < cpus; ++cpu) threads_.emplace_back([this, rt_priority, cpu] { watch(rt_priority, cpu); });
  }
  ~StallMonitor() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }
  // Stalls as (last wake-up before, first wake-up after), monotonic ns, of every CPU.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> stalls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stalls_;
  }
  // True when a stall ended within `before_s` before t (or overlaps t).
  bool stalled_before(std::uint64_t t, double before_s) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto window = static_cast<std::uint64_t>(before_s * 1e9);
    return std::any_of(stalls_.begin(), stalls_.end(),
                       [&](const auto& s) { return s.first <= t && s.second + window >= t; });
  }

 private:
  void watch(int rt_priority, unsigned cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (rt_priority > 0) ex::set_realtime_priority(rt_priority);
    std::uint64_t last = ex::monotonic_ns();
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const std::uint64_t now = ex::monotonic_ns();
      if (now - last > static_cast<std::uint64_t>((kStallS + 0.001) * 1e9)) {
        std::lock_guard<std::mutex> lock(mutex_);
        stalls_.emplace_back(last, now);
      }
      last = now;
    }
  }

  mutable std::mutex mutex_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> stalls_;
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

struct SoakOptions {
  double minutes = 1;
  std::uint64_t flood_count = 1'000'000, seed = 21;
  bool forge = true;
  int rt_priority = 50;
};

// false (after printing why) on an unknown option or a value out of range.
bool parse_options(int argc, char** argv, SoakOptions& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--minutes") {
      o.minutes = std::atof(argv[i + 1]);
    } else if (a == "--flood") {
      o.flood_count = std::strtoull(argv[i + 1], nullptr, 10);
    } else if (a == "--rt-priority") {
      o.rt_priority = std::atoi(argv[i + 1]);
    } else if (a == "--forger") {
      o.forge = std::atoi(argv[i + 1]) != 0;
    } else if (a == "--seed") {
      o.seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else {
      std::fprintf(stderr, "soak_link: unknown option %s (--minutes N, --flood COUNT, --forger 0|1, --rt-priority P, --seed S)\n", a.c_str());
      return false;
    }
  }
  if (!(o.minutes > 0) || o.minutes > 24 * 60) {
    std::fprintf(stderr, "soak_link: --minutes must be in (0, 1440]\n");
    return false;
  }
  return true;
}

// What the live part measured, over all runs.
struct LiveFigures {
  std::vector<double> p999, rms, max_error, final_error;
  std::uint64_t runs = 0, completed = 0, rt_runs = 0, exec_unauthenticated = 0, exec_old_session = 0;
  std::uint64_t aborted_in_stall = 0;  // runs that stopped on stale telemetry right after a CPU stall
  long rss_first = -1, rss_last = -1;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> driven;  // wall time from the first Command to each run's end
};

void print_run(const LiveFigures& f, const ex::ExecutionResult& r, std::uint64_t run_trips, bool in_stall) {
  std::printf("  run %llu: %s (%s) after %.1f s, final %.2f mm, rms %.2f mm, max %.2f mm, jitter p99.9 %.2f ms max %.1f ms; "
              "telemetry %llu; watchdog trips %llu; executor dropped %llu unauthenticated, %llu old-session, %llu out-of-order, %llu stale%s%s\n",
              static_cast<unsigned long long>(f.runs), ex::to_string(r.status), ex::to_string(r.stop_reason), r.duration_s,
              r.final_position_error_m * 1e3, r.rms_tracking_error_m * 1e3, r.max_tracking_error_m * 1e3,
              r.period_jitter_p999_s * 1e3, r.period_jitter_max_s * 1e3,
              static_cast<unsigned long long>(r.telemetry_received), static_cast<unsigned long long>(run_trips),
              static_cast<unsigned long long>(r.drops.unauthenticated),
              static_cast<unsigned long long>(r.drops.old_session), static_cast<unsigned long long>(r.drops.out_of_order),
              static_cast<unsigned long long>(r.drops.stale),
              r.stop_reason == ex::StopReason::TelemetryStale
                  ? (" (no telemetry for " + std::to_string(static_cast<int>(r.stale_detect_latency_s * 1e3)) + " ms)").c_str()
                  : "",
              in_stall ? " [right after a CPU stall]" : "");
  std::fflush(stdout);
}

// fig10 again and again over the tap until end_ns.
LiveFigures run_live(const kin::TimedTrajectory& traj, const kin::Vehicle& v, const ex::ExecutorParams& ep, const Tap& tap,
                     std::uint64_t end_ns, const StallMonitor& monitor, std::mutex& events_mutex,
                     const std::vector<std::uint64_t>& trips_ns) {
  LiveFigures f;
  while (ex::monotonic_ns() < end_ns) {
    const std::uint64_t t0 = ex::monotonic_ns();
    const ex::ExecutionResult r = ex::execute(traj, v, ep, tap.front());
    const std::uint64_t t1 = ex::monotonic_ns();
    f.driven.emplace_back(t1 - std::min<std::uint64_t>(t1 - t0, static_cast<std::uint64_t>(r.duration_s * 1e9)), t1);
    std::uint64_t run_trips = 0;
    {
      std::lock_guard<std::mutex> lock(events_mutex);
      for (std::uint64_t t : trips_ns) run_trips += t >= t0 && t <= t1;
    }
    ++f.runs;
    f.completed += r.status == ex::ExecutionStatus::Completed;
    // The stale-telemetry timeout counts from the last telemetry, so a stall within that time before
    // the abort (plus one control cycle) is what stopped the run.
    const bool in_stall = r.stop_reason == ex::StopReason::TelemetryStale &&
                          monitor.stalled_before(t1, r.stale_detect_latency_s + 0.02);
    f.aborted_in_stall += in_stall;
    f.rt_runs += r.realtime_priority;
    f.p999.push_back(r.period_jitter_p999_s);
    f.rms.push_back(r.rms_tracking_error_m);
    f.max_error.push_back(r.max_tracking_error_m);
    f.final_error.push_back(r.final_position_error_m);
    f.exec_unauthenticated += r.drops.unauthenticated;
    f.exec_old_session += r.drops.old_session;
    if (f.runs == 1) f.rss_first = rss_kib();
    f.rss_last = rss_kib();
    print_run(f, r, run_trips, in_stall);
  }
  return f;
}

double worst(const std::vector<double>& x) { return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end()); }
double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  std::sort(x.begin(), x.end());
  return x[x.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  SoakOptions o;
  if (!parse_options(argc, argv, o)) return 2;
  const kin::Vehicle v = kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
  const kin::TimedTrajectory traj = ex::fig10_maneuver(v, ex::ManeuverParams{}).trajectory;
  const ex::LinkKey key = ex::LinkKey::generate();
  const StallMonitor monitor(o.rt_priority);

  ex::SimulatorParams sp;
  sp.key = key;
  sp.packet_loss = 0.10;
  sp.jitter_s = 0.020;
  sp.link_seed = o.seed;
  sp.realtime_priority = o.rt_priority;
  std::mutex events_mutex;
  std::uint64_t peers = 0;
  std::vector<std::uint64_t> trips_ns;  // wall times of watchdog trips
  ex::SimulatorThread sim(v, sp, ex::Endpoint{0x7F000001, 0}, [&](const ex::SimulatorEvent& e) {
    std::lock_guard<std::mutex> lock(events_mutex);
    if (e.plant == ex::PlantEvent::WatchdogTripped) {
      trips_ns.push_back(ex::monotonic_ns());
      std::printf("  watchdog tripped at simulated t = %.3f s, %.0f ms after the last valid Command\n", e.t,
                  (e.t - e.last_command_t) * 1e3);
    }
    if (std::strcmp(e.what, "peer_connected") == 0) ++peers;
  });
  Tap tap(sim.endpoint(), o.seed, o.forge, o.rt_priority);

  ex::ExecutorParams ep;
  ep.key = key;
  ep.reset_to_start = true;
  ep.realtime_priority = o.rt_priority;
  std::printf("soak_link: fig10 (%.1f s) on the prototype, real time 100 Hz, 10%% loss, 20 ms jitter, forger at 1 kHz, %.1f min\n",
              traj.duration(), o.minutes);
  std::fflush(stdout);
  const std::uint64_t end_ns = ex::monotonic_ns() + static_cast<std::uint64_t>(o.minutes * 60e9);
  const LiveFigures f = run_live(traj, v, ep, tap, end_ns, monitor, events_mutex, trips_ns);
  sim.stop();
  const ex::SimulatorStats st = sim.stats();
  // A trip while a run drives is a missed watchdog (unless a CPU stall just before it kept the
  // Commands from being sent); one after a run is the vehicle stopping when the run's final Stop was
  // lost (the injected loss), which is what the watchdog is for.
  std::uint64_t watchdog_trips = 0, trips_in_stall = 0, trips_after = 0;
  for (std::uint64_t t : trips_ns) {
    const bool during = std::any_of(f.driven.begin(), f.driven.end(), [t](const auto& w) { return t >= w.first && t <= w.second; });
    if (!during) {
      ++trips_after;
    } else if (monitor.stalled_before(t, 0.15)) {
      ++trips_in_stall;
    } else {
      ++watchdog_trips;
    }
  }
  const auto stalls = monitor.stalls();
  double longest_stall_s = 0.0;
  std::uint64_t stalls_over_90ms = 0;
  for (const auto& s : stalls) {
    longest_stall_s = std::max(longest_stall_s, (s.second - s.first) * 1e-9);
    stalls_over_90ms += s.second - s.first > 90'000'000;
  }

  std::uint64_t genuine_missed = 0;
  const std::uint64_t flood_accepted = flood(o.flood_count, o.seed, genuine_missed);

  // Every genuine packet reaches the simulator from the tap's one socket: one peer. A forged or
  // replayed packet taken by it would make the forger its peer (another peer_connected) and send
  // telemetry to the forger.
  const std::uint64_t forged_accepted_live = tap.other_back() + (peers > 1 ? peers - 1 : 0);
  std::printf("live: %llu runs, %llu completed; forger sent %llu forged + %llu replayed; got back %llu Welcomes (replayed Hellos), %llu other\n",
              static_cast<unsigned long long>(f.runs), static_cast<unsigned long long>(f.completed),
              static_cast<unsigned long long>(tap.forged_sent()), static_cast<unsigned long long>(tap.replayed_sent()),
              static_cast<unsigned long long>(tap.welcomes_back()), static_cast<unsigned long long>(tap.other_back()));
  std::printf("live: simulator dropped %llu unauthenticated, %llu old-session, %llu wrong-source, %llu other-version, %llu corrupt, %llu duplicate, %llu out-of-order, %llu stale; %llu peer(s) for %llu runs\n",
              static_cast<unsigned long long>(st.received.unauthenticated), static_cast<unsigned long long>(st.received.old_session),
              static_cast<unsigned long long>(st.received.wrong_source), static_cast<unsigned long long>(st.received.bad_version),
              static_cast<unsigned long long>(st.received.corrupt), static_cast<unsigned long long>(st.received.duplicate),
              static_cast<unsigned long long>(st.received.out_of_order), static_cast<unsigned long long>(st.received.stale),
              static_cast<unsigned long long>(peers), static_cast<unsigned long long>(f.runs));
  std::printf("live: executor dropped %llu unauthenticated, %llu old-session (all runs)\n",
              static_cast<unsigned long long>(f.exec_unauthenticated), static_cast<unsigned long long>(f.exec_old_session));
  std::printf("tracking: final error max %.2f mm, rms median %.2f mm / max %.2f mm, max error max %.2f mm\n",
              worst(f.final_error) * 1e3, median(f.rms) * 1e3, worst(f.rms) * 1e3, worst(f.max_error) * 1e3);
  std::printf("control loop in SCHED_FIFO: %llu of %llu runs\n", static_cast<unsigned long long>(f.rt_runs),
              static_cast<unsigned long long>(f.runs));
  std::printf("control-cycle period jitter p99.9: median over runs %.2f ms, worst run %.2f ms\n", median(f.p999) * 1e3,
              worst(f.p999) * 1e3);
  std::printf("CPU stalls (a 1 ms SCHED_FIFO sleep, one per CPU, waking > %.0f ms late): %zu, %llu over 90 ms, longest %.1f ms\n",
              StallMonitor::kStallS * 1e3, stalls.size(), static_cast<unsigned long long>(stalls_over_90ms), longest_stall_s * 1e3);
  std::printf("runs aborted on stale telemetry: %llu right after a CPU stall, %llu otherwise\n",
              static_cast<unsigned long long>(f.aborted_in_stall),
              static_cast<unsigned long long>(f.runs - f.completed - f.aborted_in_stall));
  std::printf("RSS: %ld KiB after run 1, %ld KiB at the end (growth %ld KiB)\n", f.rss_first, f.rss_last, f.rss_last - f.rss_first);
  std::printf("missed watchdogs (trips while driven): %llu, and %llu right after a CPU stall; trips after a run (its final Stop lost): %llu\n",
              static_cast<unsigned long long>(watchdog_trips), static_cast<unsigned long long>(trips_in_stall),
              static_cast<unsigned long long>(trips_after));
  std::printf("flood: %llu forged and replayed packets at both ends and a restarted vehicle: %llu accepted; genuine missed %llu\n",
              static_cast<unsigned long long>(o.flood_count), static_cast<unsigned long long>(flood_accepted),
              static_cast<unsigned long long>(genuine_missed));
  struct Check {
    const char* what;
    bool holds;
  };
  const Check checks[] = {
      {"no forged or replayed packet accepted (live)", forged_accepted_live == 0},
      {"no forged or replayed packet accepted (flood), every genuine one accepted", flood_accepted == 0 && genuine_missed == 0},
      {"every run completed, but for those a CPU stall stopped", f.runs > 0 && f.completed + f.aborted_in_stall == f.runs},
      {"tracking error below 50 mm in every run", worst(f.max_error) < 0.05},
      {"no missed watchdog but right after a CPU stall", watchdog_trips == 0},
      {"RSS growth below 4 MiB", f.rss_last - f.rss_first < 4096},
  };
  bool ok = true;
  for (const Check& c : checks) {
    std::printf("  [%s] %s\n", c.holds ? "ok" : "FAILED", c.what);
    ok = ok && c.holds;
  }
  std::printf("soak_link: %s\n", ok ? "all checks hold" : "A CHECK FAILED");
  return ok ? 0 : 1;
}
