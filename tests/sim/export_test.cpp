// The URDF and MJCF writers (adam/export.hpp, docs/export.md): every example robot and
// random robots. The URDF is read back with a small reader of what urdf() writes, and its
// forward kinematics must put every cube where the placement does, at the initial angles and
// with every hinge turned by q (which checks the frames, rpy and the sign of each axis).
// MuJoCo's loading of the MJCF is tested elsewhere.
#include "adam/export.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/sim_model.hpp"
#include "detail/random_robot.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::data_files;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The value of attribute `name` in the element starting at `from` (up to its '>').
std::string attribute(const std::string& text, std::size_t from, const std::string& name) {
  const std::size_t end = text.find('>', from);
  const std::string key = " " + name + "=\"";
  const std::size_t at = text.find(key, from);
  if (at == std::string::npos || at > end) return {};
  const std::size_t start = at + key.size();
  return text.substr(start, text.find('"', start) - start);
}

Eigen::Vector3d vec(const std::string& s) {
  std::istringstream in(s);
  Eigen::Vector3d v = Eigen::Vector3d::Constant(std::nan(""));
  in >> v.x() >> v.y() >> v.z();
  return v;
}

Pose origin_at(const std::string& text, std::size_t element) {
  const Eigen::Vector3d rpy = vec(attribute(text, element, "rpy"));
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return Pose{r, vec(attribute(text, element, "xyz"))};
}

struct UrdfLink {
  std::string name;
  Eigen::Vector3d com;
  double mass = 0;
  std::map<std::string, Pose> visuals, collisions;  // by cube name
};
struct UrdfJoint {
  std::string name, type, parent, child;
  Pose origin;
  Eigen::Vector3d axis;
  double lower = 0, upper = 0;
};
struct Urdf {
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
};

/// Reads what urdf() writes (one element per line, attributes in double quotes).
Urdf read_urdf(const std::string& text) {
  Urdf u;
  for (std::size_t at = text.find("<link "); at != std::string::npos; at = text.find("<link ", at + 1)) {
    UrdfLink l;
    l.name = attribute(text, at, "name");
    const std::size_t end = text.find("</link>", at);
    const std::size_t inertial = text.find("<inertial>", at);
    if (inertial < end) {
      l.com = origin_at(text, text.find("<origin ", inertial)).position;
      l.mass = std::stod(attribute(text, text.find("<mass ", inertial), "value"));
    }
    for (const char* kind : {"<visual ", "<collision "})
      for (std::size_t v = text.find(kind, at); v < end; v = text.find(kind, v + 1))
        (kind[1] == 'v' ? l.visuals : l.collisions)[attribute(text, v, "name")] = origin_at(text, text.find("<origin ", v));
    u.links.push_back(l);
  }
  for (std::size_t at = text.find("<joint "); at != std::string::npos; at = text.find("<joint ", at + 1)) {
    UrdfJoint j;
    j.name = attribute(text, at, "name");
    j.type = attribute(text, at, "type");
    j.parent = attribute(text, text.find("<parent ", at), "link");
    j.child = attribute(text, text.find("<child ", at), "link");
    j.origin = origin_at(text, text.find("<origin ", at));
    j.axis = vec(attribute(text, text.find("<axis ", at), "xyz"));
    const std::size_t end = text.find("</joint>", at);
    const std::size_t limit = text.find("<limit ", at);
    if (limit < end) {
      j.lower = std::stod(attribute(text, limit, "lower"));
      j.upper = std::stod(attribute(text, limit, "upper"));
    }
    u.joints.push_back(j);
  }
  return u;
}

/// World frame of every link with joint positions q (by joint name; missing: 0), the root
/// link at its written pose (the identity: its origin is in the world).
std::map<std::string, Pose> forward_kinematics(const Urdf& u, const std::map<std::string, double>& q) {
  std::map<std::string, Pose> world;
  std::set<std::string> children;
  for (const UrdfJoint& j : u.joints) children.insert(j.child);
  for (const UrdfLink& l : u.links)
    if (!children.count(l.name)) world[l.name] = Pose{};
  // Joints are written after their parent's link: one pass in order suffices.
  for (const UrdfJoint& j : u.joints) {
    const auto parent = world.find(j.parent);
    if (parent == world.end()) continue;
    const auto angle = q.find(j.name);
    const double a = angle == q.end() ? 0.0 : angle->second;
    const Pose turn{Eigen::AngleAxisd(a, j.axis.normalized()).toRotationMatrix(), Eigen::Vector3d::Zero()};
    world[j.child] = parent->second * j.origin * turn;
  }
  return world;
}

double pose_error(const Pose& a, const Pose& b) {
  return std::max((a.position - b.position).cwiseAbs().maxCoeff(), (a.rotation - b.rotation).cwiseAbs().maxCoeff());
}

