// Physical behaviour of the ODE simulation (docs/simulation.md). Tolerances
// come from physics (a model the hinge must obey, a size of the robot), not from runs.
#include "adam/simulation.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "adam/script.hpp"
#include "test_robots.hpp"

namespace adam {
namespace {

using test::mod;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

HingeParams powered(double amplitude_deg, double frequency_hz, double phase_deg, double stop_deg = 90,
                    double fmax = 100) {
  HingeParams p;
  p.powered = true;
  p.lo_stop_deg = p.hi_stop_deg = stop_deg;
  p.fmax = fmax;
  p.amplitude_deg = amplitude_deg;
  p.frequency_hz = frequency_hz;
  p.phase_deg = phase_deg;
  return p;
}

/// Moves a placement as a whole by dz (m).
Placement lifted(Placement p, double dz) {
  for (auto& f : p.module_frames) f.position.z() += dz;
  for (auto& c : p.cubes) c.position.z() += dz;
  return p;
}

/// Relative hinge angle q of module i from the simulated cube poses (cube 1 in cube 0's frame).
double geometric_angle(const Simulation& sim, std::size_t i) {
  const Eigen::Matrix3d rel = sim.cube_pose(i, 0).rotation.transpose() * sim.cube_pose(i, 1).rotation;
  return std::atan2(rel(2, 0), rel(0, 0));
}

TEST(Simulation, MergesRigidlyJoinedCubesIntoBodies) {
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0), mod("Hc", 1), mod("Hd", 1, 5)};
  ms[1].params = powered(20, 1, 0);  // Hb: two bodies meet at its hinge
  ms[2].params.soft = true;          // Hc: elastic, so its cube 1 is a body of its own
  ms[2].params.spring = 10;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  Simulation sim(robot, place(robot));
  // Ha + Hb cube 0 | Hb cube 1 + Hc cube 0 + Hd (attached at P5 of Hb, rigid) | Hc cube 1.
  EXPECT_EQ(sim.body_count(), 3);
  EXPECT_EQ(sim.joint_count(), 2);
  const auto hb = static_cast<std::size_t>(robot.find("Hb")), hc = static_cast<std::size_t>(robot.find("Hc")),
             hd = static_cast<std::size_t>(robot.find("Hd"));
  EXPECT_EQ(sim.body_of_cube(0, 0), sim.body_of_cube(0, 1));
  EXPECT_EQ(sim.body_of_cube(0, 1), sim.body_of_cube(hb, 0));
  EXPECT_NE(sim.body_of_cube(hb, 0), sim.body_of_cube(hb, 1));
  EXPECT_EQ(sim.body_of_cube(hb, 1), sim.body_of_cube(hc, 0));
  EXPECT_EQ(sim.body_of_cube(hb, 1), sim.body_of_cube(hd, 0));
  EXPECT_EQ(sim.body_of_cube(hd, 0), sim.body_of_cube(hd, 1));
  EXPECT_NE(sim.body_of_cube(hc, 0), sim.body_of_cube(hc, 1));
}

TEST(Simulation, CombinedMassFallsFreelyWithGravity) {
  // Before it reaches the ground an L of rigid cubes falls as one body: z(t) = z0 - g t^2 / 2.
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0, 5)});
  const Placement pl = lifted(place(robot), 10.0);
  Simulation sim(robot, pl);
  ASSERT_EQ(sim.body_count(), 1);
  const double z0 = sim.head_position().z();
  sim.run(1.0);
  EXPECT_NEAR(z0 - sim.head_position().z(), 0.5 * 9.81 * 1.0 * 1.0, 0.1);  // explicit Euler: g dt t / 2 = 0.05 m
  EXPECT_NEAR(sim.head_position().x(), 0.0, 1e-9);
}

