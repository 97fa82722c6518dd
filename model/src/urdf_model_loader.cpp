#include "helix/model/urdf_model_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "helix/kinematics/lie_group.hpp"

namespace helix::config {
namespace {

std::string joint_field(const std::string& joint, const std::string& element = "") {
  return "joint[" + joint + "]" + (element.empty() ? "" : "/" + element);
}

std::string link_field(const std::string& link) { return "link[" + link + "]"; }

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Where each link and joint (and each joint's origin, axis, limit, mimic) starts in the file.
class ElementLines {
 public:
  void add_link(const std::string& name, int line) { links_.emplace(name, line); }
  void add_joint(const tinyxml2::XMLElement& joint, const std::string& name) {
    joints_.emplace(name, joint.GetLineNum());
    for (const tinyxml2::XMLElement* c = joint.FirstChildElement(); c != nullptr;
         c = c->NextSiblingElement()) {
      joint_children_[name].emplace(c->Name(), c->GetLineNum());
    }
  }
  bool has_link(const std::string& name) const { return links_.count(name) != 0; }
  bool has_joint(const std::string& name) const { return joints_.count(name) != 0; }
  int link(const std::string& name) const { return find(links_, name); }
  int joint(const std::string& name) const { return find(joints_, name); }
  // The line of the joint's child element, or of the joint itself when it has none.
  int joint(const std::string& name, const std::string& element) const {
    const auto j = joint_children_.find(name);
    if (j != joint_children_.end()) {
      const auto e = j->second.find(element);
      if (e != j->second.end()) return e->second;
    }
    return joint(name);
  }
  std::string link_names() const {
    std::string out;
    for (const auto& [name, line] : links_) out += (out.empty() ? "" : ", ") + name;
    return out;
  }

 private:
  static int find(const std::map<std::string, int>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? 0 : it->second;
  }
  std::map<std::string, int> links_;
  std::map<std::string, int> joints_;
  std::map<std::string, std::map<std::string, int>> joint_children_;
};

const char* attribute(const tinyxml2::XMLElement& e, const char* name) {
  const char* value = e.Attribute(name);
  return value == nullptr ? "" : value;
}

// The numbers of a joint's <origin>, <axis> and <limit>, checked here for the line: count and
// finiteness (liburdfdom refuses "nan" too, but says only which joint).
void check_numbers(const std::string& file, const tinyxml2::XMLElement& joint, const std::string& name,
                   const char* element, std::initializer_list<const char*> attributes, size_t count) {
  const tinyxml2::XMLElement* e = joint.FirstChildElement(element);
  if (e == nullptr) return;
  for (const char* a : attributes) {
    const char* value = e->Attribute(a);
    if (value == nullptr) continue;
    std::istringstream in(value);
    size_t n = 0;
    for (std::string token; in >> token; ++n) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(file, e->GetLineNum(), joint_field(name, element),
                         std::string(a) + ": '" + token + "' is not a finite number");
      }
    }
    if (n != count) {
      throw InputError(file, e->GetLineNum(), joint_field(name, element),
                       std::string(a) + ": expected " + std::to_string(count) + " number" + (count > 1 ? "s" : "") +
                           ", got " + std::to_string(n));
    }
  }
}

// The numbers of one attribute, already checked by check_numbers; empty when it is absent.
std::vector<double> numbers_of(const tinyxml2::XMLElement* e, const char* attribute_name) {
  std::vector<double> out;
  const char* value = e == nullptr ? nullptr : e->Attribute(attribute_name);
  if (value == nullptr) return out;
  std::istringstream in(value);
  for (std::string token; in >> token;) out.push_back(std::strtod(token.c_str(), nullptr));
  return out;
}

// The farthest a joint may sit from its parent's frame. No arm's offsets come near it, and up to
// it the home pose and the screw axes' moments (offset times axis, summed along the chain) stay
// far from overflow.
constexpr double kMaxOriginOffsetM = 1000.0;

std::string quoted_offset(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// Finite numbers liburdfdom takes but an arm cannot have: an axis whose squared length
// overflows or vanishes (liburdfdom's normalisation turns it into a zero axis: a joint that moves
// nothing), and an offset beyond any cell.
void check_axis_and_origin(const std::string& file, const tinyxml2::XMLElement& joint, const std::string& name) {
  const tinyxml2::XMLElement* axis = joint.FirstChildElement("axis");
  const std::vector<double> a = numbers_of(axis, "xyz");
  if (a.size() == 3) {
    const double squared = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
    if (a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0) {
      throw InputError(file, axis->GetLineNum(), joint_field(name, "axis"), "a zero axis (xyz must give a direction)");
    }
    if (!std::isfinite(squared) || squared < 1e-18) {
      throw InputError(file, axis->GetLineNum(), joint_field(name, "axis"),
                       std::string(std::isfinite(squared) ? "xyz: too short to normalise (its squared length underflows)"
                                                          : "xyz: too long to normalise (its squared length overflows)") +
                           "; give a direction of about unit length (e.g. 0 0 1)");
    }
  }
  const tinyxml2::XMLElement* origin = joint.FirstChildElement("origin");
  for (const double v : numbers_of(origin, "xyz")) {
    if (std::abs(v) > kMaxOriginOffsetM) {
      throw InputError(file, origin->GetLineNum(), joint_field(name, "origin"),
                       "xyz: an offset of " + quoted_offset(v) + " m; a joint sits within 1000 m of its parent's frame");
    }
  }
}

// The structural checks liburdfdom makes without saying where (or does not make at all): the
// top element, joint types, the links a joint names, one parent per link, no loop. Returns the
// lines of every link and joint for the later messages.
ElementLines check_structure(const std::string& file, const std::string& text) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(file, doc.ErrorLineNum(), "", std::string("not XML: ") + doc.ErrorStr());
  }
  for (const tinyxml2::XMLNode* node = doc.FirstChild(); node != nullptr; node = node->NextSibling()) {
    const tinyxml2::XMLUnknown* unknown = node->ToUnknown();
    if (unknown != nullptr && std::string_view(unknown->Value()).substr(0, 7) == "DOCTYPE") {
      // liburdfdom reads no DTD and then says only that it found no <robot>.
      throw InputError(file, unknown->GetLineNum(), "",
                       "a document type declaration (<!DOCTYPE ...>): URDF has none; remove it");
    }
  }
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Name()) != "robot") {
    throw InputError(file, robot ? robot->GetLineNum() : 1, "",
                     std::string("not a URDF: the top element is <") + (robot ? robot->Name() : "") +
                         ">, expected <robot>");
  }
  ElementLines lines;
  for (const tinyxml2::XMLElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const std::string name = attribute(*l, "name");
    if (name.empty()) throw InputError(file, l->GetLineNum(), "link", "a link without a name");
    if (lines.has_link(name)) {
      throw InputError(
          file, l->GetLineNum(), link_field(name),
          "a second link of this name (the first is on line " + std::to_string(lines.link(name)) + ")");
    }
    lines.add_link(name, l->GetLineNum());
  }
  static const std::set<std::string> kTypes = {"revolute", "continuous", "prismatic",
                                               "fixed",    "floating",   "planar"};
  std::map<std::string, std::string> parent_joint_of;  // child link -> the joint above it
  std::map<std::string, std::string> parent_link_of;
  for (const tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const std::string name = attribute(*j, "name");
    if (name.empty()) throw InputError(file, j->GetLineNum(), "joint", "a joint without a name");
    if (lines.has_joint(name)) {
      throw InputError(
          file, j->GetLineNum(), joint_field(name),
          "a second joint of this name (the first is on line " + std::to_string(lines.joint(name)) + ")");
    }
    lines.add_joint(*j, name);
    check_numbers(file, *j, name, "origin", {"xyz", "rpy"}, 3);
    check_numbers(file, *j, name, "axis", {"xyz"}, 3);
    check_numbers(file, *j, name, "limit", {"lower", "upper", "velocity", "effort"}, 1);
    check_axis_and_origin(file, *j, name);
    const std::string type = attribute(*j, "type");
    if (kTypes.count(type) == 0) {
      throw InputError(file, j->GetLineNum(), joint_field(name),
                       "unknown joint type '" + type +
                           "' (expected revolute, continuous, prismatic, fixed, floating or planar)");
    }
    std::string ends[2];
    const char* kEnds[2] = {"parent", "child"};
    for (int k = 0; k < 2; ++k) {
      const tinyxml2::XMLElement* e = j->FirstChildElement(kEnds[k]);
      ends[k] = e ? attribute(*e, "link") : "";
      const int line = e ? e->GetLineNum() : j->GetLineNum();
      if (ends[k].empty())
        throw InputError(file, line, joint_field(name, kEnds[k]),
                         "missing <" + std::string(kEnds[k]) + " link=\"...\"/>");
      if (!lines.has_link(ends[k])) {
        throw InputError(file, line, joint_field(name, kEnds[k]),
                         "no link named '" + ends[k] + "' in the file");
      }
    }
    if (parent_joint_of.count(ends[1]) != 0) {
      const std::string& other = parent_joint_of[ends[1]];
      throw InputError(file, j->GetLineNum(), joint_field(name),
                       "a loop: link '" + ends[1] + "' is the child of joint '" + other + "' (line " +
                           std::to_string(lines.joint(other)) +
                           ") and of this one; URDF describes trees only");
    }
    parent_joint_of[ends[1]] = name;
    parent_link_of[ends[1]] = ends[0];
  }
  // With one parent a link, a loop is a walk upwards that comes back to where it started.
  for (const auto& [start, joint] : parent_joint_of) {
    std::string link = start;
    for (size_t steps = 0; steps <= parent_link_of.size(); ++steps) {
      const auto up = parent_link_of.find(link);
      if (up == parent_link_of.end()) break;
      link = up->second;
      if (link == start) {
        throw InputError(file, lines.joint(joint), joint_field(joint),
                         "a loop: going up from link '" + start + "' through joint '" + joint +
                             "' comes back to it; URDF describes trees only");
      }
    }
  }
  return lines;
}

