#include "adam/validation.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "adam/source_location.hpp"
#include "detail/box_overlap.hpp"

namespace adam {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::intptr_t cube_index(const fcl::CollisionObjectd* o) {
  return reinterpret_cast<std::intptr_t>(o->getUserData());
}

/// State of one validation run, shared with the broadphase callback.
struct PairTester {
  const Placement* placement = nullptr;
  const std::vector<std::unique_ptr<fcl::CollisionObjectd>>* objects = nullptr;
  double tolerance_m = 0.0;
  bool stop_at_first = false;
  ValidationReport* report = nullptr;
  bool done = false;

  /// Tests cubes c1 and c2 (global cube indices 2*module + k). Returns true to stop.
  bool test(int c1, int c2) {
    if (c1 > c2) std::swap(c1, c2);
    if (c1 / 2 == c2 / 2) return false;  // the two cubes of one module: the hinge itself
    ++report->tested_pairs;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide((*objects)[c1].get(), (*objects)[c2].get(), request, result);
    if (!result.isCollision()) return false;
    ++report->contact_pairs;
    const double h = placement->cube_size_m / 2;
    const Eigen::Vector3d half(h, h, h);
    const Pose& a = placement->cubes[c1];
    const Pose& b = placement->cubes[c2];
    const double depth =
        detail::box_penetration_depth(half, a.rotation, a.position, half, b.rotation, b.position);
    if (depth <= tolerance_m) return false;
    report->cube_intersections.push_back({c1 / 2, c1 % 2, c2 / 2, c2 % 2, depth});
    done = stop_at_first;
    return done;
  }
};

bool broadphase_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
  auto* tester = static_cast<PairTester*>(data);
  if (tester->done) return true;
  return tester->test(static_cast<int>(cube_index(o1)), static_cast<int>(cube_index(o2)));
}

void finish(ValidationReport& report) {
  auto& ci = report.cube_intersections;
  std::sort(ci.begin(), ci.end(), [](const CubeIntersection& x, const CubeIntersection& y) {
    return std::tie(x.module_a, x.cube_a, x.module_b, x.cube_b) <
           std::tie(y.module_a, y.cube_a, y.module_b, y.cube_b);
  });
  report.intersections.clear();
  for (const auto& c : ci)
    if (report.intersections.empty() || report.intersections.back() != std::make_pair(c.module_a, c.module_b))
      report.intersections.emplace_back(c.module_a, c.module_b);
  report.valid = ci.empty();
}

std::string quoted_name(const RobotSpec& robot, int i) { return "'" + robot[i].name + "'"; }

}  // namespace

struct Validator::Impl {
  PairSearch search = PairSearch::Broadphase;
  double cube_size_m = 0.0;
  std::shared_ptr<fcl::Boxd> box;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> manager;

  /// Makes the objects match the placement (rebuilding only when the size changes) and
  /// moves them to its poses.
  void load(const Placement& p) {
    const std::size_t n = p.cubes.size();
    if (!box || p.cube_size_m != cube_size_m) {
      cube_size_m = p.cube_size_m;
      box = std::make_shared<fcl::Boxd>(cube_size_m, cube_size_m, cube_size_m);
      objects.clear();
    }
    const bool fresh = objects.size() != n;
    if (fresh) {
      objects.clear();
      objects.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        objects.push_back(std::make_unique<fcl::CollisionObjectd>(box));
        objects.back()->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      objects[i]->setTransform(p.cubes[i].rotation, p.cubes[i].position);
      objects[i]->computeAABB();
    }
    if (search != PairSearch::Broadphase) return;
    if (fresh || !manager) {
      manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
      std::vector<fcl::CollisionObjectd*> raw;
      raw.reserve(n);
      for (auto& o : objects) raw.push_back(o.get());
      manager->registerObjects(raw);
      manager->setup();
    } else {
      manager->update();  // refits the tree to the new AABBs
    }
  }
};

