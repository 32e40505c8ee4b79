#include "adam/wire_format.hpp"

#include <cstring>

#include "adam/option_table.hpp"
#include "adam/script.hpp"

namespace adam::wire {

// A field added to SimResult must travel too, or MPI runs would stop being bit-identical to
// local ones: this fires so that put()/get() below get updated. SimulationOptions travels by
// the option table (adam/option_table.hpp), which guards its own size.
#if defined(__x86_64__) && defined(__linux__)
static_assert(sizeof(SimResult) == 264, "SimResult changed: update put/get_sim_result in wire_format.cpp");
#endif

void Writer::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) m_out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void Writer::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) m_out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void Writer::f64(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void Writer::str(std::string_view s) {
  u64(s.size());
  m_out.insert(m_out.end(), s.begin(), s.end());
}

void Writer::bytes(const Bytes& b) {
  u64(b.size());
  m_out.insert(m_out.end(), b.begin(), b.end());
}

const std::uint8_t* Reader::need(std::size_t n) {
  if (n > m_size - m_pos)
    throw FormatError("message too short: expected " + std::to_string(n) + " more bytes at offset " +
                      std::to_string(m_pos) + ", got " + std::to_string(m_size - m_pos));
  const std::uint8_t* p = m_data + m_pos;
  m_pos += n;
  return p;
}

std::uint8_t Reader::u8() { return *need(1); }

std::uint32_t Reader::u32() {
  const std::uint8_t* p = need(4);
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

std::uint64_t Reader::u64() {
  const std::uint8_t* p = need(8);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

double Reader::f64() {
  const std::uint64_t bits = u64();
  double v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

std::string Reader::str() {
  const std::uint64_t n = u64();
  const std::uint8_t* p = need(n);
  return std::string(reinterpret_cast<const char*>(p), n);
}

Bytes Reader::bytes() {
  const std::uint64_t n = u64();
  const std::uint8_t* p = need(n);
  return Bytes(p, p + n);
}

void Reader::expect_end() const {
  if (!at_end())
    throw FormatError("message has " + std::to_string(m_size - m_pos) + " unexpected trailing bytes");
}

// Every field of the option table, in its order (both ends run the same build).
void put(Writer& w, const SimulationOptions& o) {
  for (const OptionField& f : option_fields()) {
    switch (f.type) {
      case OptionType::Real: w.f64(o.*f.real); break;
      case OptionType::Integer: w.i32(o.*f.integer); break;
      case OptionType::Seed: w.u64(o.*f.seed); break;
      case OptionType::Switch: w.u8(o.*f.on ? 1 : 0); break;
      case OptionType::Choice: w.u8(static_cast<std::uint8_t>(f.code(o))); break;
    }
  }
}

SimulationOptions get_simulation_options(Reader& r) {
  SimulationOptions o;
  for (const OptionField& f : option_fields()) {
    switch (f.type) {
      case OptionType::Real: o.*f.real = r.f64(); break;
      case OptionType::Integer: o.*f.integer = r.i32(); break;
      case OptionType::Seed: o.*f.seed = r.u64(); break;
      case OptionType::Switch: {
        const std::uint8_t v = r.u8();
        if (v > 1) throw FormatError(f.key + ": expected 0 or 1, got " + std::to_string(v));
        o.*f.on = v == 1;
        break;
      }
      case OptionType::Choice: {
        const std::uint8_t v = r.u8();
        if (v >= f.names.size())
          throw FormatError(f.key + ": expected 0.." + std::to_string(f.names.size() - 1) + ", got " + std::to_string(v));
        f.set_code(o, v);
        break;
      }
    }
  }
  return o;
}

namespace {
TrialStatistic get_statistic(Reader& r) {
  const std::uint8_t st = r.u8();
  if (st > static_cast<std::uint8_t>(TrialStatistic::Min))
    throw FormatError("trial statistic: expected 0..2, got " + std::to_string(st));
  return static_cast<TrialStatistic>(st);
}
}  // namespace

void put(Writer& w, const SimResult& s) {
  w.u8(s.valid ? 1 : 0);
  w.str(s.reason);
  w.f64(s.fitness);
  for (double v : s.head_start) w.f64(v);
  for (double v : s.head_end) w.f64(v);
  w.f64(s.time_s);
  w.i64(s.steps);
  w.f64(s.energy_j);
  w.f64(s.wall_time_s);
  w.u64(s.state_hash);
  w.i32(s.bodies);
  w.i32(s.joints);
  w.i32(s.engine_warnings);
  w.f64(s.motor_work_j);
  w.f64(s.ground_work_j);
  w.f64(s.unexplained_work_j);
  w.f64(s.max_penetration_m);
  w.f64(s.airborne_fraction);
  w.f64(s.max_body_speed_mps);
  w.f64(s.max_excess_energy_j);
  w.u8(s.has_target ? 1 : 0);
  for (double v : s.target) w.f64(v);
  w.u8(static_cast<std::uint8_t>(s.statistic));
  w.u64(s.trials.size());
  for (const SimResult& t : s.trials) put(w, t);
}

SimResult get_sim_result(Reader& r) {
  SimResult s;
  const std::uint8_t valid = r.u8();
  if (valid > 1) throw FormatError("valid: expected 0 or 1, got " + std::to_string(valid));
  s.valid = valid == 1;
  s.reason = r.str();
  s.fitness = r.f64();
  for (double& v : s.head_start) v = r.f64();
  for (double& v : s.head_end) v = r.f64();
  s.time_s = r.f64();
  s.steps = r.i64();
  s.energy_j = r.f64();
  s.wall_time_s = r.f64();
  s.state_hash = r.u64();
  s.bodies = r.i32();
  s.joints = r.i32();
  s.engine_warnings = r.i32();
  s.motor_work_j = r.f64();
  s.ground_work_j = r.f64();
  s.unexplained_work_j = r.f64();
  s.max_penetration_m = r.f64();
  s.airborne_fraction = r.f64();
  s.max_body_speed_mps = r.f64();
  s.max_excess_energy_j = r.f64();
  const std::uint8_t has_target = r.u8();
  if (has_target > 1) throw FormatError("has_target: expected 0 or 1, got " + std::to_string(has_target));
  s.has_target = has_target == 1;
  for (double& v : s.target) v = r.f64();
  s.statistic = get_statistic(r);
  const std::uint64_t n = r.u64();
  if (n > static_cast<std::uint64_t>(kMaxTrials))
    throw FormatError("trials: expected at most " + std::to_string(kMaxTrials) + ", got " + std::to_string(n));
  s.trials.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) s.trials.push_back(get_sim_result(r));
  return s;
}

void put(Writer& w, const RobotSpec& robot) { w.str(write_robot(robot)); }

RobotSpec get_robot(Reader& r) { return parse_robot(r.str(), "<robot from rank 0>"); }

Bytes encode_evaluation(const SimulationOptions& options, const std::vector<RobotSpec>& robots) {
  Writer w;
  put(w, options);
  w.u64(robots.size());
  for (const RobotSpec& robot : robots) put(w, robot);
  return w.take();
}

void decode_evaluation(const Bytes& in, SimulationOptions& options, std::vector<RobotSpec>& robots) {
  Reader r(in);
  options = get_simulation_options(r);
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw FormatError("robot count " + std::to_string(n) + " exceeds the message size");
  robots.clear();
  robots.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) robots.push_back(get_robot(r));
  r.expect_end();
}

Bytes encode_results(const std::vector<SimResult>& results) {
  Writer w;
  w.u64(results.size());
  for (const SimResult& s : results) put(w, s);
  return w.take();
}

std::vector<SimResult> decode_results(const Bytes& in) {
  Reader r(in);
  const std::uint64_t n = r.u64();
  if (n > in.size()) throw FormatError("result count " + std::to_string(n) + " exceeds the message size");
  std::vector<SimResult> out;
  out.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) out.push_back(get_sim_result(r));
  r.expect_end();
  return out;
}

bool identical(const SimResult& a, const SimResult& b) {
  Writer wa, wb;
  put(wa, a);
  put(wb, b);
  return wa.data() == wb.data();
}

}  // namespace adam::wire
