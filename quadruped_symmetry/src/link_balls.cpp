#include "quadruped_symmetry/link_balls.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadruped_symmetry {
namespace {

// The shape's own radius about its origin.
double shapeRadius(const urdf::Geometry& geometry) {
  switch (geometry.type) {
    case urdf::Geometry::SPHERE: return static_cast<const urdf::Sphere&>(geometry).radius;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      return std::hypot(c.radius, 0.5 * c.length);
    }
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(geometry).dim;
      return 0.5 * std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    }
    case urdf::Geometry::MESH: {
      const urdf::Vector3& s = static_cast<const urdf::Mesh&>(geometry).scale;
      return std::max({std::abs(s.x), std::abs(s.y), std::abs(s.z)});
    }
  }
  return 0.0;
}

void add(const urdf::Pose& origin, const urdf::GeometrySharedPtr& geometry, std::vector<LinkBall>* balls) {
  if (!geometry) return;
  balls->push_back({Eigen::Vector3d(origin.position.x, origin.position.y, origin.position.z), shapeRadius(*geometry)});
}

}  // namespace

std::map<std::string, std::vector<LinkBall>> linkBalls(const std::string& xml, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw std::runtime_error(source + " is not a valid URDF (urdfdom refused it)");
  std::map<std::string, std::vector<LinkBall>> balls;
  for (const auto& [name, link] : model->links_) {
    std::vector<LinkBall>& mine = balls[name];
    for (const urdf::VisualSharedPtr& v : link->visual_array) {
      if (v) add(v->origin, v->geometry, &mine);
    }
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (c) add(c->origin, c->geometry, &mine);
    }
  }
  return balls;
}

}  // namespace quadruped_symmetry