TEST(Simulation, HingeAngleSignAgreesWithPlacement) {
  // Powered hinges in a chain: after a while, placing the robot at the simulated angles must
  // reproduce the simulated cube poses (relative to the head's cube 0).
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0), mod("Hc", 1)};
  ms[0].params = powered(40, 0.5, 0);
  ms[1].params = powered(30, 0.5, 90);
  ms[1].params.init_angle_deg = 20;
  ms[2].params = powered(50, 0.5, 180);
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SimulationOptions opt = default_simulation_options();
  opt.gravity_mps2 = 0;
  Simulation sim(robot, place(robot), opt);
  sim.run(0.7);
  std::vector<double> angles;
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const double q = robot[i].params.init_angle_deg * kDeg + sim.hinge_angle_rad(i);
    EXPECT_NEAR(geometric_angle(sim, i), q, 1e-4) << robot[i].name;
    angles.push_back(q);
  }
  EXPECT_GT(sim.hinge_angle_rad(0), 0.2);  // positive target: the front of Ha's cube 1 went up
  PlacementOptions po;
  po.rest_on_ground = false;
  const Placement pl = place(robot, po, angles);
  const Pose to_sim = sim.cube_pose(0, 0) * pl.cube(0, 0).inverse();
  for (std::size_t i = 0; i < robot.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const Pose expect = to_sim * pl.cube(i, k);
      const Pose got = sim.cube_pose(i, k);
      EXPECT_LT((expect.position - got.position).norm(), 1e-3) << robot[i].name << " cube " << k;
      EXPECT_LT((expect.rotation - got.rotation).norm(), 1e-3) << robot[i].name << " cube " << k;
    }
}

TEST(Simulation, PositiveHingeAngleLiftsTheFrontOfCubeOne) {
  std::vector<Module> ms = {mod("Ha")};
  ms[0].params = powered(30, 0.25, 0);
  const RobotSpec robot = RobotSpec::from_modules(ms);
  Simulation sim(robot, place(robot));  // on the ground, with gravity
  sim.run(1.0);                         // the target rises to +30 degrees
  EXPECT_GT(sim.hinge_angle_rad(0), 10 * kDeg);
  // Seen from cube 0, cube 1's centre has moved towards the module's +z (up).
  const Pose c0 = sim.cube_pose(0, 0), c1 = sim.cube_pose(0, 1);
  const Eigen::Vector3d rel = c0.rotation.transpose() * (c1.position - c0.position);
  EXPECT_NEAR(rel.z(), 0.5 * std::sin(sim.hinge_angle_rad(0)), 1e-3);
  EXPECT_GT(rel.z(), 0.05);
}

TEST(Simulation, PoweredHingeFollowsFirstOrderMotorLaw) {
  // Without load the motor enforces dq/dt = alpha (target - q) each step, so the angle obeys
  // q[k+1] = q[k] + dt alpha (target(t_k) - q[k]).
  std::vector<Module> ms = {mod("Ha")};
  ms[0].params = powered(40, 1.0, 30);
  ms[0].params.init_angle_deg = -15;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SimulationOptions opt = default_simulation_options();
  opt.gravity_mps2 = 0;
  opt.max_motor_speed_rad_s = std::numeric_limits<double>::infinity();  // the law itself; the limit: fidelity_test
  Placement in_the_air = place(robot);  // no ground contact (its correction would load the motor)
  for (Pose& p : in_the_air.module_frames) p.position.z() += 2;
  for (Pose& p : in_the_air.cubes) p.position.z() += 2;
  Simulation sim(robot, in_the_air, opt);
  double q = 0, max_err = 0, max_track = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * opt.dt_s;
    const double target = 40 * kDeg * std::sin(2 * kPi * t + 30 * kDeg);
    q += opt.dt_s * opt.motor_gain_per_s * (target - q);
    ASSERT_TRUE(sim.step());
    max_err = std::max(max_err, std::fabs(sim.hinge_angle_rad(0) - q));
    if (t > 1.0) max_track = std::max(max_track, std::fabs(sim.hinge_angle_rad(0) - sim.hinge_target_rad(0)));
  }
  EXPECT_LT(max_err, 1e-3);
  // First-order lag at 1 Hz: |1 - 1/(1 + i w/alpha)| * A = A w / sqrt(alpha^2 + w^2).
  const double w = 2 * kPi, a = opt.motor_gain_per_s;
  EXPECT_LT(max_track, 40 * kDeg * w / std::sqrt(a * a + w * w) + 2 * kDeg);
}

