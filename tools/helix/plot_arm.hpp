// `helix plot`'s pieces: the JSON writer, the drawing script's runner, and the work on a
// fixed-size arm (plot_robot, plot_ellipsoid, plot_reach, plot_traj), instantiated once per joint count
// (see with_arm_model in cli_common.hpp).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "config/data_files.hpp"
#include "helix/kinematics/forward_kinematics.hpp"
#include "helix/kinematics/jacobian.hpp"
#include "helix/kinematics/joint_frames.hpp"
#include "helix/kinematics/manipulability.hpp"
#include "reach_cases.hpp"
#include "trace_csv.hpp"
#include "traj_csv.hpp"

extern char** environ;

namespace helix::cli::plot {

// Off-axis distance above which a drawn joint origin is not on its drawn screw axis: the loader
// already checks the home origins to 1e-6, so this only catches a bug in the propagation.
inline constexpr double kOnAxisTolerance = 1e-9;

// The Python and the drawing script a plot runs by default (plot_command.cpp: the one unit
// built with their paths, so the per-count units compile the same in any clone).
std::string default_plot_python();
std::string default_plot_script();

struct RenderOptions {
  ModelOptions model;
  std::string out = "helix_plot";  // writes out.json, out.png, out.svg
  std::string python = default_plot_python();
  std::string script = default_plot_script();
  std::string title;
  bool data_only = false;
};

inline void add_render_options(CLI::App& sub, RenderOptions& o) {
  add_model_options(sub, o.model);
  sub.add_option("--out", o.out, "output prefix: writes PREFIX.json (data), PREFIX.png and PREFIX.svg")
      ->capture_default_str();
  sub.add_option("--python", o.python,
                 "Python with matplotlib (Debian's /usr/bin/python3; a pyenv python3 may lack it)")
      ->capture_default_str();
  sub.add_option("--script", o.script, "the drawing script")->capture_default_str();
  sub.add_option("--title", o.title, "figure title (default: names the case)");
  sub.add_flag("--data-only", o.data_only, "write PREFIX.json only, do not draw");
}

// ---- a tiny JSON writer: numbers at full precision, inf/nan as null -------------------------

inline std::string num(double v) { return std::isfinite(v) ? format_number(v) : "null"; }

template <typename Derived>
std::string vec(const Eigen::MatrixBase<Derived>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v(i));
  return out + "]";
}

// Rows of a matrix, as a list of lists.
template <typename Derived>
std::string mat(const Eigen::MatrixBase<Derived>& M) {
  std::string out = "[";
  for (Eigen::Index r = 0; r < M.rows(); ++r) out += (r ? ", " : "") + vec(M.row(r).transpose());
  return out + "]";
}

inline std::string str(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

inline std::string deg_list(const double* q_rad, int n) {
  std::string out = "[";
  char buffer[32];
  for (int i = 0; i < n; ++i) {
    const double d = q_rad[i] * 180.0 / std::numbers::pi;
    std::snprintf(buffer, sizeof buffer, "%s%.4g", i ? ", " : "", std::abs(d) < 5e-5 ? 0.0 : d);
    out += buffer;
  }
  return out + "]";
}

// ---- running the drawing script ---------------------------------------------------------------

inline void write_file(const std::string& path, const std::string& text) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path, 0, "--out", "cannot write the data file");
}

inline void render(const RenderOptions& o, const std::string& kind, const std::string& json) {
  const std::string data = o.out + ".json";
  write_file(data, json);
  if (o.data_only) {
    std::printf("wrote %s\n", data.c_str());
    return;
  }
  std::vector<std::string> args = {o.python, o.script, kind, data, o.out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, o.python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    throw InputError("<command line>", 0, "--python", "cannot run " + o.python);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("the drawing script failed: " + o.python + " " + o.script + " " + kind + " " +
                             data + " " + o.out);
  }
  std::printf("wrote %s.png and %s.svg (data: %s)\n", o.out.c_str(), o.out.c_str(), data.c_str());
}

// ---- the arm at one configuration ---------------------------------------------------------------

