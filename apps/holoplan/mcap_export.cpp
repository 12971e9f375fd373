#include "mcap_export.hpp"

#include "base64.hpp"

#include "holoplan/kinematics/trajectory_io.hpp"
#include "holoplan/mcap/writer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace holoplan::cli {
namespace {

using nlohmann::json;
namespace kin = holoplan::kinematics;

// --- JSON Schemas (draft-07 style, as Foxglove publishes its own): only the fields written here.

json number(const char* description) { return {{"type", "number"}, {"description", description}}; }
json integer(const char* description) { return {{"type", "integer"}, {"minimum", 0}, {"description", description}}; }

json time_schema(const char* description) {
  return {{"type", "object"},
          {"title", "time"},
          {"description", description},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}
json vector3_schema(const char* description) {
  return {{"title", "foxglove.Vector3"},
          {"type", "object"},
          {"description", description},
          {"properties", {{"x", number("x, m")}, {"y", number("y, m")}, {"z", number("z, m")}}}};
}
json quaternion_schema() {
  return {{"title", "foxglove.Quaternion"},
          {"type", "object"},
          {"properties", {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}, {"w", number("w")}}}};
}
json pose_schema(const char* description) {
  return {{"title", "foxglove.Pose"},
          {"type", "object"},
          {"description", description},
          {"properties", {{"position", vector3_schema("position")}, {"orientation", quaternion_schema()}}}};
}
json object_schema(const char* title, const char* description, json properties) {
  return {{"title", title}, {"description", description}, {"type", "object"}, {"properties", std::move(properties)}};
}

json grid_schema() {
  const json field = object_schema(
      "foxglove.PackedElementField", "a field in each cell",
      {{"name", {{"type", "string"}}},
       {"offset", integer("byte offset in the cell")},
       {"type", {{"title", "foxglove.NumericType"}, {"type", "integer"}, {"description", "2: INT8"}}}});
  return object_schema(
      "foxglove.Grid", "the map: INT8 occupancy per cell, 0 free, 100 occupied, -1 unknown; row 0 at the pose",
      {{"timestamp", time_schema("time of the map")},
       {"frame_id", {{"type", "string"}}},
       {"pose", pose_schema("the grid's corner in the frame")},
       {"column_count", integer("cells per row")},
       {"cell_size",
        object_schema("foxglove.Vector2", "cell size, m", {{"x", number("m")}, {"y", number("m")}})},
       {"row_stride", integer("bytes between rows")},
       {"cell_stride", integer("bytes between cells")},
       {"fields", {{"type", "array"}, {"items", field}}},
       {"data", {{"type", "string"}, {"contentEncoding", "base64"}, {"description", "cells, row-major"}}}});
}
json pose_in_frame_schema() {
  return object_schema("foxglove.PoseInFrame", "a vehicle pose",
                       {{"timestamp", time_schema("time of the pose")},
                        {"frame_id", {{"type", "string"}}},
                        {"pose", pose_schema("the pose")}});
}
json poses_in_frame_schema() {
  return object_schema("foxglove.PosesInFrame", "the planned path's poses",
                       {{"timestamp", time_schema("time of the path")},
                        {"frame_id", {{"type", "string"}}},
                        {"poses", {{"type", "array"}, {"items", pose_schema("a pose")}}}});
}
json frame_transform_schema() {
  return object_schema("foxglove.FrameTransform", "map -> vehicle frame",
                       {{"timestamp", time_schema("time of the transform")},
                        {"parent_frame_id", {{"type", "string"}}},
                        {"child_frame_id", {{"type", "string"}}},
                        {"translation", vector3_schema("translation, m")},
                        {"rotation", quaternion_schema()}});
}
json scene_update_schema() {
  const json color = object_schema("foxglove.Color", "RGBA in [0, 1]",
                                   {{"r", number("red")}, {"g", number("green")}, {"b", number("blue")}, {"a", number("alpha")}});
  const json cube = object_schema("foxglove.CubePrimitive", "the footprint box",
                                  {{"pose", pose_schema("centre and heading")}, {"size", vector3_schema("size, m")}, {"color", color}});
  const json any_array = {{"type", "array"}, {"items", {{"type", "object"}}}};
  const json entity = object_schema(
      "foxglove.SceneEntity", "the vehicle's footprint",
      {{"timestamp", time_schema("time of the footprint")},
       {"frame_id", {{"type", "string"}}},
       {"id", {{"type", "string"}}},
       {"lifetime", {{"type", "object"}, {"title", "duration"},
                     {"properties", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}}}}}}},
       {"frame_locked", {{"type", "boolean"}}},
       {"metadata", any_array}, {"arrows", any_array}, {"cubes", {{"type", "array"}, {"items", cube}}},
       {"spheres", any_array}, {"cylinders", any_array}, {"lines", any_array}, {"triangles", any_array},
       {"texts", any_array}, {"models", any_array}});
  return object_schema("foxglove.SceneUpdate", "the vehicle's footprint over time",
                       {{"deletions", any_array}, {"entities", {{"type", "array"}, {"items", entity}}}});
}
json xyt_schema(const char* title, const char* description) {
  return object_schema(title, description, {{"x", number("m")}, {"y", number("m")}, {"theta", number("rad, unwrapped")}});
}
json motors_schema() {
  return object_schema("holoplan.MotorRates", "the four motors' shaft rates, rad/s",
                       {{"rod_front", number("rad/s")}, {"rod_rear", number("rad/s")},
                        {"sprocket_front", number("rad/s")}, {"sprocket_rear", number("rad/s")}});
}
json trajectory_sample_schema() {
  return object_schema(
      "holoplan.TrajectorySample", "one sample of the timed trajectory: the trajectory CSV's columns and the motor rates",
      {{"t", number("s")}, {"x", number("m")}, {"y", number("m")}, {"theta", number("rad")},
       {"xdot", number("m/s")}, {"ydot", number("m/s")}, {"thetadot", number("rad/s")},
       {"phi_dot", number("rod rate, rad/s")}, {"psi_f_dot", number("front sprocket rate, rad/s")},
       {"psi_r_dot", number("rear sprocket rate, rad/s")}, {"motors", motors_schema()}});
}
json executed_sample_schema() {
  return object_schema(
      "holoplan.ExecutedSample", "one control cycle of the executed run (the executed log CSV's row)",
      {{"t", number("s since the start")},
       {"estimate", xyt_schema("holoplan.Pose2", "the executor's pose estimate")},
       {"reference", xyt_schema("holoplan.Pose2", "the trajectory's pose this cycle")},
       {"truth", xyt_schema("holoplan.Pose2", "the simulator's ground truth, when it sends it")},
       {"velocity", object_schema("holoplan.WorldTwist", "measured twist, world frame",
                                  {{"x_dot", number("m/s")}, {"y_dot", number("m/s")}, {"theta_dot", number("rad/s")}})},
       {"actuators", object_schema("holoplan.ActuatorRates", "measured actuator rates",
                                   {{"phi_dot", number("rad/s")}, {"psi_f_dot", number("rad/s")}, {"psi_r_dot", number("rad/s")}})},
       {"command", motors_schema()},
       {"speed_scale", number("the controller's speed scale, 1 = as planned")},
       {"vehicle_status", integer("status bits the vehicle reported")}});
}