TEST(Simulation, PoweredHingeStaysWithinItsStops) {
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0)};
  ms[0].params = powered(90, 0.5, 0, /*stop_deg=*/30);
  ms[0].params.init_angle_deg = 10;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  Simulation sim(robot, place(robot));
  double lo = 0, hi = 0;
  while (sim.time_s() < 4.0 && sim.step()) {
    lo = std::min(lo, sim.hinge_angle_rad(0));
    hi = std::max(hi, sim.hinge_angle_rad(0));
    EXPECT_LE(std::fabs(sim.hinge_target_rad(0)), 30 * kDeg + 1e-12);
  }
  ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
  EXPECT_GT(hi, 25 * kDeg);
  EXPECT_LT(lo, -25 * kDeg);
  EXPECT_LT(hi, 30 * kDeg + 2 * kDeg);
  EXPECT_GT(lo, -30 * kDeg - 2 * kDeg);
}

TEST(Simulation, MotorEnergyCoversTheLiftAndIsBoundedByFmaxTimesTravel) {
  // Hb lifts its cube 1 (1 kg, centre 0.5 m from the axis) off the ground, slowly: the motor
  // must supply at least the potential energy m g r sin(q), and |tau| <= Fmax bounds the work.
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0)};
  ms[1].params = powered(60, 0.25, 0, 90, /*fmax=*/20);
  const RobotSpec robot = RobotSpec::from_modules(ms);
  Simulation sim(robot, place(robot));
  double travel = 0, prev = 0;  // integral of |dq/dt| dt
  while (sim.time_s() < 1.0 && sim.step()) {
    travel += std::fabs(sim.hinge_angle_rad(1) - prev);
    prev = sim.hinge_angle_rad(1);
  }
  ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
  const double q = sim.hinge_angle_rad(1);
  ASSERT_GT(q, 40 * kDeg);
  EXPECT_GT(sim.energy_j(), 1.0 * 9.81 * 0.5 * std::sin(q));
  EXPECT_LE(sim.energy_j(), 20 * travel * 1.05);
}

TEST(Simulation, ElasticHingeDroppedFromAHeightOscillatesAndDamps) {
  // A T: a rigid base Ha and, standing on its top face, Hb whose elastic hinge holds cube 1
  // leaning 30 degrees. In free fall nothing loads the spring; the landing does, and the top
  // cube then rings at w = sqrt((k - m g r cos 30) / I), decaying at c / (2 I).
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0, 5)};
  ms[1].params.soft = true;
  ms[1].params.spring = 100;
  ms[1].params.damping = 0.5;
  ms[1].params.init_angle_deg = 30;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  SimulationOptions opt = default_simulation_options();
  Simulation sim(robot, lifted(place(robot), 1.0), opt);
  std::vector<double> t, q;
  while (sim.time_s() < 4.0 && sim.step()) {
    t.push_back(sim.time_s());
    q.push_back(sim.hinge_angle_rad(1));
  }
  ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
  EXPECT_LT(std::fabs(q[30]), 1e-3);  // 0.3 s of free fall: the spring is not loaded
  // Static deflection: gravity torque on cube 1 (m g r sin 30) against the spring.
  const double m = 1, g = 9.81, r = 0.5, k = 100, c = 0.5;
  const double inertia = m * (1.0 / 6.0 + r * r);  // cube about an edge-midline axis through a face
  const double q_static = q.back();
  EXPECT_NEAR(std::fabs(q_static), m * g * r * std::sin(30 * kDeg) / (k - m * g * r * std::cos(30 * kDeg)), 0.01);
  // Peaks of |q - q_static| after the landing, and zero crossings.
  std::vector<double> peak_t, peak_a, cross_t;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    const double a = std::fabs(q[i] - q_static), b = std::fabs(q[i - 1] - q_static), d = std::fabs(q[i + 1] - q_static);
    if (a > b && a >= d && a > 2e-3) {
      peak_t.push_back(t[i]);
      peak_a.push_back(a);
    }
    if ((q[i] - q_static) * (q[i - 1] - q_static) < 0 && a + b > 1e-3) cross_t.push_back(t[i]);
  }
  ASSERT_GE(cross_t.size(), 6u) << "it must oscillate";
  const double period = 2 * (cross_t[5] - cross_t[1]) / 4;
  const double w = std::sqrt((k - m * g * r * std::cos(30 * kDeg)) / inertia);
  EXPECT_NEAR(period, 2 * kPi / w, 0.1 * 2 * kPi / w);
  // Damped: the amplitude decays at least as fast as the viscous law predicts (contacts with
  // the base and numerical damping only add to it), and it has rung down by the end.
  ASSERT_GE(peak_a.size(), 4u);
  const double predicted = peak_a[0] * std::exp(-c / (2 * inertia) * (peak_t.back() - peak_t[0]));
  EXPECT_LT(peak_a.back(), predicted * 1.1);
  EXPECT_LT(peak_a.back(), 0.5 * peak_a[0]);
}

