// The bytes that travel between MPI ranks (docs/mpi.md, "Wire format").
//
// Everything is written little-endian with fixed widths, doubles as their IEEE-754 bit
// patterns, so a value arrives bit for bit on any rank of any machine. Robots travel as
// Adam script text (write_robot), which parse_robot reads back into an equal RobotSpec
// (numbers included: the writer prints the shortest text that reads back exactly). No MPI
// here: the format is tested on its own (tests/mpi/wire_format_test.cpp).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "adam/robot_spec.hpp"
#include "adam/simulation.hpp"

namespace adam::wire {

/// A message body.
using Bytes = std::vector<std::uint8_t>;

/// Thrown when a message is shorter than its contents say or carries an unknown tag.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends fixed-width little-endian values to a byte buffer.
class Writer {
 public:
  void u8(std::uint8_t v) { m_out.push_back(v); }
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v);  ///< the IEEE-754 bits, so NaN payloads and -0.0 survive
  void str(std::string_view s);  ///< u64 length, then the bytes
  void bytes(const Bytes& b);    ///< u64 length, then the bytes
  const Bytes& data() const { return m_out; }
  Bytes take() { return std::move(m_out); }

 private:
  Bytes m_out;
};

/// Reads what Writer wrote; every read past the end throws FormatError.
class Reader {
 public:
  explicit Reader(const Bytes& in) : m_data(in.data()), m_size(in.size()) {}
  Reader(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}
  std::uint8_t u8();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  double f64();
  std::string str();
  Bytes bytes();
  bool at_end() const { return m_pos == m_size; }
  /// Throws FormatError unless everything was read (trailing bytes mean a format mismatch).
  void expect_end() const;

 private:
  const std::uint8_t* need(std::size_t n);
  const std::uint8_t* m_data;
  std::size_t m_size;
  std::size_t m_pos = 0;
};

void put(Writer& w, const SimulationOptions& o);
SimulationOptions get_simulation_options(Reader& r);
void put(Writer& w, const SimResult& s);
SimResult get_sim_result(Reader& r);
/// A robot as its script text (write_robot).
void put(Writer& w, const RobotSpec& robot);
/// Parses the text back; throws ParseError if it is not a robot.
RobotSpec get_robot(Reader& r);

/// An evaluation request: the options, then the robots.
Bytes encode_evaluation(const SimulationOptions& options, const std::vector<RobotSpec>& robots);
/// Reads encode_evaluation's bytes. Throws FormatError or ParseError.
void decode_evaluation(const Bytes& in, SimulationOptions& options, std::vector<RobotSpec>& robots);
/// Results of an evaluation, in request order.
Bytes encode_results(const std::vector<SimResult>& results);
/// Reads encode_results' bytes. Throws FormatError.
std::vector<SimResult> decode_results(const Bytes& in);

/// True when a and b are equal bit for bit in every field (doubles compared by their bits).
bool identical(const SimResult& a, const SimResult& b);

}  // namespace adam::wire