// --- Messages.

json stamp(std::uint64_t ns) { return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}}; }
json quaternion(double theta) {
  return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(0.5 * theta)}, {"w", std::cos(0.5 * theta)}};
}
json pose(double x, double y, double theta) {
  return {{"position", {{"x", x}, {"y", y}, {"z", 0.0}}}, {"orientation", quaternion(theta)}};
}
json xyt(const kin::Pose& p) { return {{"x", p.x}, {"y", p.y}, {"theta", p.theta}}; }
json motors(const kin::MotorRates& m) {
  json j;
  for (int i = 0; i < kin::kMotorCount; ++i) j[kin::to_string(static_cast<kin::Motor>(i))] = m.rate[i];
  return j;
}

json grid_message(const maps::OccupancyGrid& g, std::uint64_t ns) {
  std::string cells(g.cells.size(), '\0');
  for (std::size_t i = 0; i < g.cells.size(); ++i) {
    const maps::CellState s = g.cells[i];
    cells[i] = static_cast<char>(s == maps::CellState::Free ? 0 : s == maps::CellState::Occupied ? 100 : -1);
  }
  return {{"timestamp", stamp(ns)},
          {"frame_id", kMcapMapFrame},
          {"pose", pose(g.origin.x, g.origin.y, g.origin.theta)},
          {"column_count", g.width},
          {"cell_size", {{"x", g.resolution}, {"y", g.resolution}}},
          {"row_stride", g.width},
          {"cell_stride", 1},
          {"fields", json::array({{{"name", "occupancy"}, {"offset", 0}, {"type", 2}}})},
          {"data", base64(cells)}};
}