TEST(Simulation, RigidRobotFallsSettlesAndDoesNotSlide) {
  std::vector<Module> ms = {mod("Ha"), mod("Hb", 0), mod("Hc", 1, 5)};
  ms[1].params.init_angle_deg = 30;
  const RobotSpec robot = RobotSpec::from_modules(ms);
  Simulation sim(robot, lifted(place(robot), 1.5));
  ASSERT_EQ(sim.body_count(), 1);
  const double z_start = sim.head_position().z();
  sim.run(2.0);
  ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
  EXPECT_LT(sim.head_position().z(), z_start - 1.0);  // it fell
  const Eigen::Vector3d settled = sim.head_position();
  sim.run(4.0);
  ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
  EXPECT_LT(sim.body_velocity(0).norm(), 1e-2);                   // at rest
  EXPECT_LT((sim.head_position() - settled).head<2>().norm(), 1e-3);  // no sliding
  // Resting on the plane, not sunk into it: lowest corner within a few mm of z = 0.
  double lowest = 1e9;
  for (std::size_t i = 0; i < robot.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const Pose c = sim.cube_pose(i, k);
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d local((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5, (corner & 4) ? 0.5 : -0.5);
        lowest = std::min(lowest, c.apply(local).z());
      }
    }
  EXPECT_NEAR(lowest, 0.0, 5e-3);
}

TEST(Simulation, ReducedGroundContactsHoldARestingRobotAsTheFullSetDoes) {
  // Rigid robots dropped from 1 cm (the trials' drop is up to 2 cm): a flat chain of 6 cubes
  // (one body, 24 corner contacts with the full set) and the folded L of the test above. With
  // each body's set cut to the 4 points that span its support, each comes to rest as the full
  // set holds it: at rest, not drifting, not sunk. Its height matches the full set's within
  // 1e-4 m (a soft contact sinks weight / (4 erp / (cfm dt)), below 1e-5 m here); across, the
  // full set itself slides about a millimetre on landing (its 24 redundant contacts share the
  // impact unevenly), so the two agree within 1 % of an edge and the reduced set slides less
  // than a millimetre.
  std::vector<Module> flat = {mod("Ha"), mod("Hb", 0), mod("Hc", 1)};
  std::vector<Module> folded = {mod("Ha"), mod("Hb", 0), mod("Hc", 1, 5)};
  folded[1].params.init_angle_deg = 30;
  for (const std::vector<Module>* ms : {&flat, &folded}) {
    const RobotSpec robot = RobotSpec::from_modules(*ms);
    Eigen::Vector3d rest[2];
    for (int reduce = 0; reduce < 2; ++reduce) {
      SimulationOptions o = default_simulation_options();
      o.reduce_ground_contacts = reduce == 1;
      Simulation sim(robot, lifted(place(robot), 0.01), o);
      ASSERT_EQ(sim.body_count(), 1);
      const Eigen::Vector3d start = sim.head_position();
      sim.run(2.0);
      ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
      const Eigen::Vector3d settled = sim.head_position();
      sim.run(6.0);
      ASSERT_TRUE(sim.valid()) << sim.invalid_reason();
      if (reduce) {
        EXPECT_LE(sim.contact_count(), 4);
        EXPECT_LT((sim.head_position() - start).head<2>().norm(), 1e-3);  // no slide on landing
      } else if (ms == &flat) {
        EXPECT_EQ(sim.contact_count(), 24);
      }
      EXPECT_LT(sim.body_velocity(0).norm(), 1e-2);             // at rest
      EXPECT_LT((sim.head_position() - settled).norm(), 1e-3);  // no drift, no sinking
      double lowest = 1e9;
      for (std::size_t i = 0; i < robot.size(); ++i)
        for (int k = 0; k < 2; ++k)
          for (int corner = 0; corner < 8; ++corner) {
            const Eigen::Vector3d local((corner & 1) ? 0.5 : -0.5, (corner & 2) ? 0.5 : -0.5, (corner & 4) ? 0.5 : -0.5);
            lowest = std::min(lowest, sim.cube_pose(i, k).apply(local).z());
          }
      EXPECT_NEAR(lowest, 0.0, 5e-3);
      rest[reduce] = sim.head_position();
    }
    EXPECT_NEAR(rest[1].z(), rest[0].z(), 1e-4);
    EXPECT_LT((rest[1] - rest[0]).head<2>().norm(), 1e-2) << rest[0].transpose() << " / " << rest[1].transpose();
  }
}