Validator::Validator(PairSearch search) : m_impl(std::make_unique<Impl>()) { m_impl->search = search; }
Validator::~Validator() = default;
Validator::Validator(Validator&&) noexcept = default;
Validator& Validator::operator=(Validator&&) noexcept = default;
PairSearch Validator::search() const { return m_impl->search; }

ValidationReport Validator::validate(const Placement& placement, const ValidationOptions& options) {
  if (!(options.tolerance_rel >= 0) || !std::isfinite(options.tolerance_rel))
    throw std::invalid_argument("validate: expected a tolerance >= 0, got " + std::to_string(options.tolerance_rel));
  if (placement.cubes.size() != 2 * placement.module_count())
    throw std::invalid_argument("validate: expected " + std::to_string(2 * placement.module_count()) +
                                " cubes (two per module), got " + std::to_string(placement.cubes.size()));
  ValidationReport report;
  if (placement.cubes.empty()) return report;
  Impl& impl = *m_impl;
  impl.load(placement);

  PairTester tester;
  tester.placement = &placement;
  tester.objects = &impl.objects;
  tester.tolerance_m = options.tolerance_rel * placement.cube_size_m;
  tester.stop_at_first = options.stop_at_first;
  tester.report = &report;

  if (impl.search == PairSearch::Broadphase) {
    impl.manager->collide(&tester, broadphase_callback);
  } else {
    const int n = static_cast<int>(impl.objects.size());
    for (int i = 0; i < n && !tester.done; ++i)
      for (int j = i + 1; j < n && !tester.done; ++j) tester.test(i, j);
  }
  finish(report);
  return report;
}

ValidationReport validate(const Placement& placement, const ValidationOptions& options) {
  Validator v(PairSearch::Broadphase);
  return v.validate(placement, options);
}

ValidationReport validate_all_pairs(const Placement& placement, const ValidationOptions& options) {
  Validator v(PairSearch::AllPairs);
  return v.validate(placement, options);
}

ValidationReport validate(const RobotSpec& robot, const PlacementOptions& placement_options,
                          const ValidationOptions& options) {
  return validate(place(robot, placement_options), options);
}

std::string validation_message(const RobotSpec& robot, const ValidationReport& report) {
  if (report.valid) return "";
  for (const auto& [a, b] : report.intersections)
    if (a < 0 || b < 0 || static_cast<std::size_t>(std::max(a, b)) >= robot.size())
      throw std::invalid_argument("validation_message: expected module indices below " +
                                  std::to_string(robot.size()) + ", got the pair (" + std::to_string(a) +
                                  ", " + std::to_string(b) + ")");
  std::ostringstream out;
  const auto& first = report.intersections.front();
  double depth = 0.0;
  for (const auto& c : report.cube_intersections)
    if (c.module_a == first.first && c.module_b == first.second) depth = std::max(depth, c.depth_m);
  out << "modules " << quoted_name(robot, first.first) << " and " << quoted_name(robot, first.second)
      << " intersect (depth " << depth << " m)";
  const std::size_t more = report.intersections.size() - 1;
  if (more > 0) {
    out << "; also";
    const std::size_t shown = std::min<std::size_t>(more, 4);
    for (std::size_t k = 1; k <= shown; ++k) {
      const auto& [a, b] = report.intersections[k];
      out << (k > 1 ? "," : "") << " " << quoted_name(robot, a) << "/" << quoted_name(robot, b);
    }
    if (more > shown) out << " and " << (more - shown) << " more pairs";
  }
  return out.str();
}

