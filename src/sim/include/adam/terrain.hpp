// Terrains (docs/simulation.md, "Terrains"): the ground of a trial as a grid of heights that
// ODE's heightfield and MuJoCo's hfield both collide with, drawn from the trial's own seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adam/simulation.hpp"

namespace adam {

/// "flat", "rough:H", "steps:H" (H > 0 in cube sizes); parse_terrain throws
/// std::invalid_argument naming what is wrong.
std::string terrain_name(TerrainKind kind, double height_m);
void parse_terrain(const std::string& text, TerrainKind& kind, double& height_m);

/// A square grid of ground heights centred on the origin (the head's start): sample (ix, iy)
/// lies at x = -half + ix * spacing, y = -half + iy * spacing, and every height is in
/// [-depth, 0], so a robot placed resting on z = 0 never starts inside the ground.
struct Terrain {
  TerrainKind kind = TerrainKind::Flat;
  int samples = 0;           ///< per side (0 for flat)
  double spacing_m = 0;      ///< between neighbouring samples
  double half_extent_m = 0;  ///< (samples - 1) * spacing / 2
  double depth_m = 0;        ///< the lowest possible height is -depth
  std::vector<double> z;     ///< [iy * samples + ix] (m)

  bool flat() const { return kind == TerrainKind::Flat; }
  double sample(int ix, int iy) const { return z[static_cast<std::size_t>(iy) * static_cast<std::size_t>(samples) + static_cast<std::size_t>(ix)]; }
  /// Height under (x, y) (m), linear over the cell's two triangles split along the diagonal
  /// from (ix, iy) to (ix+1, iy+1) (an engine may split the other way: between samples of a
  /// sloping cell they differ); outside the grid, -depth (the fallback floor's level is lower).
  double height_at(double x, double y) const;
};

/// The terrain of a run with `options` and the run's seed (SimulationOptions::rng_seed, the
/// trial's own): flat (no samples) for TerrainKind::Flat. 0.25 cube between samples, 48
/// cubes across.
Terrain make_terrain(const SimulationOptions& options);

/// Copies the terrain's grid into a recording for the replay page (nothing for flat ground).
void record_terrain(Trajectory& trajectory, const Terrain& terrain);

}  // namespace adam