// console_bridge hands liburdfdom's messages here while it parses, instead of to stderr.
class CapturedMessages final : public console_bridge::OutputHandler {
 public:
  CapturedMessages() { console_bridge::useOutputHandler(this); }
  ~CapturedMessages() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedMessages(const CapturedMessages&) = delete;
  CapturedMessages& operator=(const CapturedMessages&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level == console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_.push_back(text);
  }
  // Inner first ("joint limit: no velocity"), then where ("... limit element for joint [j2]").
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

// liburdfdom names elements in brackets ("Malformed axis element for joint [j2]"): the first
// bracketed name in its messages that is a joint or link of the file gives the line.
InputError urdfdom_error(const std::string& file, const ElementLines& lines, const std::vector<std::string>& errors) {
  std::string text;
  for (const std::string& e : errors) text += (text.empty() ? "" : "; ") + e;
  text = "liburdfdom: " + (text.empty() ? std::string("the file is not a valid URDF") : text);
  for (const std::string& message : errors) {
    for (size_t open = message.find('['); open != std::string::npos; open = message.find('[', open + 1)) {
      const size_t close = message.find(']', open);
      if (close == std::string::npos) break;
      const std::string name = message.substr(open + 1, close - open - 1);
      if (lines.has_link(name)) return InputError(file, lines.link(name), link_field(name), text);
      if (!lines.has_joint(name)) continue;
      // "Malformed parent origin element for joint [j]": the element it names, where there is one.
      for (const char* element : {"origin", "axis", "limit", "mimic", "calibration", "dynamics", "safety_controller"}) {
        if (message.find(element) != std::string::npos) {
          return InputError(file, lines.joint(name, element), joint_field(name, element), text);
        }
      }
      return InputError(file, lines.joint(name), joint_field(name), text);
    }
  }
  return InputError(file, 0, "", text);
}

Mat4 to_matrix(const urdf::Pose& pose) {
  const urdf::Rotation& q = pose.rotation;  // unit quaternion (liburdfdom normalises it)
  Mat3 R;
  R << 1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y - q.z * q.w), 2 * (q.x * q.z + q.y * q.w),
      2 * (q.x * q.y + q.z * q.w), 1 - 2 * (q.x * q.x + q.z * q.z), 2 * (q.y * q.z - q.x * q.w),
      2 * (q.x * q.z - q.y * q.w), 2 * (q.y * q.z + q.x * q.w), 1 - 2 * (q.x * q.x + q.y * q.y);
  return make_transform(R, Vec3(pose.position.x, pose.position.y, pose.position.z));
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
  }
  return "unknown";
}

