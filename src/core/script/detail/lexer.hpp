// Tokens of the Adam script. Internal to adam_core.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "adam/source_location.hpp"

namespace adam::detail {

enum class TokenKind { Ident, Number, LBrace, RBrace, LParen, RParen, Comma, Dot, End };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;                    ///< as written
  double value = 0;                    ///< for numbers
  int line = 0, column = 0;
  std::vector<std::string> comments;   ///< `//` comments seen since the previous token
};

/// Splits a script into tokens. Throws ParseError at the first character that cannot start
/// a token (NUL bytes, non-ASCII outside comments, a number starting with a point, a number
/// that overflows).
std::vector<Token> tokenize(std::string_view text, const std::string& file);

/// How a token reads in a message: "')'", "'Hb'", "end of file".
std::string describe(const Token& t);

}  // namespace adam::detail
