#include <charconv>
#include <cmath>
#include <cstdio>

#include "script/detail/lexer.hpp"

namespace adam::detail {
namespace {

bool is_letter(unsigned char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(unsigned char c) { return c >= '0' && c <= '9'; }
bool is_ident_char(unsigned char c) { return is_letter(c) || is_digit(c) || c == '_'; }

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : m_text(text), m_file(file) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    std::vector<std::string> comments;
    for (;;) {
      skip_space(comments);
      Token t;
      t.line = m_line;
      t.column = m_column;
      t.comments = std::move(comments);
      comments.clear();
      if (m_pos >= m_text.size()) {
        t.kind = TokenKind::End;
        out.push_back(std::move(t));
        return out;
      }
      const unsigned char c = static_cast<unsigned char>(m_text[m_pos]);
      if (is_letter(c) || c == '_') {
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && is_ident_char(static_cast<unsigned char>(m_text[m_pos]))) advance();
        t.kind = TokenKind::Ident;
        t.text = std::string(m_text.substr(start, m_pos - start));
        if (c == '_') fail(t.line, t.column, "expected an identifier starting with a letter, found '" + t.text + "'");
      } else if (is_digit(c) || c == '+' || c == '-' ||
                 (c == '.' && m_pos + 1 < m_text.size() && is_digit(static_cast<unsigned char>(m_text[m_pos + 1])))) {
        lex_number(t);
      } else {
        t.text = std::string(1, static_cast<char>(c));
        switch (c) {
          case '{': t.kind = TokenKind::LBrace; break;
          case '}': t.kind = TokenKind::RBrace; break;
          case '(': t.kind = TokenKind::LParen; break;
          case ')': t.kind = TokenKind::RParen; break;
          case ',': t.kind = TokenKind::Comma; break;
          case '.': t.kind = TokenKind::Dot; break;
          default: fail(t.line, t.column, "unexpected character " + describe_char(c));
        }
        advance();
      }
      out.push_back(std::move(t));
    }
  }

 private:
  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw ParseError(SourceLocation{m_file, line, column}, message);
  }

  static std::string describe_char(unsigned char c) {
    if (c == 0) return "NUL (byte 0x00)";
    char buf[32];
    if (c >= 0x80) {
      std::snprintf(buf, sizeof buf, "byte 0x%02X (non-ASCII)", c);
      return buf;
    }
    if (c < 0x20 || c == 0x7F) {
      std::snprintf(buf, sizeof buf, "control byte 0x%02X", c);
      return buf;
    }
    return std::string("'") + static_cast<char>(c) + "'";
  }

  void advance() {
    const unsigned char c = static_cast<unsigned char>(m_text[m_pos++]);
    if (c == '\n') {
      ++m_line;
      m_column = 1;
    } else if ((c & 0xC0) != 0x80 && c != '\r') {
      ++m_column;  // columns count characters: UTF-8 continuation bytes and CR add nothing
    }
  }

  void skip_space(std::vector<std::string>& comments) {
    while (m_pos < m_text.size()) {
      const char c = m_text[m_pos];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
        advance();
      } else if (c == '/' && m_pos + 1 < m_text.size() && m_text[m_pos + 1] == '/') {
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && m_text[m_pos] != '\n') {
          if (m_text[m_pos] == '\0') fail(m_line, m_column, "unexpected character NUL (byte 0x00) in a comment");
          advance();
        }
        std::string body(m_text.substr(start, m_pos - start));
        while (!body.empty() && (body.back() == '\r' || body.back() == ' ' || body.back() == '\t')) body.pop_back();
        comments.push_back(std::move(body));
      } else {
        return;
      }
    }
  }

  void lex_number(Token& t) {
    const std::size_t start = m_pos;
    std::size_t p = m_pos;
    auto at = [&](std::size_t i) -> unsigned char {
      return i < m_text.size() ? static_cast<unsigned char>(m_text[i]) : 0;
    };
    if (at(p) == '+' || at(p) == '-') ++p;
    if (at(p) == '.') {
      std::size_t e = p + 1;
      while (is_digit(at(e))) ++e;
      const std::string written(m_text.substr(start, e - start));
      if (e > p + 1)
        fail(t.line, t.column, "numbers must not start with a point: write '" + written.substr(0, p - start) + "0" +
                                   written.substr(p - start) + "' instead of '" + written + "'");
    }
    if (!is_digit(at(p))) {
      const std::string written(m_text.substr(start, p - start + (at(p) ? 1 : 0)));
      fail(t.line, t.column, "expected a number, found '" + written + "'");
    }
    while (is_digit(at(p))) ++p;
    if (at(p) == '.') {
      if (!is_digit(at(p + 1)))
        fail(t.line, t.column, "expected a digit after the decimal point in '" +
                                   std::string(m_text.substr(start, p + 1 - start)) + "'");
      ++p;
      while (is_digit(at(p))) ++p;
    }
    if (at(p) == 'e' || at(p) == 'E') {
      std::size_t e = p + 1;
      if (at(e) == '+' || at(e) == '-') ++e;
      if (!is_digit(at(e)))
        fail(t.line, t.column, "expected digits in the exponent of '" + std::string(m_text.substr(start, e - start)) + "'");
      while (is_digit(at(e))) ++e;
      p = e;
    }
    if (is_letter(at(p)) || at(p) == '_')
      fail(t.line, t.column, "expected a number, found '" + std::string(m_text.substr(start, p + 1 - start)) + "'");
    t.kind = TokenKind::Number;
    t.text = std::string(m_text.substr(start, p - start));
    const char* first = t.text.data() + (t.text[0] == '+' ? 1 : 0);
    const auto res = std::from_chars(first, t.text.data() + t.text.size(), t.value);
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(t.value))
      fail(t.line, t.column, "number '" + t.text + "' is out of the range of a double");
    if (res.ec != std::errc() || res.ptr != t.text.data() + t.text.size())
      fail(t.line, t.column, "expected a number, found '" + t.text + "'");
    while (m_pos < p) advance();
  }

  std::string_view m_text;
  const std::string& m_file;
  std::size_t m_pos = 0;
  int m_line = 1;
  int m_column = 1;
};

}  // namespace

std::vector<Token> tokenize(std::string_view text, const std::string& file) { return Lexer(text, file).run(); }

std::string describe(const Token& t) {
  if (t.kind == TokenKind::End) return "end of file";
  return "'" + t.text + "'";
}

}  // namespace adam::detail
