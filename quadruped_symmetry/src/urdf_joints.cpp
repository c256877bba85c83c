#include "quadruped_symmetry/urdf_joints.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>

#include <map>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

// Collects urdfdom's console_bridge errors while it parses, so that the exception can carry the
// reason instead of a bare "invalid". Restores the previous handler (rosconsole's in a node).
// console_bridge's handler is process-global: do not parse URDFs from two threads at once.
class CapturedParserLog : public console_bridge::OutputHandler {
 public:
  CapturedParserLog() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~CapturedParserLog() override { console_bridge::useOutputHandler(previous_); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string text_;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

JointType toJointType(const urdf::Joint& joint, const std::string& source) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    case urdf::Joint::FIXED: return JointType::kFixed;
    default: break;
  }
  throw std::invalid_argument(source + ": joint '" + joint.name +
                              "' is floating or planar; the mirror handles revolute, continuous, prismatic "
                              "and fixed joints below the base link (name the link below it as base_link)");
}

// Depth first from `link`, children in name order, poses composed from the base.
void collect(const urdf::ModelInterface& model, const urdf::Link& link, const Eigen::Isometry3d& base_T_link,
             int parent_joint, const std::string& source, std::vector<JointGeometry>& out) {
  std::vector<urdf::JointSharedPtr> children = link.child_joints;
  std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
  for (const urdf::JointSharedPtr& j : children) {
    JointGeometry g;
    g.name = j->name;
    g.type = toJointType(*j, source);
    g.parent_link = j->parent_link_name;
    g.child_link = j->child_link_name;
    g.parent_joint = parent_joint;
    const Eigen::Isometry3d base_T_joint = base_T_link * toIsometry(j->parent_to_joint_origin_transform);
    g.origin = base_T_joint.translation();
    if (g.type != JointType::kFixed) {
      const Eigen::Vector3d local(j->axis.x, j->axis.y, j->axis.z);
      if (local.norm() < 1e-12) throw std::invalid_argument(source + ": joint '" + j->name + "' has a zero axis");
      g.axis = base_T_joint.linear() * local.normalized();
    }
    g.has_position_limits = g.type == JointType::kRevolute || g.type == JointType::kPrismatic;
    if (j->limits) {
      g.lower = j->limits->lower;
      g.upper = j->limits->upper;
      g.effort = j->limits->effort;
      g.velocity = j->limits->velocity;
    }
    out.push_back(g);
    const int index = static_cast<int>(out.size()) - 1;
    const urdf::LinkConstSharedPtr child = model.getLink(j->child_link_name);
    collect(model, *child, base_T_joint, index, source, out);
  }
}

}  // namespace

const char* toString(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "unknown";
}

// Refuses joints that would make the links a graph with a loop (a link that is its own ancestor,
// or the child of two joints), naming the joint and its line. urdfdom refuses such a file too,
// but only after linking the links into a cycle of shared pointers, which it then leaks (the
// fuzzer's finding bf62bf5f: a joint whose child is the root).
namespace {
void requireTree(const tinyxml2::XMLElement& robot, const std::string& source) {
  std::map<std::string, std::string> parent_of, joint_of;
  for (const tinyxml2::XMLElement* joint = robot.FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* parent = joint->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = joint->FirstChildElement("child");
    const char* parent_name = parent ? parent->Attribute("link") : nullptr;
    const char* child_name = child ? child->Attribute("link") : nullptr;
    if (parent_name == nullptr || child_name == nullptr) continue;  // urdfdom names what is missing
    const char* name = joint->Attribute("name");
    const std::string joint_name = name ? name : "";
    const std::string where = " (line " + std::to_string(joint->GetLineNum()) + ")";
    if (!parent_of.emplace(child_name, parent_name).second) {
      throw std::runtime_error(source + " is not a valid URDF: link '" + child_name + "' is the child of joint '" +
                               joint_of[child_name] + "' and of joint '" + joint_name + "'" + where);
    }
    joint_of[child_name] = joint_name;
  }
  // Each link's chain of parents ends at a root without coming back to it, within as many steps
  // as there are joints (a loop above the link is caught by the step count).
  for (const auto& [link, first_parent] : parent_of) {
    std::string at = first_parent;
    for (std::size_t steps = 0; ; ++steps) {
      if (at == link || steps > parent_of.size()) {
        throw std::runtime_error(source + " is not a valid URDF: the joints form a loop through link '" + link +
                                 "' (joint '" + joint_of[link] + "')");
      }
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;
      at = up->second;
    }
  }
}
}  // namespace

RobotJoints loadUrdfString(const std::string& xml, const std::string& base_link, const std::string& source) {
  // Well-formed XML whose root is <robot>, checked first for errors that say where.
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw std::runtime_error(source + " is not a URDF: malformed XML at line " + std::to_string(doc.ErrorLineNum()) +
                             ": " + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "robot") {
    throw std::runtime_error(source + " is not a URDF: the root element is <" +
                             std::string(root ? root->Name() : "none") + ">, not <robot>");
  }
  requireTree(*root, source);
  // urdfdom's own checks (links, joints, one root), with its messages.
  urdf::ModelInterfaceSharedPtr model;
  std::string parser_log;
  {
    CapturedParserLog log;
    model = urdf::parseURDF(xml);
    parser_log = log.text();
  }
  if (!model) {
    throw std::runtime_error(source + " is not a valid URDF: " + (parser_log.empty() ? "urdfdom refused it" : parser_log));
  }
  // The base: the root link unless named.
  RobotJoints robot;
  robot.robot_name = model->getName();
  robot.source = source;
  const urdf::LinkConstSharedPtr base = base_link.empty() ? model->getRoot() : model->getLink(base_link);
  if (!base) throw std::invalid_argument(source + ": base link '" + base_link + "' is not a link of the robot");
  robot.base_link = base->name;
  collect(*model, *base, Eigen::Isometry3d::Identity(), -1, source, robot.joints);
  return robot;
}

RobotJoints loadUrdfFile(const std::string& path, const std::string& base_link) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the URDF file '" + path + "' (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("error while reading the URDF file '" + path + "'");
  return loadUrdfString(text.str(), base_link, "URDF file '" + path + "'");
}

}  // namespace quadruped_symmetry
