// The fuzz targets of Adam, as plain functions (docs/reliability.md).
//
// Each function takes one input of arbitrary bytes and checks properties that must hold
// for every input; a violated property aborts with a message on stderr (so libFuzzer,
// the sanitizers and the regression replay all see it as a crash). The same functions are
// linked into the libFuzzer binaries (clang, fuzz/CMakeLists.txt with ADAM_FUZZ=ON) and into
// adam_fuzz_replay, which CTest runs over fuzz/regressions/<target>/ in every build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace adam::fuzz {

/// parse_script (with the --debug trace on) and expand: only ParseError may leave them.
int fuzz_parse(const std::uint8_t* data, std::size_t size);

/// Writer round trip. Whenever parse_script(x) succeeds: parse_script(write_script(s)) == s
/// and write_script is a fixed point; whenever expand succeeds too: the re-parsed script
/// expands to the same robot, parse_robot(write_robot(r)) == r and write_robot is a fixed point.
int fuzz_roundtrip(const std::uint8_t* data, std::size_t size);

/// Placement and validation. A first byte 0x00 selects the byte-driven tree builder (the
/// rest of the bytes grow a robot); anything else is read as a script (a script can never
/// start with NUL). Checks: finite, orthonormal placement; every child's WITH face sits on
/// its parent's AT face with opposed normals; the lowest corner rests on z = 0; the
/// broadphase, the all-pairs reference, a reused Validator and stop_at_first agree.
int fuzz_validate(const std::uint8_t* data, std::size_t size);

/// Looks a target up by name ("parse", "roundtrip", "validate"); nullptr when unknown.
using TargetFn = int (*)(const std::uint8_t*, std::size_t);
TargetFn find_target(std::string_view name);

}  // namespace adam::fuzz