template <int N>
JointPoints<N> joint_origins_home(const RobotDescription& robot) {
  JointPoints<N> origins;
  for (int i = 0; i < N; ++i) {
    const auto& o = robot.joints[static_cast<size_t>(i)].origin_home;
    if (!o) {
      throw InputError(robot.source, 0, "joints[" + std::to_string(i) + "].origin",
                       "drawing the arm needs a joint origin for every joint (a point on the axis at home)");
    }
    origins.col(i) = *o;
  }
  return origins;
}

template <int N>
JointVector<N> to_joint_vector(const std::vector<double>& values) {
  JointVector<N> q;
  for (int i = 0; i < N; ++i) q(i) = values[static_cast<size_t>(i)];
  return q;
}

// The arm at q as JSON, every point and direction in the frame T_view_s maps the space frame
// into (identity: space frame; T_bs: tool frame). Joint i carries its screw axis at q from
// `screws` (J_s or J_b columns, already in the view frame).
template <int N>
std::string arm_json(const RobotDescription& robot, const ArmModel<N>& model, const JointVector<N>& q,
                     const Mat4& T_view_s, const Jacobian<N>* screws, double* max_off_axis) {
  std::array<Mat4, N> T_s_joint;
  joint_frames_space(model, q, joint_origins_home<N>(robot), T_s_joint);
  const Mat4 T_sb = fk(model, q);
  std::string out = "{\"joints\": [";
  for (int i = 0; i < N; ++i) {
    const Mat4 T = compose(T_view_s, T_s_joint[static_cast<size_t>(i)]);
    const Vec3 origin = T.topRightCorner<3, 1>();
    out += i ? ", " : "";
    out += "{\"name\": " + str(robot.joints[static_cast<size_t>(i)].name) + ", \"origin\": " + vec(origin) +
           ", \"R\": " + mat(T.topLeftCorner<3, 3>());
    if (screws != nullptr) {
      const Vec3 w = screws->col(i).template head<3>();
      const Vec3 v = screws->col(i).template tail<3>();
      // The drawn origin must lie on the drawn axis: v = -w x origin (revolute joints).
      if (w.norm() > 0.5) *max_off_axis = std::max(*max_off_axis, (v + w.cross(origin)).norm());
      out += ", \"omega\": " + vec(w) + ", \"v\": " + vec(v);
    }
    out += "}";
  }
  const Mat4 T_view_b = compose(T_view_s, T_sb);
  out += "], \"base\": {\"origin\": " + vec(Vec3(T_view_s.topRightCorner<3, 1>())) +
         ", \"R\": " + mat(T_view_s.topLeftCorner<3, 3>()) + "}";
  out += ", \"tool\": {\"name\": " + str(model.tool_name) + ", \"origin\": " +
         vec(Vec3(T_view_b.topRightCorner<3, 1>())) + ", \"R\": " + mat(T_view_b.topLeftCorner<3, 3>()) + "}";
  return out + "}";
}

// ---- helix plot robot -------------------------------------------------------------------------

struct RobotOptions {
  RenderOptions render;
  std::string form = "space";
  bool degrees = false;
  std::vector<double> q;
};

template <int N>
void plot_robot(const RobotOptions& o, const RobotDescription& robot, const ArmModel<N>& model) {
  const JointVector<N> q = to_joint_vector<N>(joint_values(o.q, N, o.degrees, "q"));
  const bool body = o.form == "body";
  const Mat4 T_sb = fk(model, q);
  // Body form: the same arm, but every coordinate in the tool frame {b} at q, and the screw
  // axes are the body Jacobian's columns B_i(q) (J_s = Ad(T_sb) J_b).
  const Mat4 T_view_s = body ? inverse_transform(T_sb) : Mat4(Mat4::Identity());
  const Jacobian<N> screws = body ? jacobian_body(model, q) : jacobian_space(model, q);
  double off_axis = 0.0;
  const std::string arm = arm_json(robot, model, q, T_view_s, &screws, &off_axis);
  if (off_axis > kOnAxisTolerance) {
    throw std::runtime_error("joint origin off its screw axis by " + format_number(off_axis) + " m");
  }
  const std::string title =
      !o.render.title.empty()
          ? o.render.title
          : robot.name + " at q = " + deg_list(q.data(), N) + " deg: " +
                (body ? "body form, in the tool frame {b}" : "space form, in the space frame {s}");
  std::string json = "{\"kind\": \"robot\", \"title\": " + str(title) + ", \"form\": " + str(o.form) +
                     ", \"frame\": " + str(body ? "b" : "s") + ", \"q_rad\": " + vec(q) +
                     ", \"max_off_axis_m\": " + num(off_axis) + ", \"arm\": " + arm + "}\n";
  render(o.render, "robot", json);
}