class ChainReader {
 public:
  ChainReader(const std::string& file, const ElementLines& lines) : file_(file), lines_(lines) {}

  // The joints from base to tip, in that order.
  std::vector<urdf::JointConstSharedPtr> path(const urdf::ModelInterface& model, const std::string& base,
                                              const std::string& tip) const {
    for (const std::string* link : {&base, &tip}) {
      if (!model.getLink(*link)) {
        throw InputError(file_, 0, link == &base ? "base_link" : "tip_link",
                         "no link named '" + *link + "' in the file (links: " + lines_.link_names() + ")");
      }
    }
    if (base == tip)
      throw InputError(file_, lines_.link(tip), link_field(tip), "base and tip are the same link");
    std::vector<urdf::JointConstSharedPtr> joints;
    urdf::LinkConstSharedPtr link = model.getLink(tip);
    while (link->name != base) {
      if (!link->parent_joint) {
        throw InputError(file_, lines_.link(tip), link_field(tip),
                         "base and tip are not connected: going up from tip '" + tip +
                             "' reaches the root '" + link->name + "', not base '" + base + "'");
      }
      joints.push_back(link->parent_joint);
      link = model.getLink(link->parent_joint->parent_link_name);
    }
    return {joints.rbegin(), joints.rend()};
  }