TEST(Simulation, ContactsWithThePlaneAndBetweenBodiesNotJoinedByAHinge) {
  // A chain of three free hinges (elastic, k = c = 0): bodies B0..B3, a hinge between each
  // neighbour pair. Neighbours touch face to face across every hinge, so only the exclusion of
  // jointed pairs keeps them from colliding.
  auto chain = [](double fold_deg) {
    std::vector<Module> ms = {mod("Ha"), mod("Hb", 0), mod("Hc", 1)};
    for (Module& m : ms) m.params.soft = true;
    ms[1].params.init_angle_deg = ms[2].params.init_angle_deg = fold_deg;
    return RobotSpec::from_modules(ms);
  };
  {
    const RobotSpec straight = chain(0);
    Simulation air(straight, lifted(place(straight), 10.0));
    ASSERT_EQ(air.body_count(), 4);
    ASSERT_TRUE(air.step());
    EXPECT_EQ(air.contact_count(), 0);  // in the air, only jointed neighbours touch
    Simulation ground(straight, place(straight));
    ASSERT_TRUE(ground.step());
    EXPECT_GT(ground.contact_count(), 0);  // lying on the plane
  }
  // Folded by 150 degrees at two hinges: B0 overlaps B2 (not jointed); still in the air.
  // The overlap is pushed apart from nothing, so the energy guard is off for this test.
  const RobotSpec folded = chain(150);
  SimulationOptions no_guard = default_simulation_options();
  no_guard.max_energy_gain = std::numeric_limits<double>::infinity();
  Simulation sim(folded, lifted(place(folded), 10.0), no_guard);
  ASSERT_TRUE(sim.step());
  EXPECT_GT(sim.contact_count(), 0);
}

TEST(Simulation, WormWithTravellingWaveMovesForward) {
  const RobotSpec worm = test::data_robot("worm.adam");
  const SimResult r = simulate(worm);  // 10 s
  ASSERT_TRUE(r.valid) << r.reason;
  // Clear margin: more than the length of two modules (4 m), mostly along its body axis.
  EXPECT_GT(r.fitness, 4.0);
  EXPECT_GT(std::fabs(r.head_end[0] - r.head_start[0]), 3 * std::fabs(r.head_end[1] - r.head_start[1]));
  // The same worm without the wave (all phases equal) has nothing to push it one way.
  RobotSpec still = worm;
  for (std::size_t i = 0; i < still.size(); ++i) still.params(i).phase_deg = 0;
  const SimResult s = simulate(still);
  ASSERT_TRUE(s.valid) << s.reason;
  EXPECT_LT(s.fitness, 0.5 * r.fitness);
}