// ---- helix plot ellipsoid ---------------------------------------------------------------------

template <int Rows>
std::string ellipsoid_json(const char* name, const char* unit, const Ellipsoid<Rows>& e) {
  return "{\"name\": " + str(name) + ", \"unit\": " + str(unit) + ", \"lengths\": " + vec(e.semi_axis_lengths) +
         ", \"axes\": " + mat(e.axes) + ", \"isotropy\": " + num(e.isotropy) +
         ", \"condition_number\": " + num(e.condition_number) + ", \"volume\": " + num(e.volume) +
         ", \"singular\": " + (e.singular ? "true" : "false") + "}";
}

template <int N>
void plot_ellipsoid(const RobotOptions& o, const RobotDescription& robot, const ArmModel<N>& model) {
  const JointVector<N> q = to_joint_vector<N>(joint_values(o.q, N, o.degrees, "q"));
  const bool body = o.form == "body";
  const Manipulability m = manipulability(body ? jacobian_body(model, q) : jacobian_space(model, q));
  const std::string title = !o.render.title.empty()
                                ? o.render.title
                                : "Manipulability ellipsoids of " + robot.name + " at q = " +
                                      deg_list(q.data(), N) + " deg (" + o.form + " Jacobian)";
  std::string json = "{\"kind\": \"ellipsoid\", \"title\": " + str(title) + ", \"form\": " + str(o.form) +
                     ", \"frame\": " + str(body ? "b" : "s") + ", \"q_rad\": " + vec(q) +
                     ", \"full\": " + ellipsoid_json("full", "", m.full) + ", \"panels\": [" +
                     ellipsoid_json("angular", "rad/s", m.angular) + ", " +
                     ellipsoid_json("linear", "m/s", m.linear) + "]}\n";
  render(o.render, "ellipsoid", json);
}

// ---- helix plot reach -------------------------------------------------------------------------

struct SceneOptions {
  std::string reach_case;  // forward, side, backward: the seed's goal (and wall with --seed-wall)
  bool seed_wall = false;
  std::vector<double> goal;
  std::vector<std::vector<double>> walls;  // each: nx ny nz px py pz, as `helix reach --wall`
};

inline void add_scene_options(CLI::App& sub, SceneOptions& s) {
  sub.add_option("--case", s.reach_case, "seed reach case: its goal (and its wall with --seed-wall)")
      ->check(CLI::IsMember({"forward", "side", "backward"}));
  sub.add_flag("--seed-wall", s.seed_wall, "draw the seed's virtual wall of --case");
  sub.add_option("--goal", s.goal, "goal point x y z (m)")->expected(3);
  sub.add_option("--wall", s.walls,
                 "virtual wall nx ny nz px py pz: allowed side n . (p - p_wall) >= 0 (repeatable, as helix reach)")
      ->expected(6);
}

struct Scene {
  std::optional<Vec3> goal;
  std::vector<Wall> walls;
};

inline Scene make_scene(const SceneOptions& s) {
  Scene scene;
  if (!s.reach_case.empty()) {
    const ReachCase c = reach_case(s.reach_case);
    scene.goal = c.p_goal;
    if (s.seed_wall) scene.walls.push_back(c.wall);
  } else if (s.seed_wall) {
    throw InputError("<command line>", 0, "--seed-wall", "needs --case");
  }
  if (!s.goal.empty()) scene.goal = Vec3(s.goal[0], s.goal[1], s.goal[2]);
  for (const auto& w : s.walls) {
    if (w.size() != 6) throw InputError("<command line>", 0, "--wall", "expected nx ny nz px py pz");
    const Vec3 n(w[0], w[1], w[2]);
    if (!(n.norm() > 1e-12)) throw InputError("<command line>", 0, "--wall", "normal must not be zero");
    scene.walls.push_back({n.normalized(), n.normalized().dot(Vec3(w[3], w[4], w[5]))});
  }
  return scene;
}

