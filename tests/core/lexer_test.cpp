#include "script/detail/lexer.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace adam {
namespace {

using detail::TokenKind;

TEST(Lexer, TokensCarryLineAndColumn) {
  const auto t = detail::tokenize("STRUCTURE\n  Ha P5(Hb)\nPARAMETERS Hb.initAngle(-30.5e0)", "x");
  ASSERT_GE(t.size(), 10u);
  EXPECT_EQ(t[0].text, "STRUCTURE");
  EXPECT_EQ(t[1].text, "Ha");
  EXPECT_EQ(t[1].line, 2);
  EXPECT_EQ(t[1].column, 3);
  EXPECT_EQ(t[3].kind, TokenKind::LParen);
  EXPECT_EQ(t[3].column, 8);
  const auto& num = t[t.size() - 3];
  EXPECT_EQ(num.kind, TokenKind::Number);
  EXPECT_DOUBLE_EQ(num.value, -30.5);
  EXPECT_EQ(t.back().kind, TokenKind::End);
}

TEST(Lexer, NumbersInTheUsualSyntax) {
  for (const auto& [text, value] : std::vector<std::pair<std::string, double>>{
           {"0", 0}, {"42", 42}, {"-1.5", -1.5}, {"+2", 2}, {"1e3", 1000}, {"2.5E-2", 0.025}, {"-7e+1", -70}}) {
    const auto t = detail::tokenize(text, "x");
    ASSERT_EQ(t[0].kind, TokenKind::Number) << text;
    EXPECT_DOUBLE_EQ(t[0].value, value) << text;
  }
}

TEST(Lexer, CommentsAreKeptWithTheNextToken) {
  const auto t = detail::tokenize("// first\nHa // second\n// third\nHb", "x");
  ASSERT_EQ(t[0].comments.size(), 1u);
  EXPECT_EQ(t[0].comments[0], "// first");
  ASSERT_EQ(t[1].comments.size(), 2u);
  EXPECT_EQ(t[1].comments[1], "// third");
}

TEST(Lexer, CrLfCountsOneLine) {
  const auto t = detail::tokenize("Ha\r\n\r\n  Hb", "x");
  EXPECT_EQ(t[1].line, 3);
  EXPECT_EQ(t[1].column, 3);
}

TEST(Lexer, ColumnsCountCharactersNotBytes) {
  // "é" is two bytes in UTF-8 but one column; allowed inside comments only.
  const auto t = detail::tokenize("// é\nHa", "x");
  EXPECT_EQ(t[0].line, 2);
  EXPECT_EQ(t[0].column, 1);
}

TEST(Lexer, RejectsWithLocation) {
  auto err = [](const std::string& text) {
    try {
      detail::tokenize(text, "f.adam");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err("Ha.initAngle(.4)"), "f.adam:1:14: numbers must not start with a point: write '0.4' instead of '.4'");
  EXPECT_EQ(err("x -.5"), "f.adam:1:3: numbers must not start with a point: write '-0.5' instead of '-.5'");
  EXPECT_EQ(err("Ha\n  Hé"), "f.adam:2:4: unexpected character byte 0xC3 (non-ASCII)");
  EXPECT_EQ(err(std::string("Ha \0 Hb", 7)), "f.adam:1:4: unexpected character NUL (byte 0x00)");
  EXPECT_EQ(err("1e999"), "f.adam:1:1: number '1e999' is out of the range of a double");
  EXPECT_EQ(err("3."), "f.adam:1:1: expected a digit after the decimal point in '3.'");
  EXPECT_EQ(err("1e"), "f.adam:1:1: expected digits in the exponent of '1e'");
  EXPECT_EQ(err("12abc"), "f.adam:1:1: expected a number, found '12a'");
  EXPECT_EQ(err("Ha # x"), "f.adam:1:4: unexpected character '#'");
  EXPECT_EQ(err("_x"), "f.adam:1:1: expected an identifier starting with a letter, found '_x'");
}

}  // namespace
}  // namespace adam
