// The one translation unit that includes CGAL (it compiles slowly).
#include "adam/descriptors.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

namespace adam {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Point2 = Kernel::Point_2;
using Segment2 = Kernel::Segment_2;
using Mesh = CGAL::Surface_mesh<Point3>;

/// Volume and area of the convex hull of the points (zero when they span no volume),
/// measured exactly: the hull's faces are triangulated, and how CGAL splits a face of
/// coplanar corners (a cube's side) into triangles depends on the state of the heap, so sums
/// over its triangles in floating point differed in the last bits from one process to the
/// next (a Python session against `adam check`). In exact arithmetic the volume is one
/// rational number, and each plane's area is |sum of its triangles' cross products| / 2
/// whatever the triangulation; the planes' areas are rounded to double and summed in sorted
/// order, so the figures depend only on the hull.
void hull_3(const std::vector<Point3>& points, double& volume, double& area) {
  using Exact = CGAL::Exact_predicates_exact_constructions_kernel;
  volume = area = 0.0;
  if (points.size() < 4) return;
  Mesh mesh;
  CGAL::convex_hull_3(points.begin(), points.end(), mesh);
  if (mesh.is_empty() || !CGAL::is_closed(mesh) || !CGAL::is_triangle_mesh(mesh)) return;
  const auto exact = [](const Point3& p) { return Exact::Point_3(p.x(), p.y(), p.z()); };
  Exact::FT six_volume = 0;
  std::vector<Exact::Plane_3> planes;
  std::vector<Exact::Vector_3> twice_area;  // [planes] sum of the triangles' cross products
  for (const Mesh::Face_index f : mesh.faces()) {
    std::vector<Exact::Point_3> t;
    for (const Mesh::Vertex_index v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) t.push_back(exact(mesh.point(v)));
    const Exact::Vector_3 a = t[0] - CGAL::ORIGIN, b = t[1] - CGAL::ORIGIN, c = t[2] - CGAL::ORIGIN;
    six_volume += CGAL::determinant(a, b, c);
    const Exact::Plane_3 plane(t[0], t[1], t[2]);
    const Exact::Vector_3 cross = CGAL::cross_product(t[1] - t[0], t[2] - t[0]);
    const auto at = std::find(planes.begin(), planes.end(), plane);
    if (at == planes.end()) {
      planes.push_back(plane);
      twice_area.push_back(cross);
    } else {
      Exact::Vector_3& sum = twice_area[static_cast<std::size_t>(at - planes.begin())];
      sum = sum + cross;
    }
  }
  volume = std::abs(CGAL::to_double(CGAL::exact(six_volume))) / 6.0;
  std::vector<double> areas;
  for (const Exact::Vector_3& v : twice_area) areas.push_back(std::sqrt(CGAL::to_double(CGAL::exact(v.squared_length()))) / 2.0);
  std::sort(areas.begin(), areas.end());
  for (double a : areas) area += a;
}

/// Signed distance from p to the boundary of the convex polygon `hull` (counter-clockwise):
/// positive strictly inside. For one or two vertices, minus the distance to them.
double signed_margin(const std::vector<Point2>& hull, const Point2& p, bool& inside) {
  inside = false;
  if (hull.empty()) return -std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -std::sqrt(CGAL::to_double(CGAL::squared_distance(p, hull[0])));
  double d2 = std::numeric_limits<double>::infinity();
  const std::size_t n = hull.size();
  const std::size_t edges = n == 2 ? 1 : n;
  for (std::size_t i = 0; i < edges; ++i)
    d2 = std::min(d2, CGAL::to_double(CGAL::squared_distance(p, Segment2(hull[i], hull[(i + 1) % n]))));
  const double d = std::sqrt(d2);
  if (n == 2) return -d;
  const auto side = CGAL::bounded_side_2(hull.begin(), hull.end(), p, Kernel());
  if (side == CGAL::ON_BOUNDED_SIDE) {
    inside = d > 0;
    return d;
  }
  return side == CGAL::ON_BOUNDARY ? 0.0 : -d;
}

}  // namespace

Descriptors compute_descriptors(const RobotSpec& robot, const Placement& placement,
                                const DescriptorOptions& options) {
  if (placement.module_count() != robot.size() || placement.cubes.size() != 2 * robot.size())
    throw std::invalid_argument("compute_descriptors: expected a placement of " + std::to_string(robot.size()) +
                                " modules, got " + std::to_string(placement.module_count()));
  if (!(options.cube_mass_kg > 0) || !std::isfinite(options.cube_mass_kg))
    throw std::invalid_argument("compute_descriptors: expected a positive cube mass, got " +
                                std::to_string(options.cube_mass_kg));
  if (!(options.ground_tolerance_rel >= 0))
    throw std::invalid_argument("compute_descriptors: expected a ground tolerance >= 0, got " +
                                std::to_string(options.ground_tolerance_rel));
  Descriptors d;
  const std::size_t n = robot.size();
  d.modules = static_cast<int>(n);
  if (n == 0) return d;
  for (std::size_t i = 1; i < n; ++i)
    if (robot[i].at != kDefaultAtFace) ++d.limbs;
  d.tree_depth = robot.tree_depth();

  std::vector<Point3> corners;
  corners.reserve(16 * n);
  d.bbox_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  d.bbox_max = -d.bbox_min;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 2; ++k) {
      com += placement.cube(i, k).position;
      for (const Eigen::Vector3d& c : placement.corners(i, k)) {
        corners.emplace_back(c.x(), c.y(), c.z());
        d.bbox_min = d.bbox_min.cwiseMin(c);
        d.bbox_max = d.bbox_max.cwiseMax(c);
      }
    }
  d.total_mass_kg = options.cube_mass_kg * static_cast<double>(2 * n);
  d.center_of_mass = com / static_cast<double>(2 * n);  // equal masses: the mean of the centres

  // Touching cubes share corners; exact duplicates only slow the hull down.
  std::vector<Point3> distinct = corners;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  hull_3(distinct, d.hull_volume_m3, d.hull_area_m2);

  const double ground = d.bbox_min.z() + options.ground_tolerance_rel * placement.cube_size_m;
  std::vector<Point2> touching;
  for (const Point3& c : corners)
    if (c.z() <= ground) touching.emplace_back(c.x(), c.y());
  std::vector<Point2> hull;
  CGAL::convex_hull_2(touching.begin(), touching.end(), std::back_inserter(hull));
  for (const Point2& p : hull) d.footprint.emplace_back(p.x(), p.y());
  if (hull.size() >= 3) d.footprint_area_m2 = std::abs(CGAL::to_double(CGAL::polygon_area_2(hull.begin(), hull.end(), Kernel())));
  d.stability_margin_m = signed_margin(hull, Point2(d.center_of_mass.x(), d.center_of_mass.y()), d.com_inside_footprint);
  return d;
}

}  // namespace adam
