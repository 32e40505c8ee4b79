// Terrains (docs/simulation.md, "Terrains"): the grid of heights, its names, and that ODE's
// heightfield and MuJoCo's hfield put the ground where the grid says.
#include "adam/terrain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "adam/mujoco_engine.hpp"
#include "adam/placement.hpp"
#include "adam/script.hpp"
#include "adam/simulation.hpp"

namespace adam {
namespace {

SimulationOptions with_terrain(TerrainKind kind, double h, std::uint64_t seed = 11) {
  SimulationOptions o = default_simulation_options();
  o.terrain = kind;
  o.terrain_height_m = h;
  o.rng_seed = seed;
  return o;
}

TEST(Terrain, NamesReadBack) {
  TerrainKind k;
  double h = -1;
  parse_terrain("flat", k, h);
  EXPECT_EQ(k, TerrainKind::Flat);
  EXPECT_EQ(h, 0.0);
  parse_terrain("rough:0.2", k, h);
  EXPECT_EQ(k, TerrainKind::Rough);
  EXPECT_EQ(h, 0.2);
  EXPECT_EQ(terrain_name(k, h), "rough:0.2");
  parse_terrain("steps:0.30000000000000004", k, h);
  EXPECT_EQ(terrain_name(k, h), "steps:0.30000000000000004");  // exact, not rounded
  for (const char* bad : {"hills:1", "rough", "rough:", "rough:0", "rough:-1", "rough:11", "rough:1x", "steps:abc"})
    EXPECT_THROW(parse_terrain(bad, k, h), std::invalid_argument) << bad;
  try {
    parse_terrain("rough:1x", k, h);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'1x'"), std::string::npos) << e.what();
  }
}

TEST(Terrain, HeightsStayBelowZeroAndFollowTheSeed) {
  for (TerrainKind kind : {TerrainKind::Rough, TerrainKind::Steps}) {
    const Terrain a = make_terrain(with_terrain(kind, 0.4)), b = make_terrain(with_terrain(kind, 0.4));
    const Terrain c = make_terrain(with_terrain(kind, 0.4, 12));
    ASSERT_GT(a.samples, 100);
    EXPECT_EQ(a.z, b.z);
    EXPECT_NE(a.z, c.z);  // another trial, another terrain
    double lo = 0, hi = -1;
    for (double z : a.z) lo = std::min(lo, z), hi = std::max(hi, z);
    EXPECT_GE(lo, -0.4);
    EXPECT_LE(hi, 0.0);
    EXPECT_LT(lo, -0.3);  // the depth is used
    EXPECT_NEAR(a.half_extent_m, 24.0, 1e-12);
  }
  // Terraces are at 0, -H/2 or -H only.
  const Terrain s = make_terrain(with_terrain(TerrainKind::Steps, 0.4));
  for (double z : s.z) EXPECT_TRUE(z == 0.0 || std::fabs(z + 0.2) < 1e-12 || std::fabs(z + 0.4) < 1e-12) << z;
  EXPECT_TRUE(make_terrain(default_simulation_options()).flat());
  EXPECT_EQ(make_terrain(default_simulation_options()).height_at(3, 4), 0.0);
}

TEST(Terrain, HeightAtInterpolatesTheSamples) {
  const Terrain t = make_terrain(with_terrain(TerrainKind::Rough, 0.5));
  const int ix = 100, iy = 80;
  const double x = -t.half_extent_m + ix * t.spacing_m, y = -t.half_extent_m + iy * t.spacing_m;
  EXPECT_NEAR(t.height_at(x, y), t.sample(ix, iy), 1e-12);
  const double mid = t.height_at(x + 0.5 * t.spacing_m, y + 0.5 * t.spacing_m);  // on the diagonal
  EXPECT_NEAR(mid, 0.5 * (t.sample(ix, iy) + t.sample(ix + 1, iy + 1)), 1e-12);
  EXPECT_EQ(t.height_at(1000, 0), -t.depth_m);  // beyond the grid: the fallback floor
}

TEST(Terrain, OptionsAreChecked) {
  SimulationOptions o = with_terrain(TerrainKind::Rough, 0);
  EXPECT_NE(check_options(o).find("terrain_height_m"), std::string::npos);
  o.terrain_height_m = 0.2;
  EXPECT_EQ(check_options(o), "");
}

/// A place (x, y) where the terraces under a box of half sizes rx, ry are all at one level,
/// and the places mirrored in x, in y and swapped are at other levels, so that a flipped or
/// transposed grid in an engine would show.
bool find_spot(const Terrain& t, double rx, double ry, double& x, double& y) {
  for (double cx = -15; cx <= 15; cx += 0.5)
    for (double cy = -15; cy <= 15; cy += 0.5) {
      const double level = t.height_at(cx, cy);
      bool flat = true;
      for (double dx = -rx; dx <= rx && flat; dx += 0.125)
        for (double dy = -ry; dy <= ry && flat; dy += 0.125) flat = t.height_at(cx + dx, cy + dy) == level;
      if (!flat || level == 0.0) continue;
      if (t.height_at(cx, -cy) == level || t.height_at(-cx, cy) == level || t.height_at(cy, cx) == level) continue;
      x = cx;
      y = cy;
      return true;
    }
  return false;
}

/// Drops a one-module robot (two cubes, one rigid body) at (x, y) and returns its lowest
/// cube's centre height after it came to rest.
double resting_height(const SimulationOptions& o, double x, double y) {
  const RobotSpec r = parse_robot("STRUCTURE Ha PARAMETERS");
  Placement pl = place(r);
  for (Pose& p : pl.module_frames) p.position += Eigen::Vector3d(x, y, 0.05);
  for (Pose& p : pl.cubes) p.position += Eigen::Vector3d(x, y, 0.05);
  Simulation sim(r, pl, o);
  EXPECT_TRUE(sim.settle(2.0));
  return std::min(sim.cube_pose(0, 0).position.z(), sim.cube_pose(0, 1).position.z());
}

template <Engine E>
void expect_the_ground_where_the_grid_says() {
  SimulationOptions o = with_terrain(TerrainKind::Steps, 0.4);
  o.engine = E;
  const Terrain t = make_terrain(o);
  double x = 0, y = 0;
  ASSERT_TRUE(find_spot(t, 1.25, 0.75, x, y));  // the two cubes' footprint, 2 x 1, and a margin
  // The robot's two cubes lie along x from the head's origin: centre them on the spot.
  const RobotSpec r = parse_robot("STRUCTURE Ha PARAMETERS");
  const Placement pl = place(r);
  const Eigen::Vector3d mid = 0.5 * (pl.cubes[0].position + pl.cubes[1].position);
  const double z = resting_height(o, x - mid.x(), y - mid.y());
  EXPECT_NEAR(z, t.height_at(x, y) + 0.5, 0.03) << "spot (" << x << ", " << y << ")";
}

TEST(TerrainOde, TheGroundIsWhereTheGridSays) { expect_the_ground_where_the_grid_says<Engine::Ode>(); }
TEST(TerrainMujoco, TheGroundIsWhereTheGridSays) { expect_the_ground_where_the_grid_says<Engine::Mujoco>(); }

TEST(TerrainOde, EachTrialHasItsOwnTerrainAndRunsAreDeterministic) {
  SimulationOptions o = default_simulation_options();
  o.time_s = 3;
  o.terrain = TerrainKind::Rough;
  o.terrain_height_m = 0.3;
  const RobotSpec worm = parse_robot(
      "STRUCTURE Ha Hb Hc\nPARAMETERS\n  H.powered(true, 60, 60, 100, 40, 1, 0)\n"
      "  Hb.powered(true, 60, 60, 100, 40, 1, 90)\n  Hc.powered(true, 60, 60, 100, 40, 1, 180)\n");
  const SimResult a = simulate(worm, o), b = simulate(worm, o);
  ASSERT_TRUE(a.valid) << a.reason;
  EXPECT_EQ(a.state_hash, b.state_hash);
  SimulationOptions flat = o;
  flat.terrain = TerrainKind::Flat;
  EXPECT_NE(simulate(worm, flat).state_hash, a.state_hash);
  o.engine = Engine::Mujoco;
  const SimResult m = simulate(worm, o), n = simulate(worm, o);
  ASSERT_TRUE(m.valid) << m.reason;
  EXPECT_EQ(m.state_hash, n.state_hash);
}

}  // namespace
}  // namespace adam
