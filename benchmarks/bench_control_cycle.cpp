// The executor's per-cycle compute: dead reckoning from one telemetry, the reference lookups and the
// control law (goal <= 100 us), plus encoding and decoding one packet, without and with the link's
// authentication tag (the difference is the authentication's cost per packet).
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

// Arg 0: the insecure link; arg 1: authenticated (tags made and checked).
static void BM_ControlCycle(benchmark::State& state) {
  const ex::LinkAuth auth = state.range(0) ? ex::LinkAuth{ex::LinkKey::generate(), 7} : ex::LinkAuth{};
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
    const std::size_t n = ex::encode(msg, buf, auth.peer());  // as the vehicle sent it
    ex::Message in;
    ex::decode(buf.data(), n, in, auth);
    c.on_telemetry(in.telemetry);
    const kin::TrajectorySample ref = m.trajectory.at(time);
    const kin::TrajectorySample ahead = m.trajectory.at(time + 0.015);
    const ex::ControlOutput out = c.compute(ref, ahead, 0.001);
    for (int i = 0; i < 4; ++i) msg.command.motor_velocity[i] = out.motor.rate[i];
    msg.header.type = ex::MessageType::Command;
    benchmark::DoNotOptimize(ex::encode(msg, buf, auth));
    time += 0.01;
    if (time > duration) time = 0;
  }
}
BENCHMARK(BM_ControlCycle)->Arg(0)->Arg(1);

// One telemetry packet (the largest) encoded and decoded; arg 0 insecure, arg 1 authenticated.
static void BM_EncodeDecodeTelemetry(benchmark::State& state) {
  const ex::LinkAuth auth = state.range(0) ? ex::LinkAuth{ex::LinkKey::generate(), 7} : ex::LinkAuth{};
  ex::Message msg;
  msg.header.type = ex::MessageType::Telemetry;
  msg.header.session = 1;
  ex::PacketBuffer buf;
  ex::StreamFilter filter;
  std::uint32_t seq = 0;
  for (auto _ : state) {
    msg.header.sequence = ++seq;
    const std::size_t n = ex::encode(msg, buf, auth.peer());
    ex::Message out;
    benchmark::DoNotOptimize(ex::decode(buf.data(), n, out, auth));
    benchmark::DoNotOptimize(filter.check(out));
  }
}
BENCHMARK(BM_EncodeDecodeTelemetry)->Arg(0)->Arg(1);

// A forged packet's cost to the receiver: a Command with a valid CRC and a wrong tag, rejected.
static void BM_RejectForgedCommand(benchmark::State& state) {
  const ex::LinkAuth auth{ex::LinkKey::generate(), 7};
  ex::Message msg;
  msg.header = {ex::MessageType::Command, 1, 1, 0};
  ex::PacketBuffer buf;
  const std::size_t n = ex::encode(msg, buf, ex::LinkAuth{ex::LinkKey::generate(), 7});
  for (auto _ : state) {
    ex::Message out;
    benchmark::DoNotOptimize(ex::decode(buf.data(), n, out, auth));
  }
}
BENCHMARK(BM_RejectForgedCommand);

BENCHMARK_MAIN();
