// Deterministic random robots for the geometry tests and benchmarks (not part of the API).
//
// SplitMix64 is used instead of <random> distributions, whose output differs between
// standard libraries, so a seed names the same robot everywhere.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/splitmix.hpp"
#include "adam/validation.hpp"

namespace adam::detail {

using SplitMix64 = adam::SplitMix64;

/// Shape of a random robot.
enum class RandomShape {
  Worm,      ///< every module attached to the previous one
  Branched,  ///< every module attached to a uniformly chosen earlier one
};

/// Grows modules in insertion order (parents before children) and keeps track of free faces.
class RandomRobotBuilder {
 public:
  explicit RandomRobotBuilder(std::uint64_t seed) : m_rng(seed) {}

  /// Proposes a random attachment for a new module (parent per `shape`, random free face,
  /// WITH face, orientation) with an initial angle drawn by `angle_deg`. Returns false when
  /// the chosen parent has no free face.
  template <class AngleFn>
  bool propose(RandomShape shape, AngleFn&& angle_deg, Module& out) {
    const int n = static_cast<int>(m_modules.size());
    out = Module{};
    out.name = "H" + std::to_string(n);
    out.params.init_angle_deg = angle_deg(m_rng);
    if (n == 0) return true;
    out.parent = shape == RandomShape::Worm ? n - 1 : m_rng.below(n);
    std::vector<int> free;
    for (int f = 0; f < kFaceCount; ++f)
      if (!(m_used[out.parent] & (1u << f))) free.push_back(f);
    if (free.empty()) return false;
    out.at = free[m_rng.below(static_cast<int>(free.size()))];
    out.with = m_rng.below(kFaceCount);
    out.orient = static_cast<Orientation>(m_rng.below(4));
    return true;
  }

  void accept(const Module& m) {
    if (m.parent >= 0) m_used[m.parent] |= 1u << m.at;
    m_used.push_back(m.parent >= 0 ? 1u << m.with : 0u);
    m_modules.push_back(m);
  }

  RobotSpec robot() const { return RobotSpec::from_modules(m_modules); }
  std::size_t size() const { return m_modules.size(); }
  SplitMix64& rng() { return m_rng; }

 private:
  SplitMix64 m_rng;
  std::vector<Module> m_modules;
  std::vector<unsigned> m_used;  ///< bit f set: face f carries a module (or is the WITH face)
};

/// A random tree of n modules with initial angles uniform in [-max_angle, max_angle]
/// degrees. Not necessarily valid.
inline RobotSpec random_robot(int n, std::uint64_t seed, RandomShape shape, double max_angle_deg) {
  RandomRobotBuilder b(seed);
  auto angle = [&](SplitMix64& rng) { return rng.uniform(-max_angle_deg, max_angle_deg); };
  Module m;
  while (static_cast<int>(b.size()) < n)
    if (b.propose(shape, angle, m)) b.accept(m);
  return b.robot();
}

/// A valid random tree of n modules, grown one module at a time: a proposed attachment is
/// kept only when the robot stays valid. Initial angles are drawn from
/// {0, 0, 0, 90, -90, 30, -45} degrees. Throws std::runtime_error when no valid
/// attachment is found in 1000 proposals.
inline RobotSpec random_valid_robot(int n, std::uint64_t seed, RandomShape shape) {
  static constexpr std::array<double, 7> kAngles{0, 0, 0, 90, -90, 30, -45};
  RandomRobotBuilder b(seed);
  auto angle = [](SplitMix64& rng) { return kAngles[rng.below(static_cast<int>(kAngles.size()))]; };
  Validator validator;
  ValidationOptions first;
  first.stop_at_first = true;
  Module m;
  std::vector<Module> trial;
  while (static_cast<int>(b.size()) < n) {
    int attempts = 0;
    for (;; ++attempts) {
      if (attempts == 1000) throw std::runtime_error("random_valid_robot: no valid attachment found");
      if (!b.propose(shape, angle, m)) continue;
      RandomRobotBuilder copy = b;
      copy.accept(m);
      if (validator.validate(place(copy.robot()), first).valid) break;
    }
    b.accept(m);
  }
  return b.robot();
}

}  // namespace adam::detail