/// The checks of the brief on one robot: structure, names, masses, and the kinematics.
void check_export(const RobotSpec& robot, const std::string& what) {
  SCOPED_TRACE(what);
  const SimulationOptions opt = default_simulation_options();
  const Placement placement = place(robot);
  const SimModel model = compile(robot, placement, opt);
  const std::string text = urdf(model, "robot<&>");
  EXPECT_EQ(text, urdf(model, "robot<&>")) << "not deterministic";
  EXPECT_NE(text.find("<robot name=\"robot&lt;&amp;&gt;\">"), std::string::npos);
  EXPECT_EQ(count(text, "<link "), model.bodies.size());
  EXPECT_EQ(count(text, "<joint "), model.joints.size());
  EXPECT_EQ(count(text, "<!--"), count(text, "-->"));
  std::size_t powered = 0;
  for (const SimJoint& j : model.joints) powered += j.kind == JointKind::Powered;
  EXPECT_EQ(count(text, "type=\"revolute\""), powered);
  EXPECT_EQ(count(text, "type=\"continuous\""), model.joints.size() - powered);
  EXPECT_EQ(count(text, "<!-- oscillator: "), powered);

  const Urdf u = read_urdf(text);
  ASSERT_EQ(u.links.size(), model.bodies.size());
  std::set<std::string> names;
  double mass = 0;
  for (const UrdfLink& l : u.links) {
    names.insert(l.name);
    mass += l.mass;
  }
  EXPECT_EQ(names.size(), u.links.size()) << "link names repeat";
  EXPECT_NEAR(mass, model.total_mass_kg, 1e-9);
  EXPECT_EQ(u.links.front().name, model.bodies[model.head_body].name) << "the head's link comes first";
  std::set<std::string> children;
  for (const UrdfJoint& j : u.joints) {
    EXPECT_TRUE(names.count(j.parent)) << j.name << ": no link " << j.parent;
    EXPECT_TRUE(names.count(j.child)) << j.name << ": no link " << j.child;
    EXPECT_TRUE(children.insert(j.child).second) << j.child << " is the child of two joints";
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12);
  }
  EXPECT_FALSE(children.count(u.links.front().name)) << "the root has a parent";

  // Kinematics: the written pose (q = 0) puts every cube, and every centre of mass, where the
  // placement does, relative to the root link's frame (the head body's frame).
  const Pose root = model.bodies[model.head_body].frame;
  std::map<std::string, Pose> world = forward_kinematics(u, {});
  ASSERT_EQ(world.size(), u.links.size()) << "links not reached from the root";
  std::map<std::string, int> body_of;
  for (std::size_t b = 0; b < model.bodies.size(); ++b) body_of[model.bodies[b].name] = static_cast<int>(b);
  double worst = 0;
  for (const UrdfLink& l : u.links) {
    const Pose& frame = world[l.name];
    const SimBody& body = model.bodies[static_cast<std::size_t>(body_of.at(l.name))];
    worst = std::max(worst, ((root * frame).apply(l.com) - body.frame.position).cwiseAbs().maxCoeff());
    EXPECT_EQ(l.visuals.size(), body.cubes.size());
    EXPECT_EQ(l.collisions.size(), body.cubes.size());
    for (int c : body.cubes) {
      const std::string& cube = model.cube_names[static_cast<std::size_t>(c)];
      ASSERT_TRUE(l.visuals.count(cube)) << cube;
      ASSERT_TRUE(l.collisions.count(cube)) << cube;
      worst = std::max(worst, pose_error(root * frame * l.visuals.at(cube), placement.cubes[static_cast<std::size_t>(c)]));
      worst = std::max(worst, pose_error(root * frame * l.collisions.at(cube), placement.cubes[static_cast<std::size_t>(c)]));
    }
  }
  EXPECT_LT(worst, 1e-9 * std::max<double>(1.0, static_cast<double>(robot.size())));

  // Every jointed hinge turned by its own q: the cubes must be where place() puts them with
  // the hinge angles init + q (the root's cube 0 stays where it was).
  std::vector<double> angles = placement.hinge_angles_rad;
  std::map<std::string, double> q;
  for (const SimJoint& j : model.joints) {
    const double a = 0.1 + 0.37 * (j.module % 5) - 0.5;
    q[j.name] = a;
    angles[static_cast<std::size_t>(j.module)] += a;
  }
  PlacementOptions po;
  po.rest_on_ground = false;
  const Placement turned = place(robot, po, angles);
  const Placement still = place(robot, po);
  world = forward_kinematics(u, q);
  // The head's cube 0 is fixed in both placements; map the unshifted ones onto the exported pose.
  const Pose to_export = placement.cubes[0] * still.cubes[0].inverse();
  worst = 0;
  for (const UrdfLink& l : u.links) {
    const SimBody& body = model.bodies[static_cast<std::size_t>(body_of.at(l.name))];
    for (int c : body.cubes) {
      const std::string& cube = model.cube_names[static_cast<std::size_t>(c)];
      worst = std::max(worst, pose_error(root * world[l.name] * l.visuals.at(cube),
                                         to_export * turned.cubes[static_cast<std::size_t>(c)]));
    }
  }
  EXPECT_LT(worst, 1e-9 * std::max<double>(1.0, static_cast<double>(robot.size())));

  // Limits: q in [-lo, hi].
  for (const UrdfJoint& j : u.joints) {
    const SimJoint& sj = model.joints[static_cast<std::size_t>(
        std::find_if(model.joints.begin(), model.joints.end(), [&](const SimJoint& x) { return x.name == j.name; }) -
        model.joints.begin())];
    if (sj.kind != JointKind::Powered) continue;
    EXPECT_DOUBLE_EQ(j.lower, -sj.lo_rad);
    EXPECT_DOUBLE_EQ(j.upper, sj.hi_rad);
  }

  // The MJCF: one body per rigid group, one joint per hinge, one geom per cube and the floor.
  const std::string m = mjcf(model, opt, "robot");
  EXPECT_EQ(m, mjcf(model, opt, "robot"));
  EXPECT_EQ(count(m, "<body "), model.bodies.size());
  EXPECT_EQ(count(m, "type=\"hinge\""), model.joints.size());
  EXPECT_EQ(count(m, "<geom name="), 2 * robot.size() + 1);
}