json footprint_message(const kin::Vehicle& v, const kin::Pose& p, std::uint64_t ns, const char* id, const json& color) {
  const json entity = {{"timestamp", stamp(ns)},
                       {"frame_id", kMcapMapFrame},
                       {"id", id},
                       {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                       {"frame_locked", false},
                       {"metadata", json::array()},
                       {"arrows", json::array()},
                       {"cubes", json::array({{{"pose", pose(p.x, p.y, p.theta)},
                                               {"size", {{"x", v.geometry.footprint_length},
                                                         {"y", v.geometry.footprint_width},
                                                         {"z", 0.05}}},
                                               {"color", color}}})},
                       {"spheres", json::array()},
                       {"cylinders", json::array()},
                       {"lines", json::array()},
                       {"triangles", json::array()},
                       {"texts", json::array()},
                       {"models", json::array()}};
  return {{"deletions", json::array()}, {"entities", json::array({entity})}};
}

json transform_message(const kin::Pose& p, std::uint64_t ns, const char* child) {
  return {{"timestamp", stamp(ns)},
          {"parent_frame_id", kMcapMapFrame},
          {"child_frame_id", child},
          {"translation", {{"x", p.x}, {"y", p.y}, {"z", 0.0}}},
          {"rotation", quaternion(p.theta)}};
}

json pose_message(const kin::Pose& p, std::uint64_t ns) {
  return {{"timestamp", stamp(ns)}, {"frame_id", kMcapMapFrame}, {"pose", pose(p.x, p.y, p.theta)}};
}

json executed_state(const executor::ExecutedSample& s) {
  json state = {{"t", s.t},
                {"estimate", xyt(s.estimate)},
                {"reference", xyt(s.reference)},
                {"velocity", {{"x_dot", s.velocity.x_dot}, {"y_dot", s.velocity.y_dot}, {"theta_dot", s.velocity.theta_dot}}},
                {"actuators",
                 {{"phi_dot", s.actuators.phi_dot}, {"psi_f_dot", s.actuators.psi_f_dot}, {"psi_r_dot", s.actuators.psi_r_dot}}},
                {"command", motors(s.command)},
                {"speed_scale", s.speed_scale},
                {"vehicle_status", s.vehicle_status}};
  if (s.has_truth) state["truth"] = xyt(s.truth);
  return state;
}

/// Says when a footprint is due: at the first time and at every kMcapFootprintPeriod after it (a
/// sample within a microsecond of a period counts as on it, so rounded sample times do not skip one).
class FootprintClock {
 public:
  bool due(double t) {
    if (!started_) {
      started_ = true;
      first_ = t;
      return true;
    }
    const auto k = static_cast<long long>(std::floor((t - first_) / kMcapFootprintPeriod + 1e-5));
    if (k <= last_) return false;
    last_ = k;
    return true;
  }

 private:
  bool started_ = false;
  double first_ = 0;
  long long last_ = 0;
};

/// Each schema, built once.
template <json (*Build)()>
const json& cached() {
  static const json schema = Build();
  return schema;
}

/// Channels are created on first use, so that a file holds only the topics it has messages on.
class Channels {
 public:
  explicit Channels(mcap::Writer& w) : w_(w) {}
  /// The channel on `topic`, whose messages follow `schema` (named by its title).
  std::uint16_t get(const std::string& topic, const json& (*schema)()) {
    if (const auto it = channels_.find(topic); it != channels_.end()) return it->second;
    const std::string name = schema().at("title").get<std::string>();
    auto s = schemas_.find(name);
    if (s == schemas_.end()) s = schemas_.emplace(name, w_.add_schema(name, "jsonschema", schema().dump())).first;
    return channels_[topic] = w_.add_channel(s->second, topic, "json");
  }

 private:
  mcap::Writer& w_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
};

/// One file being built: each add_* writes one part of a McapScene on its channels.
struct Export {
  explicit Export(double origin_s) : origin(origin_s) {}

  /// ns since `origin`; times before it (none, by the choice of origin) are clamped to 0.
  std::uint64_t ns(double t) const {
    const double v = std::round((t - origin) * 1e9);
    return v <= 0.0 ? std::uint64_t{0} : static_cast<std::uint64_t>(v);
  }

  void add_grid(const maps::OccupancyGrid& grid) {
    writer.add_message(channels.get("/map", cached<grid_schema>), 0, grid_message(grid, 0).dump());
  }

  void add_path(const kin::Path& path) {
    json poses = json::array();
    for (const kin::Pose& p : path) poses.push_back(pose(p.x, p.y, p.theta));
    const json m = {{"timestamp", stamp(0)}, {"frame_id", kMcapMapFrame}, {"poses", poses}};
    writer.add_message(channels.get("/path", cached<poses_in_frame_schema>), 0, m.dump());
  }

  void add_trajectory(const kin::TimedTrajectory& trajectory, const kin::Vehicle* vehicle) {
    const json color = {{"r", 0.15}, {"g", 0.45}, {"b", 0.9}, {"a", 0.5}};
    FootprintClock footprints;
    for (const kin::TrajectorySample& s : trajectory.samples) {
      const std::uint64_t t = ns(s.t);
      writer.add_message(channels.get("/trajectory/pose", cached<pose_in_frame_schema>), t, pose_message(s.pose, t).dump());
      const json state = {{"t", s.t}, {"x", s.pose.x}, {"y", s.pose.y}, {"theta", s.pose.theta},
                          {"xdot", s.velocity.x_dot}, {"ydot", s.velocity.y_dot}, {"thetadot", s.velocity.theta_dot},
                          {"phi_dot", s.actuators.phi_dot}, {"psi_f_dot", s.actuators.psi_f_dot},
                          {"psi_r_dot", s.actuators.psi_r_dot}, {"motors", motors(kin::motor_rates(s.actuators))}};
      writer.add_message(channels.get("/trajectory/state", cached<trajectory_sample_schema>), t, state.dump());
      writer.add_message(channels.get("/tf", cached<frame_transform_schema>), t,
                         transform_message(s.pose, t, kMcapPlannedFrame).dump());
      if (vehicle && footprints.due(s.t))
        writer.add_message(channels.get("/footprint/planned", cached<scene_update_schema>), t,
                           footprint_message(*vehicle, s.pose, t, "planned", color).dump());
    }
  }

  /// `start`: the trajectory time of the log's t = 0, s.
  void add_executed(const executor::ExecutionResult& run, double start, const kin::Vehicle* vehicle) {
    const json color = {{"r", 0.9}, {"g", 0.4}, {"b", 0.1}, {"a", 0.5}};
    FootprintClock footprints;
    for (const executor::ExecutedSample& s : run.log) {
      const std::uint64_t t = ns(start + s.t);
      writer.add_message(channels.get("/executed/pose", cached<pose_in_frame_schema>), t, pose_message(s.estimate, t).dump());
      writer.add_message(channels.get("/executed/state", cached<executed_sample_schema>), t, executed_state(s).dump());
      writer.add_message(channels.get("/tf", cached<frame_transform_schema>), t,
                         transform_message(s.estimate, t, kMcapExecutedFrame).dump());
      if (vehicle && footprints.due(s.t))
        writer.add_message(channels.get("/footprint/executed", cached<scene_update_schema>), t,
                           footprint_message(*vehicle, s.estimate, t, "executed", color).dump());
    }
  }

  double origin;  ///< s
  mcap::Writer writer;
  Channels channels{writer};
};

}  // namespace