inline std::string scene_json(const Scene& scene) {
  std::string out = "\"goal\": " + (scene.goal ? vec(*scene.goal) : std::string("null")) + ", \"walls\": [";
  for (size_t i = 0; i < scene.walls.size(); ++i) {
    out += (i ? ", " : "") + std::string("{\"normal\": ") + vec(scene.walls[i].normal) +
           ", \"offset\": " + num(scene.walls[i].offset) + "}";
  }
  return out + "]";
}

// The arm at every iteration of a trace, recomputed from its joint values; the trace's own tip
// column is compared with fk as a check that trace and model belong together.
template <int N>
std::string iterations_json(const RobotDescription& robot, const ArmModel<N>& model, const Trace& trace,
                            double* max_tip_mismatch) {
  std::string out = "[";
  for (size_t k = 0; k < trace.rows.size(); ++k) {
    const TraceRow& row = trace.rows[k];
    const JointVector<N> q = to_joint_vector<N>(row.q);
    const Mat4 T_sb = fk(model, q);
    *max_tip_mismatch = std::max(*max_tip_mismatch, (Vec3(T_sb.topRightCorner<3, 1>()) - row.tip).norm());
    out += k ? ",\n  " : "\n  ";
    out += "{\"iteration\": " + std::to_string(row.iteration) + ", \"distance_to_goal\": " +
           num(row.distance_to_goal) + ", \"axis\": " + vec(Vec3(T_sb.col(2).head<3>())) +
           ", \"arm\": " + arm_json<N>(robot, model, q, Mat4::Identity(), nullptr, nullptr) + "}";
  }
  return out + "]";
}

struct ReachOptions {
  RenderOptions render;
  SceneOptions scene;
  std::string trace;
  int max_drawn = 6;
};

template <int N>
void plot_reach(const ReachOptions& o, const RobotDescription& robot, const Trace& trace, const ArmModel<N>& model) {
  if (trace.joint_count != N) {
    throw InputError(o.trace, 1, "q", "the trace has " + std::to_string(trace.joint_count) +
                                          " joints, the model " + std::to_string(N));
  }
  const Scene scene = make_scene(o.scene);
  double mismatch = 0.0;
  const std::string iterations = iterations_json<N>(robot, model, trace, &mismatch);
  if (mismatch > 1e-6) {
    std::fprintf(stderr, "helix plot reach: warning: the trace's tip differs from fk (tool %s) by %.3g m\n",
                 model.tool_name.c_str(), mismatch);
  }
  std::string title = o.render.title;
  if (title.empty()) {
    title = (o.scene.reach_case.empty() ? std::string("Reach") : reach_case(o.scene.reach_case).title) +
            (scene.walls.empty() ? "" : " with wall") + ": " + std::to_string(trace.rows.size() - 1) +
            " iterations (" + std::filesystem::path(o.trace).filename().string() + ")";
  }
  std::string json = "{\"kind\": \"reach\", \"title\": " + str(title) + ", " + scene_json(scene) +
                     ", \"max_drawn\": " + std::to_string(o.max_drawn) + ", \"tip_mismatch_m\": " +
                     num(mismatch) + ", \"iterations\": " + iterations + "}\n";
  render(o.render, "reach", json);
}

// ---- helix plot traj -----------------------------------------------------------------------

struct TrajPlotOptions {
  RenderOptions render;
  std::string csv;
};

struct PathPlotOptions {
  RenderOptions render;
  std::string log;
};

