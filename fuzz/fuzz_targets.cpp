// The fuzz targets (see fuzz_targets.hpp). A property that fails calls fail(), which prints
// what went wrong and aborts: libFuzzer saves the input, the replay test fails.
#include "fuzz_targets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "adam/placement.hpp"
#include "adam/robot_spec.hpp"
#include "adam/script.hpp"
#include "adam/validation.hpp"

namespace adam::fuzz {
namespace {

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "adam fuzz: property violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define ADAM_FUZZ_CHECK(cond, msg)                                                    \
  do {                                                                               \
    if (!(cond)) fail(std::string(#cond) + " (" + __FILE__ + ":" + std::to_string(__LINE__) + "): " + (msg)); \
  } while (0)

/// Discards what it is given but counts it (the parser's --debug trace goes here).
class CountingBuf : public std::streambuf {
 public:
  std::size_t count = 0;

 protected:
  int_type overflow(int_type c) override {
    ++count;
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char*, std::streamsize n) override {
    count += static_cast<std::size_t>(n);
    return n;
  }
};

/// A number for messages, all digits that matter.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// A ParseError must say where: "file:line:column: message", the place inside the text.
void check_error_location(const ParseError& e, std::string_view text, const std::string& file) {
  const std::string what = e.what();
  const SourceLocation& loc = e.location();
  ADAM_FUZZ_CHECK(loc.file == file, "error names file '" + loc.file + "': " + what);
  ADAM_FUZZ_CHECK(what.rfind(loc.str() + ": ", 0) == 0, "message without its place: " + what);
  ADAM_FUZZ_CHECK(!e.message().empty(), "empty message: " + what);
  if (!loc.known()) return;
  const int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  ADAM_FUZZ_CHECK(loc.line >= 1 && loc.line <= lines,
                  "line " + std::to_string(loc.line) + " outside 1.." + std::to_string(lines) + ": " + what);
  ADAM_FUZZ_CHECK(loc.column >= 1 && static_cast<std::size_t>(loc.column) <= text.size() + 1,
                  "column " + std::to_string(loc.column) + " outside the text: " + what);
}

// ---------------------------------------------------------------------------------------
// Placement checks.

double max_abs(const Eigen::Vector3d& v) { return v.cwiseAbs().maxCoeff(); }

void check_placement(const RobotSpec& robot, const Placement& p, const PlacementOptions& options) {
  const std::size_t n = robot.size();
  const double s = options.cube_size_m;
  ADAM_FUZZ_CHECK(p.module_count() == n && p.cubes.size() == 2 * n && p.hinge_angles_rad.size() == n,
                  "placement sizes do not match the robot");
  double lowest = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& f = p.module_frames[i];
    ADAM_FUZZ_CHECK(f.rotation.allFinite() && f.position.allFinite(), "module " + std::to_string(i) + " not finite");
    const double orth = (f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    ADAM_FUZZ_CHECK(orth < 1e-9, "module " + std::to_string(i) + " (depth " + std::to_string(robot.depth(static_cast<int>(i))) + ") frame not orthonormal by " + num(orth));
    ADAM_FUZZ_CHECK(f.rotation.determinant() > 0, "module frame is a reflection");
    for (int k = 0; k < 2; ++k)
      for (const Eigen::Vector3d& c : p.corners(i, k)) lowest = std::min(lowest, c.z());
    const Module& m = robot[i];
    if (m.parent < 0) continue;
    // The child's WITH face sits on the parent's AT face: same centre, opposed normals,
    // reference direction turned by the orientation about the parent's normal.
    const Pose fp = p.module_frames[m.parent] * face_in_module(m.at, p.hinge_angles_rad[m.parent], s);
    const Pose fc = f * face_in_module(m.with, p.hinge_angles_rad[i], s);
    const double scale = std::max({1.0, max_abs(fp.position), max_abs(fc.position)});
    const double tol = 1e-9 * scale * s * (1.0 + robot.depth(static_cast<int>(i)));
    ADAM_FUZZ_CHECK(max_abs(fp.position - fc.position) <= tol + 1e-12 * scale,
                    "module " + m.name + ": WITH face centre is off the parent's AT face");
    const Eigen::Vector3d np = fp.rotation.col(0), up = fp.rotation.col(1);
    ADAM_FUZZ_CHECK(max_abs(fc.rotation.col(0) + np) < 1e-7, "module " + m.name + ": normals not opposed");
    const double a = static_cast<int>(m.orient) * std::numbers::pi / 2;
    const Eigen::Vector3d expected_u = std::cos(a) * up + std::sin(a) * np.cross(up);
    ADAM_FUZZ_CHECK(max_abs(fc.rotation.col(1) - expected_u) < 1e-7,
                    "module " + m.name + ": reference direction does not follow the orientation");
  }
  if (options.rest_on_ground && n > 0)
    ADAM_FUZZ_CHECK(std::abs(lowest) <= 1e-9 * std::max(1.0, std::abs(p.ground_offset_m)) * (1.0 + n),
                    "lowest corner at z = " + num(lowest) + ", expected 0");
}

bool same_report(const ValidationReport& a, const ValidationReport& b) {
  if (a.valid != b.valid || a.intersections != b.intersections ||
      a.cube_intersections.size() != b.cube_intersections.size())
    return false;
  for (std::size_t i = 0; i < a.cube_intersections.size(); ++i) {
    const CubeIntersection &x = a.cube_intersections[i], &y = b.cube_intersections[i];
    if (x.module_a != y.module_a || x.cube_a != y.cube_a || x.module_b != y.module_b || x.cube_b != y.cube_b ||
        x.depth_m != y.depth_m)
      return false;
  }
  return true;
}

std::string describe(const ValidationReport& r) {
  std::string s = r.valid ? "valid" : "invalid";
  s += ", " + std::to_string(r.cube_intersections.size()) + " cube pairs:";
  for (const auto& c : r.cube_intersections)
    s += " (" + std::to_string(c.module_a) + "." + std::to_string(c.cube_a) + "," + std::to_string(c.module_b) +
         "." + std::to_string(c.cube_b) + " d=" + num(c.depth_m) + ")";
  return s;
}

/// Robots up to this size are also validated by the all-pairs reference (n^2 pairs).
constexpr std::size_t kAllPairsMaxModules = 32;
/// Larger robots than this are not validated at all (keeps the fuzzer fast).
constexpr std::size_t kValidateMaxModules = 2000;

void check_validation(const RobotSpec& robot, const PlacementOptions& placement_options) {
  if (robot.empty() || robot.size() > kValidateMaxModules) return;
  const Placement placed = place(robot, placement_options);
  check_placement(robot, placed, placement_options);

  const ValidationReport broad = validate(placed);
  ADAM_FUZZ_CHECK(broad.valid == broad.intersections.empty() && broad.valid == broad.cube_intersections.empty(),
                  "valid flag disagrees with the lists");
  for (const auto& c : broad.cube_intersections) {
    ADAM_FUZZ_CHECK(c.module_a < c.module_b, "pair not ordered");
    ADAM_FUZZ_CHECK(c.depth_m > 1e-6 * placement_options.cube_size_m, "pair listed below the tolerance");
  }
  ValidationOptions first;
  first.stop_at_first = true;
  ADAM_FUZZ_CHECK(validate(placed, first).valid == broad.valid, "stop_at_first changes the verdict");
  if (placement_options.cube_size_m == 1.0 && placement_options.rest_on_ground)
    ADAM_FUZZ_CHECK(same_report(validate(robot), broad), "validate(robot) differs from validate(place(robot))");
  if (robot.size() > kAllPairsMaxModules) return;

  const ValidationReport all = validate_all_pairs(placed);
  ADAM_FUZZ_CHECK(same_report(broad, all), "broadphase: " + describe(broad) + " / all pairs: " + describe(all));

  // A reused Validator (same cube count, new placement) must agree with a fresh one.
  Validator reused;
  (void)reused.validate(placed);
  std::vector<double> angles(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i)
    angles[i] = -robot[i].params.init_angle_deg * std::numbers::pi / 180.0;  // a second, different placement
  const Placement other = place(robot, placement_options, angles);
  check_placement(robot, other, placement_options);
  const ValidationReport again = reused.validate(other);
  const ValidationReport fresh = validate_all_pairs(other);
  ADAM_FUZZ_CHECK(same_report(again, fresh), "reused validator: " + describe(again) + " / fresh: " + describe(fresh));
}

/// Reads bytes one at a time; zeros once they run out.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}
  bool empty() const { return m_pos >= m_size; }
  std::uint8_t byte() { return m_pos < m_size ? m_data[m_pos++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }

 private:
  const std::uint8_t* m_data;
  std::size_t m_size;
  std::size_t m_pos = 0;
};

/// Initial angles that make faces touch exactly, or nearly (degrees).
constexpr double kAngles[16] = {0, 0, 90, -90, 45, -45, 30, -30, 60, -60, 120, -120, 150, -150, 1e-4, -1e-4};

double angle_from(ByteReader& in) {
  const std::uint8_t b = in.byte();
  if (b & 0x80) return -150.0 + 300.0 * in.u16() / 65535.0;  // any angle of the range
  return kAngles[b % 16];
}

/// Grows a robot from bytes: per module a parent, a free AT face, a WITH face, an
/// orientation and an initial angle. Never builds a face carrying two modules.
RobotSpec robot_from_bytes(ByteReader& in, PlacementOptions& placement_options) {
  static constexpr double kSizes[4] = {1.0, 0.1, 0.37, 10.0};
  placement_options.cube_size_m = kSizes[in.byte() % 4];
  std::array<double, 3> orientation{};
  for (double& r : orientation) {
    const std::uint8_t b = in.byte();
    r = (b & 0x80) ? -360.0 + 720.0 * in.u16() / 65535.0 : 15.0 * (b % 48) - 360.0;
  }
  std::vector<Module> modules;
  std::vector<unsigned> used;  // bit f: face f carries a module or is the module's WITH face
  constexpr std::size_t kMaxModules = 40;
  while (!in.empty() && modules.size() < kMaxModules) {
    Module m;
    m.name = "H" + std::to_string(modules.size());
    if (!modules.empty()) {
      const std::uint8_t b = in.byte();
      // Mostly a chain (the previous module), otherwise any earlier module.
      m.parent = (b & 1) ? static_cast<int>(modules.size()) - 1 : (b >> 1) % static_cast<int>(modules.size());
      std::vector<int> free;
      for (int f = 0; f < kFaceCount; ++f)
        if (!(used[m.parent] & (1u << f))) free.push_back(f);
      if (free.empty()) continue;
      const std::uint8_t faces = in.byte();
      m.at = free[(faces & 0x0F) % free.size()];
      m.with = (faces >> 4) % kFaceCount;
      m.orient = static_cast<Orientation>(in.byte() % 4);
      used[m.parent] |= 1u << m.at;
    }
    m.params.init_angle_deg = angle_from(in);
    used.push_back(m.parent >= 0 ? 1u << m.with : 0u);
    modules.push_back(std::move(m));
  }
  if (modules.empty()) return {};
  return RobotSpec::from_modules(std::move(modules), orientation);
}

}  // namespace

int fuzz_parse(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = as_text(data, size);
  const std::string file = "fuzz.adam";
  CountingBuf buf;
  std::ostream trace(&buf);
  ParseOptions options;
  options.trace = &trace;
  ScriptSpec script;
  try {
    script = parse_script(text, file, options);
  } catch (const ParseError& e) {
    check_error_location(e, text, file);
    return 0;
  }
  try {
    const RobotSpec robot = expand(script);
    ADAM_FUZZ_CHECK(!robot.empty(), "a parsed script expanded to no modules");
    for (std::size_t i = 0; i < robot.size(); ++i) {
      ADAM_FUZZ_CHECK(robot.find(robot[i].name) == static_cast<int>(i), "look-up table wrong for " + robot[i].name);
      ADAM_FUZZ_CHECK(check_params(robot[i].params).empty(), "expanded robot has parameters out of range: " +
                                                                 check_params(robot[i].params));
    }
  } catch (const ParseError& e) {
    check_error_location(e, text, file);
  }
  return 0;
}

/// A section's nodes as a sorted list of keys that do not depend on the order in which
/// siblings were written: write_script puts limbs in canonical order (by face) and writes
/// a limb AT P9 as the chain's next module, so only this much of the text survives it.
std::vector<std::string> node_keys(const BodyPartSpec& sec) {
  std::vector<std::string> keys;
  keys.reserve(sec.nodes.size());
  for (const NodeSpec& n : sec.nodes) {
    const std::string parent = n.parent >= 0 ? sec.nodes[static_cast<std::size_t>(n.parent)].name : "";
    keys.push_back(n.name + (n.is_part ? "*" : "") + "<" + parent + "@" + std::to_string(static_cast<int>(n.at)) +
                   "/" + std::to_string(static_cast<int>(n.with)) + "/" + std::to_string(static_cast<int>(n.orient)));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// Whether two sections say the same up to the order of siblings.
bool same_section(const BodyPartSpec& a, const BodyPartSpec& b) {
  return a.name == b.name && a.params == b.params && a.nodes.size() == b.nodes.size() &&
         (a.nodes.empty() || a.nodes[0].name == b.nodes[0].name) && node_keys(a) == node_keys(b);
}

/// parse(write_script(s)) is s up to the canonical order of siblings.
bool same_script(const ScriptSpec& a, const ScriptSpec& b) {
  if (a.head_orientation_deg != b.head_orientation_deg || a.controller != b.controller || a.parts.size() != b.parts.size())
    return false;
  for (std::size_t i = 0; i < a.parts.size(); ++i)
    if (!same_section(a.parts[i], b.parts[i])) return false;
  return same_section(a.main, b.main);
}

/// `step()`, a parse or expansion of `written` (text our writers produced), which must work:
/// a ParseError fails the run with `what`, the error and the text.
template <class Step>
auto must_work(const char* what, const std::string& written, Step step) {
  try {
    return step();
  } catch (const ParseError& e) {
    fail(std::string(what) + ": " + e.what() + "\n--- written:\n" + written);
  }
}

int fuzz_roundtrip(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = as_text(data, size);
  ScriptSpec first;
  try {
    first = parse_script(text, "fuzz.adam");
  } catch (const ParseError&) {
    return 0;
  }
  const std::string written = write_script(first);
  const ScriptSpec second = must_work("write_script's output does not parse", written,
                                      [&] { return parse_script(written, "written.adam"); });
  ADAM_FUZZ_CHECK(same_script(first, second), "parse(write_script(s)) != s up to sibling order\n--- written:\n" + written);
  ADAM_FUZZ_CHECK(write_script(second) == written, "write_script is not a fixed point\n--- written:\n" + written);

  RobotSpec robot;
  try {
    robot = expand(first);
  } catch (const ParseError&) {
    return 0;
  }
  const RobotSpec robot2 = must_work("the written script does not expand", written, [&] { return expand(second); });
  ADAM_FUZZ_CHECK(robot2 == robot, "the written script expands to another robot\n--- written:\n" + written);

  const std::string flat = write_robot(robot);
  const RobotSpec robot3 = must_work("write_robot's output does not parse", flat,
                                     [&] { return parse_robot(flat, "robot.adam"); });
  ADAM_FUZZ_CHECK(robot3 == robot, "parse_robot(write_robot(r)) != r\n--- written:\n" + flat);
  ADAM_FUZZ_CHECK(write_robot(robot3) == flat, "write_robot is not a fixed point\n--- written:\n" + flat);
  return 0;
}

int fuzz_validate(const std::uint8_t* data, std::size_t size) {
  PlacementOptions placement_options;
  RobotSpec robot;
  if (size > 0 && data[0] == 0) {
    ByteReader in(data + 1, size - 1);
    robot = robot_from_bytes(in, placement_options);
  } else {
    try {
      robot = parse_robot(as_text(data, size), "fuzz.adam");
    } catch (const ParseError&) {
      return 0;
    }
  }
  check_validation(robot, placement_options);
  return 0;
}

TargetFn find_target(std::string_view name) {
  if (name == "parse") return &fuzz_parse;
  if (name == "roundtrip") return &fuzz_roundtrip;
  if (name == "validate") return &fuzz_validate;
  return nullptr;
}

}  // namespace adam::fuzz
