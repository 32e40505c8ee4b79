#include "adam/protocol.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "adam/evolution_run.hpp"
#include "adam/fitness.hpp"
#include "adam/source_location.hpp"

namespace adam {

std::string default_fitness(const SimulationOptions& o) { return o.target_distance_m > 0 ? "progress" : "distance"; }

std::string protocol_comment(const std::string& fitness, const SimulationOptions& options) {
  const nlohmann::json j = {{"fitness", fitness},
                            {"simulation", nlohmann::json::parse(simulation_options_to_json(options))}};
  return std::string(kProtocolComment) + j.dump() + "\n";
}

std::optional<RecordedProtocol> read_protocol(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::size_t at = line.find_first_not_of(" \t");
    if (at == std::string::npos || line.compare(at, std::char_traits<char>::length(kProtocolComment), kProtocolComment) != 0)
      continue;
    const std::size_t start = at + std::char_traits<char>::length(kProtocolComment);
    const auto fail = [&](const std::string& why, std::size_t column) {
      throw ParseError({name, n, static_cast<int>(column) + 1}, "protocol comment: " + why);
    };
    RecordedProtocol p;
    p.line = n;
    try {
      const nlohmann::json j = nlohmann::json::parse(line.substr(start));
      if (!j.is_object() || !j.contains("fitness") || !j.contains("simulation"))
        fail("expected a JSON object with \"fitness\" and \"simulation\"", start);
      p.fitness = j.at("fitness").get<std::string>();
      find_fitness(p.fitness);  // a name this build knows
      p.simulation = simulation_options_from_json(j.at("simulation").dump());
      if (const std::string e = check_options(p.simulation); !e.empty()) fail(e, start);
    } catch (const nlohmann::json::parse_error& e) {
      fail(std::string("not JSON (") + e.what() + ")", start + (e.byte > 0 ? e.byte - 1 : 0));
    } catch (const nlohmann::json::exception& e) {
      fail(e.what(), start);
    } catch (const std::invalid_argument& e) {
      fail(e.what(), start);
    }
    return p;
  }
  return std::nullopt;
}

}  // namespace adam