  // Folds fixed joints into the links; one JointDescription per moving joint. Returns the tip's
  // pose at home.
  Mat4 read(const std::vector<urdf::JointConstSharedPtr>& path, std::vector<JointDescription>& out) const {
    Mat4 T = Mat4::Identity();  // the current link's frame in the base frame, at q = 0
    for (const urdf::JointConstSharedPtr& j : path) {
      check_pose(*j);
      T = compose(T, to_matrix(j->parent_to_joint_origin_transform));
      if (j->type == urdf::Joint::FIXED) continue;
      if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS &&
          j->type != urdf::Joint::PRISMATIC) {
        fail(*j, "",
             std::string("a ") + type_name(j->type) +
                 " joint on the chain: helix reads revolute, continuous, "
                 "prismatic and fixed joints");
      }
      if (j->mimic) {
        fail(*j, "mimic",
             "a mimic joint on the chain (it follows joint '" + j->mimic->joint_name +
                 "'): helix drives every joint of the chain on its own");
      }
      out.push_back(describe(*j, T));
    }
    return T;
  }

  // The tip and every link hanging from it by fixed joints only, as offsets from the tip.
  void collect_tools(const urdf::LinkConstSharedPtr& link, const Mat4& T_tip_link, const Mat4& M_tip,
                     std::vector<ToolDescription>& tools) const {
    tools.push_back({link->name, compose(M_tip, T_tip_link), T_tip_link});
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      if (j->type != urdf::Joint::FIXED) continue;
      check_pose(*j);
      for (const urdf::LinkSharedPtr& child : link->child_links) {
        if (child->name == j->child_link_name) {
          collect_tools(child, compose(T_tip_link, to_matrix(j->parent_to_joint_origin_transform)), M_tip,
                        tools);
        }
      }
    }
  }

 private:
  [[noreturn]] void fail(const urdf::Joint& j, const std::string& element, const std::string& problem) const {
    throw InputError(file_, lines_.joint(j.name, element), joint_field(j.name, element), problem);
  }

  void check_pose(const urdf::Joint& j) const {
    const urdf::Pose& p = j.parent_to_joint_origin_transform;
    const double values[7] = {p.position.x, p.position.y, p.position.z, p.rotation.x,
                              p.rotation.y, p.rotation.z, p.rotation.w};
    for (double v : values) {
      if (!std::isfinite(v)) fail(j, "origin", "not a finite number in xyz or rpy");
    }
  }

  JointDescription describe(const urdf::Joint& j, const Mat4& T_joint) const {
    JointDescription d;
    d.name = j.name;
    d.revolute = j.type != urdf::Joint::PRISMATIC;
    d.continuous = j.type == urdf::Joint::CONTINUOUS;
    const Vec3 axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite()) fail(j, "axis", "not a finite number in xyz");
    if (axis.norm() < 1e-9) fail(j, "axis", "a zero axis (xyz must give a direction)");
    const Vec3 w = T_joint.topLeftCorner<3, 3>() * axis.normalized();
    const Vec3 p = T_joint.topRightCorner<3, 1>();
    if (d.revolute) {
      d.screw_space << w, -w.cross(p);
    } else {
      d.screw_space << Vec3::Zero(), w;
    }
    d.origin_home = p;

    const urdf::JointLimits* limit = j.limits.get();
    if (d.continuous) {
      d.q_min_rad = -std::numeric_limits<double>::infinity();
      d.q_max_rad = std::numeric_limits<double>::infinity();
    } else {
      if (limit == nullptr)
        fail(j, "limit", "a revolute or prismatic joint needs <limit lower upper velocity>");
      if (!std::isfinite(limit->lower) || !std::isfinite(limit->upper))
        fail(j, "limit", "lower and upper must be finite");
      if (!(limit->lower < limit->upper)) {
        fail(j, "limit",
             "lower (" + std::to_string(limit->lower) + ") must be below upper (" +
                 std::to_string(limit->upper) + ")");
      }
      d.q_min_rad = limit->lower;
      d.q_max_rad = limit->upper;
    }
    if (limit == nullptr || !(limit->velocity > 0.0) || !std::isfinite(limit->velocity)) {
      fail(j, "limit", "needs a positive velocity limit (<limit velocity=\"...\">): helix plans with it");
    }
    d.v_max_rad_s = limit->velocity;
    return d;
  }

  const std::string& file_;
  const ElementLines& lines_;
};

}  // namespace

