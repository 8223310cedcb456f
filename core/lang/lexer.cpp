// The ISL lexer: comments, identifiers and keywords, the number forms of spec V.A (hex, octal,
// decimal with optional fraction and exponent), strings with the escapes of spec V.E, punctuators.
#include "core/lang/lexer.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

namespace mpshade::lang {

const char* token_kind_spelling(TokenKind kind) {
  static constexpr const char* spellings[] = {
#define MPSHADE_TOKEN_SPELLING(name, spelling) spelling,
      MPSHADE_TOKEN_KINDS(MPSHADE_TOKEN_SPELLING)
#undef MPSHADE_TOKEN_SPELLING
  };
  return spellings[static_cast<int>(kind)];
}

namespace {

struct Keyword {
  std::string_view text;
  TokenKind kind;
};

constexpr std::array keywords = {
    Keyword{"uniform", TokenKind::kw_uniform},
    Keyword{"parameter", TokenKind::kw_parameter},
    Keyword{"varying", TokenKind::kw_varying},
    Keyword{"float", TokenKind::kw_float},
    Keyword{"color", TokenKind::kw_color},
    Keyword{"matrix", TokenKind::kw_matrix},
    Keyword{"string", TokenKind::kw_string},
    Keyword{"surface", TokenKind::kw_surface},
    Keyword{"atmosphere", TokenKind::kw_atmosphere},
    Keyword{"ambientlight", TokenKind::kw_ambientlight},
    Keyword{"distantlight", TokenKind::kw_distantlight},
    Keyword{"pointlight", TokenKind::kw_pointlight},
    Keyword{"if", TokenKind::kw_if},
    Keyword{"else", TokenKind::kw_else},
    Keyword{"repeat", TokenKind::kw_repeat},
    Keyword{"while", TokenKind::kw_while},
    Keyword{"return", TokenKind::kw_return},
    Keyword{"table", TokenKind::kw_table},
};

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_hex_digit(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
bool is_identifier_char(char c) { return is_letter(c) || is_digit(c) || c == '_'; }

std::string describe_byte(unsigned char byte) {
  char text[32];
  if (byte >= 0x20 && byte < 0x7f) {
    std::snprintf(text, sizeof text, "'%c'", byte);
  } else {
    std::snprintf(text, sizeof text, "byte 0x%02X", byte);
  }
  return text;
}

// Length of the valid UTF-8 sequence starting at text[at], or 0 if it is not valid UTF-8
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::size_t utf8_sequence_length(std::string_view text, std::size_t at) {
  auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  unsigned char lead = byte(at);
  std::size_t length = 0;
  unsigned minimum = 0;
  unsigned code = 0;
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) {
    length = 2, minimum = 0x80, code = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    length = 3, minimum = 0x800, code = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    length = 4, minimum = 0x10000, code = lead & 0x07;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(at + i) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(at + i) & 0x3F);
  }
  if (code < minimum || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

class Lexer {
 public:
  Lexer(const SourceManager& sources, FileId file, Diagnostics& diagnostics)
      : file_(file), text_(sources.file(file).text), diagnostics_(diagnostics) {}

  std::vector<Token> run() {
    std::vector<Token> tokens;
    bool at_line_start = true;
    while (!diagnostics_.limit_reached()) {
      at_line_start = skip_whitespace_and_comments(at_line_start);
      if (offset_ >= text_.size()) break;
      Token token = next_token();
      if (token.kind == TokenKind::end_of_file) continue;  // a bad byte: reported, skipped
      token.at_line_start = at_line_start;
      at_line_start = false;
      tokens.push_back(std::move(token));
    }
    Token end;
    end.kind = TokenKind::end_of_file;
    end.range = {here(), here()};
    end.at_line_start = true;
    tokens.push_back(std::move(end));
    return tokens;
  }

 private:
  SourceLocation here() const { return SourceLocation{file_, static_cast<std::uint32_t>(offset_), line_, column_}; }
  char peek(std::size_t ahead = 0) const { return offset_ + ahead < text_.size() ? text_[offset_ + ahead] : '\0'; }
  bool at_end(std::size_t ahead = 0) const { return offset_ + ahead >= text_.size(); }

  void advance() {
    char c = text_[offset_++];
    if (c == '\n' || (c == '\r' && peek() != '\n')) {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
  }

  void error_at(SourceLocation begin, std::string message) { diagnostics_.error({begin, here()}, std::move(message)); }

  // Returns the new at_line_start state: true once a real newline has been passed.
  bool skip_whitespace_and_comments(bool at_line_start) {
    while (!at_end()) {
      char c = peek();
      if (c == '\n' || c == '\r') {
        advance();
        at_line_start = true;
      } else if (c == ' ' || c == '\t' || c == '\v' || c == '\f') {
        advance();
      } else if (c == '\\' && (peek(1) == '\n' || peek(1) == '\r')) {
        advance();  // a line continuation joins lines, so it does not start a new one
        if (peek() == '\r') advance();
        if (peek() == '\n') advance();
      } else if (c == '/' && peek(1) == '/') {
        while (!at_end() && peek() != '\n' && peek() != '\r') advance();
      } else if (c == '/' && peek(1) == '*') {
        SourceLocation begin = here();
        advance(), advance();
        while (!at_end() && !(peek() == '*' && peek(1) == '/')) advance();
        if (at_end()) {
          diagnostics_.error({begin, {file_, begin.offset + 2, begin.line, begin.column + 2}},
                             "unterminated /* comment");
        } else {
          advance(), advance();
        }
      } else {
        break;
      }
    }
    return at_line_start;
  }

  Token make(TokenKind kind, SourceLocation begin) {
    Token token;
    token.kind = kind;
    token.range = {begin, here()};
    token.text = text_.substr(begin.offset, offset_ - begin.offset);
    return token;
  }

  Token next_token() {
    SourceLocation begin = here();
    char c = peek();
    if (is_letter(c)) return identifier(begin);
    if (c == '_' && is_identifier_char(peek(1))) {
      // Not an ISL identifier (spec IV: they begin with a letter), but lexed as one so that the
      // parser sees a name and reports nothing more.
      Token token = identifier(begin);
      diagnostics_.error(token.range, "identifiers must begin with a letter (spec IV), not '_'");
      return token;
    }
    if (is_digit(c) || (c == '.' && is_digit(peek(1)))) return number(begin);
    if (c == '"') return string_literal(begin);
    auto one = [&](TokenKind kind) {
      advance();
      return make(kind, begin);
    };
    auto maybe_two = [&](char second, TokenKind two, TokenKind single) {
      advance();
      if (peek() == second) {
        advance();
        return make(two, begin);
      }
      return make(single, begin);
    };
    switch (c) {
      case '(': return one(TokenKind::l_paren);
      case ')': return one(TokenKind::r_paren);
      case '{': return one(TokenKind::l_brace);
      case '}': return one(TokenKind::r_brace);
      case '[': return one(TokenKind::l_bracket);
      case ']': return one(TokenKind::r_bracket);
      case ',': return one(TokenKind::comma);
      case ';': return one(TokenKind::semicolon);
      case '.': return one(TokenKind::dot);
      case '#': return one(TokenKind::hash);
      case '+': return maybe_two('=', TokenKind::plus_assign, TokenKind::plus);
      case '-': return maybe_two('=', TokenKind::minus_assign, TokenKind::minus);
      case '*': return maybe_two('=', TokenKind::star_assign, TokenKind::star);
      case '/': return maybe_two('=', TokenKind::slash_assign, TokenKind::slash);
      case '=': return maybe_two('=', TokenKind::equal, TokenKind::assign);
      case '!': return maybe_two('=', TokenKind::not_equal, TokenKind::bang);
      case '<': return maybe_two('=', TokenKind::less_equal, TokenKind::less);
      case '>': return maybe_two('=', TokenKind::greater_equal, TokenKind::greater);
      case '&':
        if (peek(1) == '&') {
          advance(), advance();
          return make(TokenKind::and_and, begin);
        }
        break;
      case '|':
        if (peek(1) == '|') {
          advance(), advance();
          return make(TokenKind::or_or, begin);
        }
        break;
      default: break;
    }
    return bad_characters(begin);
  }

  // One diagnostic for a run of unexpected bytes (a binary file gives a few errors, not millions).
  Token bad_characters(SourceLocation begin) {
    auto first = static_cast<unsigned char>(peek());
    std::string message;
    if (first == 0) {
      message = "null character in source";
    } else if (first == '_') {
      message = "identifiers must begin with a letter (ISL spec IV), not '_'";
    } else if (first >= 0x80) {
      std::size_t length = utf8_sequence_length(text_, offset_);
      message = length == 0 ? "invalid UTF-8 byte " + describe_byte(first).substr(5)
                            : "non-ASCII character outside a comment or string";
    } else {
      message = "unexpected character " + describe_byte(first);
    }
    do {
      advance();
    } while (!at_end() && is_stray_byte(static_cast<unsigned char>(peek()), first));
    error_at(begin, message);
    return Token{};  // kind end_of_file: skipped by run()
  }

  static bool is_stray_byte(unsigned char byte, unsigned char first) {
    if (first == 0) return byte == 0;
    if (first >= 0x80) return byte >= 0x80;
    return false;
  }

  Token identifier(SourceLocation begin) {
    while (is_identifier_char(peek())) advance();
    Token token = make(TokenKind::identifier, begin);
    for (const Keyword& keyword : keywords) {
      if (keyword.text == token.text) token.kind = keyword.kind;
    }
    return token;
  }

  Token number(SourceLocation begin) {
    Token token;
    if (peek() == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
      advance(), advance();
      if (!is_hex_digit(peek())) {
        error_at(begin, "hexadecimal constant has no digits after '0x'");
      }
      double value = 0;
      while (is_hex_digit(peek())) {
        char d = peek();
        int digit = is_digit(d) ? d - '0' : (d | 0x20) - 'a' + 10;
        value = value * 16 + digit;
        advance();
      }
      token = make(TokenKind::number, begin);
      token.number = value;
    } else {
      bool has_fraction_or_exponent = false;
      while (is_digit(peek())) advance();
      if (peek() == '.') {
        has_fraction_or_exponent = true;
        advance();
        while (is_digit(peek())) advance();
      }
      if ((peek() == 'e' || peek() == 'E') &&
          (is_digit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && is_digit(peek(2))))) {
        has_fraction_or_exponent = true;
        advance();
        if (peek() == '+' || peek() == '-') advance();
        while (is_digit(peek())) advance();
      } else if ((peek() == 'e' || peek() == 'E') && !is_identifier_char(peek(1))) {
        advance();
        if (peek() == '+' || peek() == '-') advance();
        error_at(begin, "exponent has no digits");
      }
      token = make(TokenKind::number, begin);
      std::string spelling(token.text);
      if (!has_fraction_or_exponent && spelling.size() > 1 && spelling[0] == '0') {
        // Octal (spec V.A: "0O"). A digit 8 or 9 is a mistake, not a silent decimal.
        double value = 0;
        for (char d : spelling) {
          if (d > '7') {
            error_at(begin, std::string("invalid digit '") + d + "' in octal constant");
            break;
          }
          value = value * 8 + (d - '0');
        }
        token.number = value;
      } else {
        token.number = std::strtod(spelling.c_str(), nullptr);
      }
    }
    if (is_identifier_char(peek())) {
      SourceLocation suffix = here();
      while (is_identifier_char(peek())) advance();
      diagnostics_.error(
          {suffix, here()},
          "invalid suffix '" + std::string(text_.substr(suffix.offset, offset_ - suffix.offset)) + "' on number");
      token.range.end = here();
      token.text = text_.substr(begin.offset, offset_ - begin.offset);
    }
    return token;
  }

  Token string_literal(SourceLocation begin) {
    advance();  // opening quote
    std::string value;
    bool reported_utf8 = false;
    while (true) {
      if (at_end() || peek() == '\n' || peek() == '\r') {
        error_at(begin, "missing terminating '\"' character");
        break;
      }
      char c = peek();
      if (c == '"') {
        advance();
        break;
      }
      if (c == '\\') {
        escape(value);
        continue;
      }
      auto byte = static_cast<unsigned char>(c);
      if (byte >= 0x80) {
        std::size_t length = utf8_sequence_length(text_, offset_);
        if (length == 0) {
          if (!reported_utf8) {
            SourceLocation at = here();
            advance();
            diagnostics_.error({at, here()}, "invalid UTF-8 in string literal");
            reported_utf8 = true;
          } else {
            advance();
          }
          continue;
        }
        for (std::size_t i = 0; i < length; ++i) {
          value += peek();
          advance();
        }
        continue;
      }
      if (byte == 0) {
        SourceLocation at = here();
        advance();
        diagnostics_.error({at, here()}, "null character in string literal");
        continue;
      }
      value += c;
      advance();
    }
    Token token = make(TokenKind::string_literal, begin);
    token.string_value = std::move(value);
    return token;
  }

  // The escapes of spec V.E: \ooo (octal), \xH (hex), \n \t \v \b \r \f \a \\ \? \' \".
  void escape(std::string& value) {
    SourceLocation begin = here();
    advance();  // backslash
    if (at_end()) return;
    char c = peek();
    auto simple = [&](char result) {
      advance();
      value += result;
    };
    switch (c) {
      case 'n': return simple('\n');
      case 't': return simple('\t');
      case 'v': return simple('\v');
      case 'b': return simple('\b');
      case 'r': return simple('\r');
      case 'f': return simple('\f');
      case 'a': return simple('\a');
      case '\\': return simple('\\');
      case '?': return simple('?');
      case '\'': return simple('\'');
      case '"': return simple('"');
      case 'x': {
        advance();
        if (!is_hex_digit(peek())) {
          error_at(begin, "\\x used with no following hex digits");
          return;
        }
        unsigned code = 0;
        bool too_large = false;
        while (is_hex_digit(peek())) {
          char d = peek();
          code = code * 16 + (is_digit(d) ? d - '0' : (d | 0x20) - 'a' + 10);
          if (code > 0xFF) too_large = true, code &= 0xFFF;
          advance();
        }
        if (too_large) error_at(begin, "hex escape sequence out of range (above \\xff)");
        value += static_cast<char>(code & 0xFF);
        return;
      }
      default: break;
    }
    if (c >= '0' && c <= '7') {
      unsigned code = 0;
      for (int digits = 0; digits < 3 && peek() >= '0' && peek() <= '7'; ++digits) {
        code = code * 8 + (peek() - '0');
        advance();
      }
      if (code > 0xFF) error_at(begin, "octal escape sequence out of range (above \\377)");
      value += static_cast<char>(code & 0xFF);
      return;
    }
    if (c == '\n' || c == '\r') return;  // reported as an unterminated string by the caller
    advance();
    error_at(begin, "unknown escape sequence '\\" +
                        (static_cast<unsigned char>(c) < 0x80 && c >= 0x20 ? std::string(1, c) : describe_byte(c)) +
                        "'");
  }

  FileId file_;
  std::string_view text_;
  Diagnostics& diagnostics_;
  std::size_t offset_ = 0;
  std::uint32_t line_ = 1;
  std::uint32_t column_ = 1;
};

}  // namespace

std::vector<Token> lex(const SourceManager& sources, FileId file, Diagnostics& diagnostics) {
  return Lexer(sources, file, diagnostics).run();
}

bool is_keyword(std::string_view text) {
  for (const Keyword& keyword : keywords) {
    if (keyword.text == text) return true;
  }
  return false;
}

}  // namespace mpshade::lang