TEST(Export, EveryExampleRobot) {
  const std::vector<std::string> files = data_files();
  ASSERT_GE(files.size(), 10u);
  for (const std::string& path : files) check_export(load_robot(path), path);
}

/// Random kinds and parameters on every module: powered, elastic or rigid.
RobotSpec with_random_hinges(RobotSpec robot, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Module> modules = robot.modules();
  for (Module& m : modules) {
    const int kind = rng.below(3);
    m.params.powered = kind == 0;
    m.params.soft = kind == 1;
    m.params.lo_stop_deg = rng.uniform(0, 120);
    m.params.hi_stop_deg = rng.uniform(0, 120);
    m.params.amplitude_deg = rng.uniform(0, 90);
    m.params.phase_deg = rng.uniform(-180, 180);
    m.params.spring = rng.uniform(0, 50);
    m.params.damping = rng.uniform(0, 5);
  }
  return RobotSpec::from_modules(modules);
}

TEST(Export, RandomRobots) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const auto shape = seed % 2 ? detail::RandomShape::Worm : detail::RandomShape::Branched;
    const int n = 1 + static_cast<int>(seed * 7 % 30);
    check_export(with_random_hinges(detail::random_valid_robot(n, seed, shape), seed),
                 "valid random robot, seed " + std::to_string(seed));
  }
  // Any angles, not necessarily valid robots: the writer does not care.
  for (std::uint64_t seed = 20; seed < 26; ++seed)
    check_export(with_random_hinges(detail::random_robot(25, seed, detail::RandomShape::Branched, 150), seed),
                 "random robot, seed " + std::to_string(seed));
}

TEST(Export, DeepWormWithoutRecursion) {
  // Thousands of modules nested 1500 deep: the writers walk the tree with a stack of their own.
  const RobotSpec worm = with_random_hinges(detail::random_robot(1500, 3, detail::RandomShape::Worm, 0), 3);
  const SimModel model = compile(worm, place(worm), default_simulation_options());
  const std::string text = urdf(model);
  EXPECT_EQ(count(text, "<link "), model.bodies.size());
  EXPECT_EQ(count(text, "<joint "), model.joints.size());
  EXPECT_EQ(count(mjcf(model, default_simulation_options()), "<body "), model.bodies.size());
}

TEST(Export, InfiniteServoSpeedIsALargeFiniteLimit) {
  RobotSpec robot = with_random_hinges(detail::random_robot(4, 1, detail::RandomShape::Worm, 0), 1);
  std::vector<Module> modules = robot.modules();
  for (Module& m : modules) m.params.powered = true;
  robot = RobotSpec::from_modules(modules);
  SimulationOptions opt = default_simulation_options();
  opt.max_motor_speed_rad_s = std::numeric_limits<double>::infinity();
  const std::string text = urdf(compile(robot, place(robot), opt));
  EXPECT_EQ(text.find("\"inf"), std::string::npos);
  EXPECT_EQ(count(text, "velocity=\"1000000\""), modules.size());
}

}  // namespace
}  // namespace adam
