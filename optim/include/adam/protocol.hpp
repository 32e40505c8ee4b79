// The protocol that scored a robot, recorded in the robot's own file (docs/cli.md, "A robot
// file carries its protocol"). A robot that adam evolve or adam optimize writes begins with
// comments; one of them is
//
//   // protocol: {"fitness": "distance", "simulation": {...}}
//
// one line of JSON: the fitness function and every simulation option (settings.json's
// "simulation" object), so that `adam fidelity FILE` and `adam simulate FILE` score the robot
// as the run did without being told its options again.
#pragma once

#include <optional>
#include <string>

#include "adam/simulation.hpp"

namespace adam {

/// The start of the comment that records a protocol.
inline constexpr const char* kProtocolComment = "// protocol: ";

/// A protocol read from a robot file.
struct RecordedProtocol {
  std::string fitness;            ///< a name of fitness_functions()
  SimulationOptions simulation;   ///< every option the file records
  int line = 0;                   ///< the comment's line in the file (1-based)
};

/// The fitness a task is scored by unless told otherwise: progress towards the targets when
/// there are targets, else distance.
std::string default_fitness(const SimulationOptions& options);

/// The comment line (with its newline) that records `fitness` and `options`.
std::string protocol_comment(const std::string& fitness, const SimulationOptions& options);

/// The first protocol comment of `text` (a script; `name` is its name in messages), or none.
/// A comment that cannot be read throws ParseError at its place ("best.adam:3:14: protocol
/// comment: ...").
std::optional<RecordedProtocol> read_protocol(const std::string& text, const std::string& name);

}  // namespace adam