// The tool path of a helixd log (FK of the measured and of the commanded q at every tick) and
// the measured tool's distance from the commanded path: from the nearest of the commanded
// path's segments within half a second of the tick (the arm lags its command, so the same
// tick's commanded point would count the lag as a deviation).
template <int N>
void plot_path(const PathPlotOptions& o, const RobotDescription& robot, const std::vector<LogRow>& rows, int joints,
               const ArmModel<N>& model) {
  if (joints != N) {
    throw InputError(o.log, 1, "q", "the log has " + std::to_string(joints) + " joints, the model " + std::to_string(N));
  }
  std::vector<Vec3> cmd(rows.size()), meas(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    cmd[k] = fk(model, JointVector<N>(Eigen::Map<const JointVector<N>>(rows[k].qcmd.data()))).template topRightCorner<3, 1>();
    meas[k] = fk(model, JointVector<N>(Eigen::Map<const JointVector<N>>(rows[k].q.data()))).template topRightCorner<3, 1>();
  }
  const double dt = rows[1].t - rows[0].t;
  const size_t window = static_cast<size_t>(std::max(1.0, 0.5 / std::max(dt, 1e-6)));
  std::vector<double> deviation(rows.size());
  double worst = 0.0;
  for (size_t k = 0; k < rows.size(); ++k) {
    double best = (meas[k] - cmd[k]).norm();
    const size_t lo = k > window ? k - window : 0, hi = std::min(rows.size() - 1, k + window);
    for (size_t j = lo; j < hi; ++j) {
      const Vec3 d = cmd[j + 1] - cmd[j];
      const double L2 = d.squaredNorm();
      const double u = L2 > 0.0 ? std::clamp((meas[k] - cmd[j]).dot(d) / L2, 0.0, 1.0) : 0.0;
      best = std::min(best, (meas[k] - (cmd[j] + u * d)).norm());
    }
    deviation[k] = best;
    worst = std::max(worst, best);
  }
  // At most about 4000 points drawn (every tick is in the distances' maximum).
  const size_t stride = std::max<size_t>(1, rows.size() / 4000);
  std::string t = "[", c = "[", m = "[", dev = "[";
  for (size_t k = 0, n = 0; k < rows.size(); k += stride, ++n) {
    const char* sep = n > 0 ? ", " : "";
    t += sep + num(rows[k].t);
    c += std::string(sep) + "[" + num(cmd[k].x()) + ", " + num(cmd[k].y()) + ", " + num(cmd[k].z()) + "]";
    m += std::string(sep) + "[" + num(meas[k].x()) + ", " + num(meas[k].y()) + ", " + num(meas[k].z()) + "]";
    dev += sep + num(deviation[k]);
  }
  const std::string title = !o.render.title.empty()
                                ? o.render.title
                                : robot.name + ": " + std::filesystem::path(o.log).filename().string();
  const std::string json = "{\"kind\": \"path\", \"title\": " + str(title) + ", \"t\": " + t + "], \"commanded\": " +
                           c + "], \"measured\": " + m + "], \"deviation_m\": " + dev +
                           "], \"max_deviation_m\": " + num(worst) + "}\n";
  render(o.render, "path", json);
}