std::string mcap_bytes(const McapScene& scene, McapWriteReport* report) {
  const auto started = std::chrono::steady_clock::now();
  // The executed log's times count from the trajectory's first sample (as the executor follows it).
  const bool timed = scene.trajectory && !scene.trajectory->samples.empty();
  const double executed_start = timed ? scene.trajectory->samples.front().t : 0.0;
  double origin = 0.0;
  if (timed) origin = std::min(origin, executed_start);
  if (scene.executed && !scene.executed->log.empty()) origin = std::min(origin, executed_start + scene.executed->log.front().t);
  Export out(origin);
  if (scene.grid) out.add_grid(*scene.grid);
  if (scene.path) out.add_path(*scene.path);
  if (scene.trajectory) out.add_trajectory(*scene.trajectory, scene.vehicle);
  if (scene.executed) out.add_executed(*scene.executed, executed_start, scene.vehicle);
  const std::uint64_t messages = out.writer.message_count();
  std::string bytes = out.writer.finish();
  if (report) {
    report->bytes = bytes.size();
    report->messages = messages;
    report->build_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  return bytes;
}

McapWriteReport write_mcap(const std::string& file, const McapScene& scene) {
  McapWriteReport report;
  const std::string bytes = mcap_bytes(scene, &report);
  kin::write_file_atomically(file, bytes);
  return report;
}

bool is_mcap_output(const std::string& format, const std::string& file) {
  if (!format.empty()) return format == "mcap";
  return file.size() >= 5 && file.compare(file.size() - 5, 5, ".mcap") == 0;
}

}  // namespace holoplan::cli