RobotDescription load_urdf_model(const std::string& file, const std::string& base_link,
                                 const std::string& tip_link) {
  const std::string text = read_text(file);
  const ElementLines lines = check_structure(file, text);
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedMessages messages;
    model = urdf::parseURDF(text);
    if (!model) throw urdfdom_error(file, lines, messages.errors());
  }
  if (tip_link.empty()) {
    throw InputError(file, 0, "tip_link",
                     "name the tip link of the chain (links: " + lines.link_names() + ")");
  }
  const std::string base = base_link.empty() ? model->getRoot()->name : base_link;
  const ChainReader reader(file, lines);
  RobotDescription robot;
  robot.source = file;
  robot.name = model->getName();
  const Mat4 M_tip = reader.read(reader.path(*model, base, tip_link), robot.joints);
  if (robot.joints.empty()) {
    throw InputError(file, lines.link(tip_link), link_field(tip_link),
                     "no moving joint between base '" + base + "' and tip '" + tip_link + "'");
  }
  if (static_cast<int>(robot.joints.size()) > kMaxModelJoints) {
    throw InputError(file, lines.link(tip_link), link_field(tip_link),
                     "the chain from '" + base + "' to '" + tip_link + "' has " +
                         std::to_string(robot.joints.size()) + " moving joints; helix handles 1 to " +
                         std::to_string(kMaxModelJoints));
  }
  robot.M_flange = M_tip;
  reader.collect_tools(model->getLink(tip_link), Mat4::Identity(), M_tip, robot.tools);
  robot.default_tool = tip_link;
  // ROS 2 names the joints and the base frame as the URDF does: robot_state_publisher and MoveIt
  // read the same file.
  for (const JointDescription& j : robot.joints) robot.ros_joint_names.push_back(j.name);
  robot.ros_base_link = base;
  return robot;
}

bool is_urdf_file(const std::string& file) {
  // By name first: a file called .urdf that is not XML must be told so, not read as YAML.
  if (file.size() >= 5 && file.compare(file.size() - 5, 5, ".urdf") == 0) return true;
  std::ifstream in(file);
  char c = 0;
  while (in.get(c)) {
    if (!std::isspace(static_cast<unsigned char>(c))) return c == '<';
  }
  return false;
}

}  // namespace helix::config
