#include "script/script.hpp"

#include <algorithm>
#include <numbers>

#include "config/trajectory_csv.hpp"
#include "controller/request_validation.hpp"
#include "helix/io/yaml_reader.hpp"

namespace helix::runtime {
namespace {

using config::YamlField;

constexpr double kDegToRad = std::numbers::pi / 180.0;

template <size_t K>
void read_array(const YamlField& f, std::array<double, K>& out, size_t count) {
  const std::vector<double> values = f.as_doubles(count);
  for (size_t i = 0; i < count; ++i) out[i] = values[i];
}

RequestKind read_kind(const YamlField& f) {
  const std::string k = f.as_string();
  RequestKind kind{};
  if (parse_request_kind(k, kind)) return kind;
  std::string known;
  for (size_t i = 0; i < kRequestKinds.size(); ++i) {
    known += i == 0 ? "" : i + 1 == kRequestKinds.size() ? " or " : ", ";
    known += kRequestKinds[i].name;
  }
  f.fail("unknown kind '" + k + "' (expected " + known + ")");
}

IkMethod read_method(const YamlField& f) {
  const std::string m = f.as_string();
  for (IkMethod method : {IkMethod::kNewton, IkMethod::kTranspose, IkMethod::kRedundancy, IkMethod::kDls,
                          IkMethod::kBest}) {
    if (m == to_string(method)) return method;
  }
  f.fail("unknown IK method '" + m + "' (expected newton, transpose, redundancy, dls or best)");
}

// execute_trajectory's `points`: every point the same fields (the CSV's columns).
std::shared_ptr<TrajectoryPayload> read_points(const YamlField& list) {
  auto out = std::make_shared<TrajectoryPayload>();
  if (list.size() > static_cast<size_t>(kMaxTrajectoryPoints)) list.fail("at most 256 points");
  out->point_count = static_cast<uint16_t>(list.size());
  for (size_t k = 0; k < list.size(); ++k) {
    const YamlField p = list.at(k);
    p.expect_only_keys({"q", "q_deg", "dq", "ddq", "time_from_start"});
    if (p.has("q") == p.has("q_deg")) p.fail("give q (rad) or q_deg");
    const YamlField q = p[p.has("q") ? "q" : "q_deg"];
    const size_t n = q.size();
    if (n == 0 || n > static_cast<size_t>(kMaxJoints)) q.fail("expected 1 to 8 joint values");
    if (k == 0) {
      out->joint_count = static_cast<uint8_t>(n);
      out->has_velocities = p.has("dq");
      out->has_accelerations = p.has("ddq");
      out->has_times = p.has("time_from_start");
    } else if (n != out->joint_count || p.has("dq") != out->has_velocities ||
               p.has("ddq") != out->has_accelerations || p.has("time_from_start") != out->has_times) {
      p.fail("every point needs the fields of the first (q, dq, ddq, time_from_start) with as many joints");
    }
    read_array(q, out->q[k], n);
    if (p.has("q_deg")) {
      for (size_t i = 0; i < n; ++i) out->q[k][i] *= kDegToRad;
    }
    if (out->has_velocities) read_array(p["dq"], out->dq[k], n);
    if (out->has_accelerations) read_array(p["ddq"], out->ddq[k], n);
    if (out->has_times) out->time_from_start_s[k] = p["time_from_start"].as_double();
  }
  return out;
}

std::string directory_of(const std::string& file) {
  const size_t slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

ScriptEntry read_entry(const YamlField& e, size_t index) {
  e.expect_only_keys({"tick", "id", "kind", "q_target", "q_target_deg", "speed_scale", "T_target", "ik_method",
                      "p_goal", "keep_axis", "walls", "file", "points", "blend_tolerance"});
  ScriptEntry entry;
  const YamlField tick = e["tick"];
  const int t = tick.as_int();
  if (t < 0) tick.fail("must not be negative");
  entry.tick = static_cast<uint64_t>(t);
  MotionRequest& r = entry.request;
  r.id = static_cast<uint32_t>(index + 1);
  if (e.has("id")) {
    const YamlField id = e["id"];
    const int v = id.as_int();
    if (v < 1) id.fail("must be a positive integer");
    r.id = static_cast<uint32_t>(v);
  }
  r.kind = read_kind(e["kind"]);
  if (e.has("q_target") && e.has("q_target_deg")) e["q_target_deg"].fail("give either q_target or q_target_deg");
  for (const char* key : {"q_target", "q_target_deg"}) {
    if (!e.has(key)) continue;
    const YamlField f = e[key];
    const size_t n = f.size();
    if (n == 0 || n > static_cast<size_t>(kMaxJoints)) f.fail("expected 1 to 8 joint values");
    read_array(f, r.q_target, n);
    if (std::string(key) == "q_target_deg") {
      for (size_t i = 0; i < n; ++i) r.q_target[i] *= kDegToRad;
    }
    r.joint_count = static_cast<uint8_t>(n);
  }
  if (uses(r.kind, kUsesJointTarget) && r.joint_count == 0) {
    throw InputError(e.file(), e.line(), e.path() + ".q_target",
                     std::string(to_string(r.kind)) + " needs q_target (or q_target_deg)");
  }
  if (e.has("speed_scale")) r.speed_scale = e["speed_scale"].as_double();
  if (e.has("T_target")) {
    const YamlField f = e["T_target"];
    if (f.size() == 16) {
      read_array(f, r.T_target, 16);
    } else if (f.size() == 4) {
      for (size_t row = 0; row < 4; ++row) {
        const std::vector<double> v = f.at(row).as_doubles(4);
        for (size_t c = 0; c < 4; ++c) r.T_target[4 * row + c] = v[c];
      }
    } else {
      f.fail("expected 4 rows of 4 numbers (or 16 numbers, row-major)");
    }
  } else if (uses(r.kind, kUsesPose)) {
    throw InputError(e.file(), e.line(), e.path() + ".T_target", std::string(to_string(r.kind)) + " needs T_target");
  }
  if (e.has("ik_method")) r.ik_method = read_method(e["ik_method"]);
  if (e.has("p_goal")) {
    read_array(e["p_goal"], r.p_goal, 3);
  } else if (uses(r.kind, kUsesPoint)) {
    throw InputError(e.file(), e.line(), e.path() + ".p_goal", std::string(to_string(r.kind)) + " needs p_goal");
  }
  if (e.has("keep_axis")) r.keep_axis = e["keep_axis"].as_bool();
  if (e.has("walls")) {
    const YamlField walls = e["walls"];
    if (walls.size() > static_cast<size_t>(kMaxWalls)) walls.fail("at most 8 walls");
    for (size_t w = 0; w < walls.size(); ++w) {
      const YamlField wall = walls.at(w);
      wall.expect_only_keys({"normal", "point"});
      read_array(wall["normal"], r.walls[w].normal, 3);
      read_array(wall["point"], r.walls[w].point, 3);
    }
    r.wall_count = static_cast<uint8_t>(walls.size());
  }
  if (e.has("file") && e.has("points")) e["points"].fail("give either file or points");
  std::shared_ptr<TrajectoryPayload> payload;
  if (e.has("file")) {
    std::string path = e["file"].as_string();
    if (!path.empty() && path[0] != '/') path = directory_of(e.file()) + path;
    payload = std::make_shared<TrajectoryPayload>();
    config::to_payload(config::read_trajectory_csv(path), *payload);
  } else if (e.has("points")) {
    payload = read_points(e["points"]);
  } else if (uses(r.kind, kUsesWaypoints)) {
    throw InputError(e.file(), e.line(), e.path() + ".points",
                     std::string(to_string(r.kind)) + " needs points or file");
  }
  if (e.has("blend_tolerance")) {
    const YamlField f = e["blend_tolerance"];
    if (!payload) f.fail("applies to execute_trajectory's points or file");
    payload->blend_tolerance_rad = f.as_double();  // the controller judges the value
  }
  entry.trajectory = std::move(payload);
  return entry;
}

}  // namespace

std::vector<ScriptEntry> load_script(const std::string& file) {
  const YamlField root = YamlField::load_file(file);
  root.expect_only_keys({"requests"});
  const YamlField list = root["requests"];
  std::vector<ScriptEntry> entries;
  for (size_t i = 0; i < list.size(); ++i) entries.push_back(read_entry(list.at(i), i));
  std::stable_sort(entries.begin(), entries.end(),
                   [](const ScriptEntry& a, const ScriptEntry& b) { return a.tick < b.tick; });
  return entries;
}

ScriptIo::ScriptIo(std::vector<ScriptEntry> entries, size_t reply_capacity) : entries_(std::move(entries)) {
  std::stable_sort(entries_.begin(), entries_.end(),
                   [](const ScriptEntry& a, const ScriptEntry& b) { return a.tick < b.tick; });
  // accepted + final reply per request, and room for the odd preemption reply.
  replies_.reserve(reply_capacity > 0 ? reply_capacity : 4 * entries_.size() + 16);
}

bool ScriptIo::poll_request(MotionRequest& request) {
  if (next_ >= entries_.size() || entries_[next_].tick > tick_) return false;
  const ScriptEntry& e = entries_[next_++];
  request = e.request;
  request.trajectory = e.trajectory.get();
  return true;
}

void ScriptIo::publish_reply(const MotionReply& reply) {
  if (replies_.size() == replies_.capacity()) return;  // the loop never waits for room
  replies_.push_back({tick_, reply});
}

void ScriptIo::publish_joint_state(const JointStateSample& state) { tick_ = state.sequence; }
void ScriptIo::publish_joint_command(const JointCommandSample& command) { last_command_ = command; }
void ScriptIo::publish_status(const ControllerStatus& status) { last_status_ = status; }

const RecordedReply* ScriptIo::final_reply(uint32_t id) const {
  const RecordedReply* last = nullptr;
  for (const RecordedReply& r : replies_) {
    if (r.reply.request_id == id) last = &r;
  }
  return last;
}

}  // namespace helix::runtime