// Each joint's velocity, acceleration and jerk as the arm computes them from the commanded
// positions (backward differences over the CSV's rows, the start's motion continued before the
// first), divided by the planning limits (the model's less its margins).
template <int N>
void plot_traj(const TrajPlotOptions& o, const RobotDescription& robot, const std::vector<TrajRow>& rows, int joints,
               const ArmModel<N>& model) {
  if (joints != N) {
    throw InputError(o.csv, 1, "q", "the CSV has " + std::to_string(joints) + " joints, the model " + std::to_string(N));
  }
  const PlanningLimits<N> plan = planning_limits(model);
  if (!plan.a_max_rad_s2 || !plan.j_max_rad_s3) {
    throw InputError(robot.source, 0, "joints", "the model gives no acceleration and jerk limits");
  }
  const double dt = rows.size() > 1 ? rows[1].t - rows[0].t : 1e-3;
  // Then three ticks holding the last row, as the arm does after the end: the differences
  // return to 0 (what the end check looks at).
  std::vector<TrajRow> held = rows;
  for (int k = 1; k <= 3; ++k) {
    TrajRow r = rows.back();
    r.t += k * dt;
    held.push_back(r);
  }
  std::string t = "[", series;
  double peak[3] = {0.0, 0.0, 0.0};
  std::vector<std::string> v(N, "["), a(N, "["), j(N, "[");
  for (int i = 0; i < N; ++i) {
    const double limits[3] = {plan.v_max_rad_s(i), (*plan.a_max_rad_s2)(i), (*plan.j_max_rad_s3)(i)};
    double dq_prev = 0.0, ddq_prev = 0.0;
    // The row before the first: the start's velocity and acceleration continued backward.
    dq_prev = rows[0].dq[static_cast<size_t>(i)] - 0.5 * dt * rows[0].ddq[static_cast<size_t>(i)];
    ddq_prev = rows[0].ddq[static_cast<size_t>(i)];
    for (size_t k = 1; k < held.size(); ++k) {
      const double dq = (held[k].q[static_cast<size_t>(i)] - held[k - 1].q[static_cast<size_t>(i)]) / dt;
      const double ddq = (dq - dq_prev) / dt;
      const double dddq = (ddq - ddq_prev) / dt;
      const double ratio[3] = {dq / limits[0], ddq / limits[1], dddq / limits[2]};
      for (int m = 0; m < 3; ++m) peak[m] = std::max(peak[m], std::abs(ratio[m]));
      const char* sep = k > 1 ? ", " : "";
      v[static_cast<size_t>(i)] += sep + num(ratio[0]);
      a[static_cast<size_t>(i)] += sep + num(ratio[1]);
      j[static_cast<size_t>(i)] += sep + num(ratio[2]);
      if (i == 0) t += sep + num(held[k].t);
      dq_prev = dq;
      ddq_prev = ddq;
    }
    series += std::string(i ? ",\n  " : "\n  ") + "{\"name\": " + str(robot.joints[static_cast<size_t>(i)].name) +
              ", \"v_max\": " + num(limits[0]) + ", \"a_max\": " + num(limits[1]) + ", \"j_max\": " +
              num(limits[2]) + ", \"velocity\": " + v[static_cast<size_t>(i)] + "], \"acceleration\": " +
              a[static_cast<size_t>(i)] + "], \"jerk\": " + j[static_cast<size_t>(i)] + "]}";
  }
  char timing[64];
  std::snprintf(timing, sizeof timing, ", %.4g s at %.4g Hz", rows.back().t, 1.0 / dt);
  const std::string title = !o.render.title.empty()
                                ? o.render.title
                                : robot.name + ": " + std::filesystem::path(o.csv).filename().string() + timing;
  std::string json = "{\"kind\": \"traj\", \"title\": " + str(title) + ", \"dt\": " + num(dt) + ", \"t\": " + t +
                     "], \"peak\": [" + num(peak[0]) + ", " + num(peak[1]) + ", " + num(peak[2]) +
                     "], \"joints\": [" + series + "]}\n";
  render(o.render, "traj", json);
}

}  // namespace helix::cli::plot

// PREFIX `template`: the definitions for N (a translation unit of its own per count, generated by
// tools/CMakeLists.txt); `extern template`: everywhere else.
#define HELIX_PLOT_ARM(PREFIX, N)                                                                               \
  PREFIX void helix::cli::plot::plot_robot<N>(const helix::cli::plot::RobotOptions&, const helix::RobotDescription&, \
                                              const helix::ArmModel<N>&);                                       \
  PREFIX void helix::cli::plot::plot_ellipsoid<N>(const helix::cli::plot::RobotOptions&,                        \
                                                  const helix::RobotDescription&, const helix::ArmModel<N>&);   \
  PREFIX void helix::cli::plot::plot_reach<N>(const helix::cli::plot::ReachOptions&, const helix::RobotDescription&, \
                                              const helix::cli::Trace&, const helix::ArmModel<N>&);        \
  PREFIX void helix::cli::plot::plot_traj<N>(const helix::cli::plot::TrajPlotOptions&, const helix::RobotDescription&, \
                                             const std::vector<helix::cli::TrajRow>&, int, const helix::ArmModel<N>&); \
  PREFIX void helix::cli::plot::plot_path<N>(const helix::cli::plot::PathPlotOptions&, const helix::RobotDescription&, \
                                             const std::vector<helix::cli::LogRow>&, int, const helix::ArmModel<N>&);
HELIX_FOR_EACH_JOINT_COUNT(HELIX_PLOT_ARM, extern template)
