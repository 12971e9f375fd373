// The executor's per-cycle compute: dead reckoning from one telemetry, the reference lookups and the
// control law (goal <= 100 us), plus encoding and decoding one packet.
#include "holoplan/executor/controller.hpp"
#include "holoplan/executor/maneuvers.hpp"
#include "holoplan/executor/protocol.hpp"
#include "holoplan/kinematics/vehicle.hpp"

#include <benchmark/benchmark.h>

namespace ex = holoplan::executor;
namespace kin = holoplan::kinematics;

namespace {
kin::Vehicle prototype() {
  return kin::load_vehicle_file(std::string(HOLOPLAN_SOURCE_DIR) + "/vehicles/west-asada-prototype.yaml");
}
}  // namespace

static void BM_ControlCycle(benchmark::State& state) {
  const kin::Vehicle v = prototype();
  const ex::Maneuver m = ex::fig10_maneuver(v, ex::ManeuverParams{});
  ex::TrackingController c(v, ex::ControllerParams{});
  c.reset(m.trajectory.samples.front().pose);
  ex::TelemetryPayload t;
  ex::PacketBuffer buf;
  ex::Message msg;
  double time = 0;
  const double duration = m.trajectory.duration();
  std::int64_t tick = 0;
  for (auto _ : state) {
    // One cycle as the executor runs it: decode telemetry, dead-reckon, look up, control, encode.
    ++tick;
    t.sim_time_ns = static_cast<std::uint64_t>(tick) * 10'000'000;
    for (int i = 0; i < 4; ++i) t.encoder_counts[i] = tick * (i + 1);
    msg.telemetry = t;
    msg.header.type = ex::MessageType::Telemetry;
    const std::size_t n = ex::encode(msg, buf);
    ex::Message in;
    ex::decode(buf.data(), n, in);
    c.on_telemetry(in.telemetry);
    const kin::TrajectorySample ref = m.trajectory.at(time);
    const kin::TrajectorySample ahead = m.trajectory.at(time + 0.015);
    const ex::ControlOutput out = c.compute(ref, ahead, 0.001);
    for (int i = 0; i < 4; ++i) msg.command.motor_velocity[i] = out.motor.rate[i];
    msg.header.type = ex::MessageType::Command;
    benchmark::DoNotOptimize(ex::encode(msg, buf));
    time += 0.01;
    if (time > duration) time = 0;
  }
}
BENCHMARK(BM_ControlCycle);

static void BM_EncodeDecodeTelemetry(benchmark::State& state) {
  ex::Message msg;
  msg.header.type = ex::MessageType::Telemetry;
  ex::PacketBuffer buf;
  ex::StreamFilter filter;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    msg.header.sequence = ++seq;
    const std::size_t n = ex::encode(msg, buf);
    ex::Message out;
    benchmark::DoNotOptimize(filter.accept(buf.data(), n, out));
  }
}
BENCHMARK(BM_EncodeDecodeTelemetry);

BENCHMARK_MAIN();
