// Hostile input: sizes, nesting, body-part bombs, odd bytes. Each must be refused quickly
// with a clear message (or accepted), never crash or exhaust memory.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_util.hpp"

namespace adam {
namespace {

using test::error_of;

TEST(Limits, ExponentialBodyPartBombIsRefusedBeforeExpanding) {
  // p0 has 1 module, p_k uses p_{k-1} twice: p_60 would expand to 2^60 modules.
  std::string text = "p0 { STRUCTURE Ha PARAMETERS }\n";
  for (int k = 1; k <= 60; ++k)
    text += "p" + std::to_string(k) + " { STRUCTURE Hx P5(p" + std::to_string(k - 1) + ") P3(p" +
            std::to_string(k - 1) + ") PARAMETERS }\n";
  text += "STRUCTURE p60 PARAMETERS\n";
  const auto start = std::chrono::steady_clock::now();
  const std::string err = error_of(text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(err, "62:1: the robot expands to more than 10000 modules (the limit); body parts used too often?");
  EXPECT_LT(seconds, 1.0);  // a sanity bound, not a benchmark: expansion would take forever
}

TEST(Limits, ModuleLimitIsConfigurable) {
  ScriptLimits limits;
  limits.max_modules = 3;
  EXPECT_NO_THROW(expand(parse_script("STRUCTURE Ha Hb Hc PARAMETERS"), limits));
  EXPECT_THROW(expand(parse_script("STRUCTURE Ha Hb Hc Hd PARAMETERS"), limits), ParseError);
}

TEST(Limits, DeepNestingIsRefusedWithItsLocation) {
  std::string text = "STRUCTURE H0";
  for (int i = 1; i <= 100000; ++i) text += " P5(H" + std::to_string(i);
  const std::string err = error_of(text);
  EXPECT_NE(err.find("limbs nested deeper than 10000 levels"), std::string::npos) << err;
  EXPECT_EQ(err.rfind("1:", 0), 0u) << err;
}

TEST(Limits, NestingWithinTheLimitParsesOnASmallStack) {
  // 9000 levels on a thread with a 256 KiB stack: the parser keeps open limbs on the heap.
  std::string text = "STRUCTURE H0";
  for (int i = 1; i <= 9000; ++i) text += " P5(H" + std::to_string(i);
  text += std::string(9000, ')') + " PARAMETERS";
  std::size_t modules = 0;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 256 * 1024);
  struct Arg {
    const std::string* text;
    std::size_t* out;
  } arg{&text, &modules};
  pthread_t th;
  ASSERT_EQ(pthread_create(
                &th, &attr,
                [](void* p) -> void* {
                  auto* a = static_cast<Arg*>(p);
                  *a->out = parse_robot(*a->text).size();
                  return nullptr;
                },
                &arg),
            0);
  pthread_join(th, nullptr);
  pthread_attr_destroy(&attr);
  EXPECT_EQ(modules, 9001u);
}

TEST(Limits, LongChainsAreFine) {
  std::string text = "STRUCTURE";
  for (int i = 0; i < 10000; ++i) text += " H" + std::to_string(i);
  text += " PARAMETERS";
  EXPECT_EQ(parse_robot(text).size(), 10000u);
  EXPECT_NE(error_of(text.substr(0, text.size() - 11) + " Hx PARAMETERS").find("1:1: the robot expands to more than 10000"),
            std::string::npos);
}

TEST(Limits, FileSizeLimit) {
  ParseOptions o;
  o.limits.max_file_bytes = 100;
  EXPECT_THROW(parse_script(std::string(101, ' '), "big.adam", o), ParseError);
  try {
    parse_script(std::string(101, ' '), "big.adam", o);
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "big.adam: script is 101 bytes, larger than the limit of 100");
  }
}

TEST(Limits, OddBytes) {
  EXPECT_EQ(error_of(std::string("STRUCTURE Ha\0 PARAMETERS", 25)), "1:13: unexpected character NUL (byte 0x00)");
  EXPECT_EQ(error_of("STRUCTURE\r\nHa\r\nPARAMETERS\r\nHa.initAngle(1)\r\n"), "no error");
  EXPECT_EQ(error_of("\xEF\xBB\xBFSTRUCTURE Ha PARAMETERS"), "1:1: unexpected character byte 0xEF (non-ASCII)");
  EXPECT_EQ(error_of("STRUCTURE Ha // caf\xC3\xA9 \xFF\nPARAMETERS"), "no error");
  EXPECT_EQ(error_of(""), "1:1: expected STRUCTURE found end of file");
  for (int c = 0; c < 256; ++c) {  // every single byte: an error or a robot, never a crash
    std::string text = "STRUCTURE Ha";
    text.push_back(static_cast<char>(c));
    text += " PARAMETERS";
    (void)error_of(text);
  }
}

}  // namespace
}  // namespace adam
