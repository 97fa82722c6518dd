// `helix plot robot|ellipsoid|reach|compare|traj|path`: pictures of the kinematics, of the chapter 3
// controllers and of jerk-limited motions against the limits. Every number is computed here, by the C++ core, and written to a small JSON file;
// tools/plot/helix_plot.py (matplotlib) only draws it, into PREFIX.png and PREFIX.svg.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "plot_arm.hpp"
#include "commands.hpp"

namespace helix::cli {

std::string plot::default_plot_python() { return HELIX_PLOT_PYTHON; }
std::string plot::default_plot_script() { return config::data_file("plot/helix_plot.py", HELIX_PLOT_SCRIPT); }

namespace {

using namespace plot;

void run_robot(const RobotOptions& o) {
  const RobotDescription robot = load_model(o.render.model);
  with_arm_model(robot, o.render.model.tool, [&](const auto& model) { plot_robot(o, robot, model); });
}

void run_ellipsoid(const RobotOptions& o) {
  const RobotDescription robot = load_model(o.render.model);
  with_arm_model(robot, o.render.model.tool, [&](const auto& model) { plot_ellipsoid(o, robot, model); });
}

void run_reach(const ReachOptions& o) {
  const RobotDescription robot = load_model(o.render.model);
  const Trace trace = read_trace_csv(o.trace);
  const std::string tool = !o.render.model.tool.empty() ? o.render.model.tool
                           : robot.find_tool(kReachTool) ? std::string(kReachTool)
                                                         : std::string();
  with_arm_model(robot, tool, [&](const auto& model) { plot_reach(o, robot, trace, model); });
}

// ---- helix plot compare -----------------------------------------------------------------------

struct CompareOptions {
  RenderOptions render;
  std::string reach_case = "forward";
  std::string helix = "";  // the helix binary that runs `reach` (default: this one)
  std::vector<std::string> traces;  // controller=FILE.csv, instead of running the controllers
};

// Runs `helix reach` for one controller (seed Table 3.3): ik = position only, angle = + keep the
// tool axis, wall / angle_wall = the same with the case's wall. Writes its trace.
void run_reach_binary(const std::string& helix_binary, const CompareOptions& o, const ReachCase& c,
                      const std::string& controller, const std::string& trace_file) {
  std::vector<std::string> args = {helix_binary, "reach", "--model", o.render.model.file, "--goal",
                                   format_number(c.p_goal.x()), format_number(c.p_goal.y()),
                                   format_number(c.p_goal.z()), "--trace", trace_file};
  if (controller == "angle" || controller == "angle_wall") args.emplace_back("--keep-axis");
  if (controller == "wall" || controller == "angle_wall") {
    const Vec3 p_wall = c.wall.normal * c.wall.offset;
    args.emplace_back("--wall");
    for (double x : {c.wall.normal.x(), c.wall.normal.y(), c.wall.normal.z(), p_wall.x(), p_wall.y(), p_wall.z()}) {
      args.push_back(format_number(x));
    }
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;  // the per-iteration report goes to the trace, not the terminal
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, helix_binary.c_str(), &quiet, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (spawned != 0) throw std::runtime_error("cannot run " + helix_binary);
  int status = 0;
  waitpid(pid, &status, 0);
  // A controller that stops short (iteration cap, stuck at a limit) still leaves its trace,
  // which is what the comparison shows; only a missing trace is an error.
  if (!std::filesystem::exists(trace_file)) {
    throw std::runtime_error("helix reach (" + controller + ") wrote no trace (exit " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
}

// The trace's axis_change is the chord |R z - R_init z|; the plot shows the angle between the
// tool axis and the start axis, which a reader can picture (2 asin(chord / 2) for unit axes).
double axis_angle_deg(const Vec3& axis, const Vec3& axis_start) {
  const double c = std::clamp(axis.normalized().dot(axis_start.normalized()), -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Distance to the case's wall from each row's tip, for every controller: ik and angle do not
// know the wall (their traces have no wall column), and the comparison shows them crossing it.
std::string series_json(const std::string& controller, const Trace& t, const Wall& wall) {
  std::string it = "[", d = "[", a = "[", deg = "[", w = "[";
  for (size_t k = 0; k < t.rows.size(); ++k) {
    const char* sep = k ? ", " : "";
    it += sep + std::to_string(t.rows[k].iteration);
    d += sep + num(t.rows[k].distance_to_goal);
    a += sep + num(t.rows[k].axis_change);
    deg += sep + num(axis_angle_deg(t.rows[k].axis, t.rows.front().axis));
    w += sep + num(wall.normal.dot(t.rows[k].tip) - wall.offset);
  }
  return "{\"controller\": " + str(controller) + ", \"iteration\": " + it + "], \"distance_to_goal\": " + d +
         "], \"axis_change\": " + a + "], \"axis_angle_deg\": " + deg + "], \"wall_distance\": " + w + "]}";
}

void run_compare(const CompareOptions& o) {
  const ReachCase c = reach_case(o.reach_case);
  std::vector<std::pair<std::string, std::string>> runs;  // controller, trace file
  if (!o.traces.empty()) {
    for (const std::string& spec : o.traces) {
      const size_t eq = spec.find('=');
      if (eq == std::string::npos) throw InputError("<command line>", 0, "--trace", "expected CONTROLLER=FILE.csv");
      runs.emplace_back(spec.substr(0, eq), spec.substr(eq + 1));
    }
  } else {
    const std::string helix_binary = o.helix.empty() ? std::filesystem::read_symlink("/proc/self/exe").string() : o.helix;
    for (const char* controller : {"ik", "angle", "wall", "angle_wall"}) {
      const std::string file = o.render.out + "." + controller + ".csv";
      std::filesystem::remove(file);
      run_reach_binary(helix_binary, o, c, controller, file);
      runs.emplace_back(controller, file);
    }
  }
  std::string series;
  for (size_t i = 0; i < runs.size(); ++i) {
    series += (i ? ",\n  " : "\n  ") + series_json(runs[i].first, read_trace_csv(runs[i].second), c.wall);
  }
  const std::string title = !o.render.title.empty() ? o.render.title : "Comparison of the four controllers: " + c.title;
  Scene scene;
  scene.goal = c.p_goal;
  scene.walls.push_back(c.wall);
  std::string json = "{\"kind\": \"compare\", \"title\": " + str(title) + ", " + scene_json(scene) +
                     ", \"series\": [" + series + "]}\n";
  render(o.render, "compare", json);
}

void run_path_plot(const PathPlotOptions& o) {
  const RobotDescription robot = load_model(o.render.model);
  int joints = 0;
  const std::vector<LogRow> rows = read_helixd_log(o.log, joints);
  with_arm_model(robot, o.render.model.tool, [&](const auto& model) { plot_path(o, robot, rows, joints, model); });
}

void run_traj_plot(const TrajPlotOptions& o) {
  const RobotDescription robot = load_model(o.render.model);
  int joints = 0;
  const std::vector<TrajRow> rows = read_traj_csv(o.csv, joints);
  with_arm_model(robot, o.render.model.tool, [&](const auto& model) { plot_traj(o, robot, rows, joints, model); });
}

}  // namespace

void register_plot_command(CLI::App& app) {
  CLI::App* plot = app.add_subcommand(
      "plot", "pictures (PNG and SVG): arm and screw axes, ellipsoids, reach, trajectories against the limits");
  plot->require_subcommand(1);

  for (const char* kind : {"robot", "ellipsoid"}) {
    auto o = std::make_shared<RobotOptions>();
    const bool robot = std::string(kind) == "robot";
    CLI::App* sub = plot->add_subcommand(
        kind, robot ? "the arm at q: links, joint and tool frames, screw axes (space or body form)"
                    : "angular and linear manipulability ellipsoids at q, with their principal axes");
    add_render_options(*sub, o->render);
    sub->add_option("--form", o->form, "space or body form")->check(CLI::IsMember({"space", "body"}))->capture_default_str();
    sub->add_flag("--deg", o->degrees, "joint values are in degrees");
    sub->add_option("q", o->q, "joint values q1 ... qN (radians unless --deg)")->required();
    if (robot) {
      sub->callback([o] { run_robot(*o); });
    } else {
      sub->callback([o] { run_ellipsoid(*o); });
    }
  }

  auto r = std::make_shared<ReachOptions>();
  CLI::App* reach = plot->add_subcommand("reach", "the arm at each iteration of a `helix reach --trace` CSV");
  add_render_options(*reach, r->render);
  add_scene_options(*reach, r->scene);
  reach->add_option("--trace", r->trace, "trace CSV written by helix reach --trace")->required();
  reach->add_option("--max-drawn", r->max_drawn, "at most this many arms (first, last and evenly between)")
      ->capture_default_str();
  reach->callback([r] { run_reach(*r); });

  auto c = std::make_shared<CompareOptions>();
  CLI::App* compare = plot->add_subcommand(
      "compare", "runs ik, angle, wall and angle_wall on a seed case; plots distance, axis change, wall distance");
  add_render_options(*compare, c->render);
  compare->add_option("--case", c->reach_case, "seed reach case")
      ->check(CLI::IsMember({"forward", "side", "backward"}))
      ->capture_default_str();
  compare->add_option("--helix", c->helix, "helix binary to run `reach` with (default: this one)");
  compare->add_option("--trace", c->traces, "CONTROLLER=FILE.csv: plot existing traces instead of running");
  compare->callback([c] { run_compare(*c); });

  auto tp = std::make_shared<TrajPlotOptions>();
  CLI::App* traj = plot->add_subcommand(
      "traj", "a `helix traj --csv` motion or a helixd --log run (its commanded qcmd columns): each joint's "
              "velocity, acceleration and jerk (backward differences, as the arm computes them) against the model's "
              "limits");
  add_render_options(*traj, tp->render);
  traj->add_option("--csv", tp->csv, "CSV written by helix traj --csv or helixd --log")->required();
  traj->callback([tp] { run_traj_plot(*tp); });

  auto pp = std::make_shared<PathPlotOptions>();
  CLI::App* path = plot->add_subcommand(
      "path", "a helixd --log run: the tool path measured against commanded in 3D, and its distance from it over time");
  add_render_options(*path, pp->render);
  path->add_option("--log", pp->log, "CSV written by helixd --log")->required();
  path->callback([pp] { run_path_plot(*pp); });
}

}  // namespace helix::cli