void throw_if_invalid(const RobotSpec& robot, const ValidationReport& report) {
  if (report.valid) return;
  const std::string message = validation_message(robot, report);
  const auto& [a, b] = report.intersections.front();
  const Module& ma = robot[a];
  const Module& mb = robot[b];
  const SourceLocation& loc = mb.loc.known() || !ma.loc.known() ? mb.loc : ma.loc;
  // Two copies of a body part (or a copy and a module of the section that uses the part):
  // the fault is where the part is used, not in its definition, which is fine on its own.
  // The first use that differs between the two, outermost first.
  const auto same = [](const SourceLocation& x, const SourceLocation& y) {
    return x.file == y.file && x.line == y.line && x.column == y.column;
  };
  std::size_t level = 0;
  while (level < ma.uses.size() && level < mb.uses.size() && same(ma.uses[level], mb.uses[level])) ++level;
  const Module& later = level < mb.uses.size() ? mb : ma;  // the one with a use of its own at that level
  if (level < later.uses.size() && later.uses[level].known()) {
    const Module& other = &later == &mb ? ma : mb;
    std::string where = message + "; '" + later.name + "' is written at " + later.loc.str() +
                        " in a body part used here";
    if (level < other.uses.size() && other.uses[level].known())
      where += ", '" + other.name + "' comes from the use at " + other.uses[level].str();
    else if (other.loc.known())
      where += ", '" + other.name + "' is written at " + other.loc.str();
    throw ValidationError(later.uses[level], where);
  }
  // Inside one copy of a part: at the module, and where that copy is used.
  if (!mb.uses.empty() && mb.uses.back().known())
    throw ValidationError(loc, message + " (in the body part used at " + mb.uses.back().str() + ")");
  throw ValidationError(loc, message);
}

// ---------------------------------------------------------------------------------------

SweepReport sweep_hinges(const RobotSpec& robot, const PlacementOptions& placement_options,
                         const SweepOptions& options) {
  if (options.samples < 2)
    throw std::invalid_argument("sweep_hinges: expected at least 2 samples, got " + std::to_string(options.samples));
  if (!(options.angle_limit_deg > 0 && options.angle_limit_deg <= 180))
    throw std::invalid_argument("sweep_hinges: expected an angle limit in (0, 180] degrees, got " +
                                std::to_string(options.angle_limit_deg));
  ValidationOptions vopt = options.validation;
  vopt.stop_at_first = false;

  SweepReport out;
  std::vector<double> angles_rad(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) angles_rad[i] = robot[i].params.init_angle_deg * kPi / 180;
  Validator validator(PairSearch::Broadphase);

  for (std::size_t i = 0; i < robot.size(); ++i) {
    const HingeParams& p = robot[i].params;
    if (!p.is_jointed()) continue;
    double lo_dev = std::abs(p.lo_stop_deg), hi_dev = std::abs(p.hi_stop_deg);
    if (p.powered && options.powered_amplitude_only) {
      lo_dev = std::min(lo_dev, std::abs(p.amplitude_deg));
      hi_dev = std::min(hi_dev, std::abs(p.amplitude_deg));
    }
    HingeSweep sweep;
    sweep.module = static_cast<int>(i);
    sweep.lo_deg = std::clamp(p.init_angle_deg - lo_dev, -options.angle_limit_deg, options.angle_limit_deg);
    sweep.hi_deg = std::clamp(p.init_angle_deg + hi_dev, -options.angle_limit_deg, options.angle_limit_deg);
    for (int k = 0; k < options.samples; ++k) {
      const double t = static_cast<double>(k) / (options.samples - 1);
      const double angle_deg = k + 1 == options.samples ? sweep.hi_deg : sweep.lo_deg + t * (sweep.hi_deg - sweep.lo_deg);
      sweep.angles_deg.push_back(angle_deg);
      std::vector<double> angles = angles_rad;
      angles[i] = angle_deg * kPi / 180;
      const ValidationReport r = validator.validate(place(robot, placement_options, angles), vopt);
      for (const auto& [a, b] : r.intersections) {
        double depth = 0.0;
        for (const auto& c : r.cube_intersections)
          if (c.module_a == a && c.module_b == b) depth = std::max(depth, c.depth_m);
        sweep.collisions.push_back({angle_deg, a, b, depth});
      }
    }
    if (!sweep.collisions.empty()) out.collision_free = false;
    out.hinges.push_back(std::move(sweep));
  }
  return out;
}

}  // namespace adam