TEST(Simulation, QuadrupedWithEqualPhasesDoesPushUps) {
  const RobotSpec quad = test::data_robot("quadruped.adam");
  PlacementOptions po;
  Simulation sim(quad, place(quad, po));
  double z_min = 1e9, z_max = -1e9;
  while (sim.time_s() < 10.0 && sim.step()) {
    z_min = std::min(z_min, sim.head_position().z());
    z_max = std::max(z_max, sim.head_position().z());
  }
  const SimResult r = sim.result();
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_GT(z_max - z_min, 1.0);  // up and down: push-ups
  // It does not walk: the head ends within one module length (2 s) of where it started.
  EXPECT_LT(r.fitness, 2.0);
}

TEST(Simulation, GuardFlagsNonFiniteStateWithoutThrowing) {
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha"), mod("Hb", 0)});
  SimulationOptions opt = default_simulation_options();
  opt.gravity_mps2 = 1e308;  // overflows to infinity within a few steps
  opt.max_speed_mps = opt.max_angular_speed_rad_s = opt.max_accel_mps2 = std::numeric_limits<double>::infinity();
  Simulation sim(robot, lifted(place(robot), 5.0), opt);
  SimResult r;
  ASSERT_NO_THROW(r = sim.run(1.0));
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos) << r.reason;
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_LT(r.steps, 100);
  EXPECT_FALSE(sim.step());  // stays invalid, takes no more steps
  EXPECT_EQ(sim.steps(), r.steps);
}

TEST(Simulation, GuardFlagsSpeedBeyondTheBound) {
  const RobotSpec robot = RobotSpec::from_modules({mod("Ha")});
  SimulationOptions opt = default_simulation_options();
  opt.max_speed_mps = 2.0;  // a free fall from 5 m reaches ~9.9 m/s
  Simulation sim(robot, lifted(place(robot), 5.0), opt);
  const SimResult r = sim.run(2.0);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("speed"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.time_s, 2.0 / 9.81, 0.02);  // flagged when v passes 2 m/s
}

TEST(Simulation, RejectsParametersOdeWouldIgnore) {
  std::vector<Module> ms = {mod("Ha")};
  ms[0].params = powered(10, 1, 0, /*stop_deg=*/180);  // ODE ignores stops outside (-pi, pi)
  const RobotSpec robot = RobotSpec::from_modules(ms);
  EXPECT_THROW(Simulation(robot, place(robot)), std::invalid_argument);
  ms[0].params = powered(10, 1, 0, 60, /*fmax=*/-1);  // ODE ignores a negative FMax
  const RobotSpec neg = RobotSpec::from_modules(ms);
  try {
    Simulation s(neg, place(neg));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Fmax: expected a finite torque >= 0, got -1"), std::string::npos) << e.what();
  }
  const SimResult r = simulate(neg);  // never throws
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.reason.find("Fmax"), std::string::npos);
  SimulationOptions bad = default_simulation_options();
  bad.dt_s = 0;
  EXPECT_EQ(check_options(bad), "dt_s: expected a step in (0, 1] s, got 0");
}

TEST(Simulation, RecordsTrajectoryAtTheRequestedRate) {
  const RobotSpec worm = test::data_robot("worm.adam");
  SimulationOptions opt = default_simulation_options();
  opt.record_rate_hz = 20;
  Simulation sim(worm, place(worm), opt);
  sim.run(1.0);
  const Trajectory& tr = sim.trajectory();
  ASSERT_EQ(tr.frames.size(), 21u);  // t = 0, 0.05, ..., 1.0
  EXPECT_NEAR(tr.times_s[10], 0.5, 1e-9);
  EXPECT_EQ(tr.frames[0].size(), static_cast<std::size_t>(sim.body_count()));
  EXPECT_EQ(tr.body_cubes.size(), static_cast<std::size_t>(sim.body_count()));
  const std::string path = testing::TempDir() + "/adam_traj_" + std::to_string(::getpid()) + ".json";
  write_trajectory_json(tr, path);
  std::FILE* f = std::fopen(path.c_str(), "r");
  const bool written = f != nullptr;
  if (f) std::fclose(f);
  std::remove(path.c_str());
  EXPECT_TRUE(written) << path;
}

}  // namespace
}  // namespace adam
