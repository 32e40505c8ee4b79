#include "adam/terrain.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "adam/splitmix.hpp"

namespace adam {
namespace {

constexpr double kSpacingCubes = 0.25;   // between samples: a cube spans 4 cells
constexpr double kExtentCubes = 48.0;    // side of the grid
constexpr double kBumpCubes = 1.0;       // rough: lattice of random heights, one cube apart
constexpr double kTerraceCubes = 2.0;    // steps: side of a terrace

/// A uniform number in [0, 1) for lattice point (i, j) of the terrain of `seed`.
double lattice(std::uint64_t seed, long i, long j) {
  return unit_interval(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                                                    static_cast<std::uint64_t>(j))));
}

double smoothstep(double t) { return t * t * (3 - 2 * t); }

}  // namespace

std::string terrain_name(TerrainKind kind, double height_m) {
  if (kind == TerrainKind::Flat) return "flat";
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, height_m).ptr;  // shortest text that reads back exactly
  return std::string(kind == TerrainKind::Rough ? "rough:" : "steps:") + std::string(buf, end);
}

void parse_terrain(const std::string& text, TerrainKind& kind, double& height_m) {
  if (text == "flat") {
    kind = TerrainKind::Flat;
    height_m = 0;
    return;
  }
  const std::size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  if ((name != "rough" && name != "steps") || colon == std::string::npos)
    throw std::invalid_argument("terrain: expected flat, rough:HEIGHT or steps:HEIGHT, got '" + text + "'");
  const std::string number = text.substr(colon + 1);
  double h = 0;
  std::size_t used = 0;
  try {
    h = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != number.size() || !(h > 0 && h <= 10))
    throw std::invalid_argument("terrain " + text + ": expected a height in (0, 10] cube sizes after '" + name +
                                ":', got '" + number + "'");
  kind = name == "rough" ? TerrainKind::Rough : TerrainKind::Steps;
  height_m = h;
}

double Terrain::height_at(double x, double y) const {
  if (flat()) return 0.0;
  const double u = (x + half_extent_m) / spacing_m, v = (y + half_extent_m) / spacing_m;
  if (!(u >= 0 && v >= 0 && u <= samples - 1 && v <= samples - 1)) return -depth_m;
  const int ix = std::min(static_cast<int>(u), samples - 2), iy = std::min(static_cast<int>(v), samples - 2);
  const double fu = u - ix, fv = v - iy;
  const double z00 = sample(ix, iy), z10 = sample(ix + 1, iy), z01 = sample(ix, iy + 1), z11 = sample(ix + 1, iy + 1);
  // The two triangles of the cell, split along the diagonal (0,0)-(1,1).
  return fu >= fv ? z00 + fu * (z10 - z00) + fv * (z11 - z10) : z00 + fv * (z01 - z00) + fu * (z11 - z01);
}

Terrain make_terrain(const SimulationOptions& o) {
  Terrain t;
  t.kind = o.terrain;
  if (o.terrain == TerrainKind::Flat) return t;
  const double s = o.cube_size_m;
  t.spacing_m = kSpacingCubes * s;
  t.samples = static_cast<int>(std::lround(kExtentCubes / kSpacingCubes)) + 1;
  t.half_extent_m = 0.5 * (t.samples - 1) * t.spacing_m;
  t.depth_m = o.terrain_height_m * s;
  const std::uint64_t seed = splitmix64(o.rng_seed ^ 0x7465727261696eull);  // "terrain"
  t.z.resize(static_cast<std::size_t>(t.samples) * static_cast<std::size_t>(t.samples));
  for (int iy = 0; iy < t.samples; ++iy)
    for (int ix = 0; ix < t.samples; ++ix) {
      const double x = -t.half_extent_m + ix * t.spacing_m, y = -t.half_extent_m + iy * t.spacing_m;
      double level = 0;  // in [0, 1]: 0 at z = 0, 1 at -depth
      if (t.kind == TerrainKind::Rough) {
        // Value noise: random heights on a lattice one cube apart, smoothly interpolated.
        const double u = x / (kBumpCubes * s), v = y / (kBumpCubes * s);
        const long i = static_cast<long>(std::floor(u)), j = static_cast<long>(std::floor(v));
        const double fu = smoothstep(u - i), fv = smoothstep(v - j);
        const double a = lattice(seed, i, j), b = lattice(seed, i + 1, j), c = lattice(seed, i, j + 1),
                     d = lattice(seed, i + 1, j + 1);
        level = (1 - fv) * ((1 - fu) * a + fu * b) + fv * ((1 - fu) * c + fu * d);
      } else {
        // Terraces: each square two cubes across at 0, half or the whole depth.
        const long i = static_cast<long>(std::floor(x / (kTerraceCubes * s) + 0.5)),
                   j = static_cast<long>(std::floor(y / (kTerraceCubes * s) + 0.5));
        level = 0.5 * std::floor(3 * lattice(seed, i, j));
      }
      t.z[static_cast<std::size_t>(iy) * static_cast<std::size_t>(t.samples) + static_cast<std::size_t>(ix)] =
          -t.depth_m * level;
    }
  return t;
}

void record_terrain(Trajectory& trajectory, const Terrain& terrain) {
  trajectory.terrain_samples = terrain.samples;
  trajectory.terrain_spacing_m = terrain.spacing_m;
  trajectory.terrain_z = terrain.z;
}

}  // namespace adam
