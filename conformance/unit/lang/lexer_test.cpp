// The lexer on its own: the number forms of spec V.A, the escapes of spec V.E, comments, positions,
// and bytes that are not ISL.
#include "core/lang/lexer.h"

#include <gtest/gtest.h>

namespace mpshade::lang {
namespace {

struct Lexed {
  SourceManager sources;
  std::unique_ptr<Diagnostics> diagnostics;
  std::vector<Token> tokens;
};

std::unique_ptr<Lexed> lex_text(std::string text) {
  auto result = std::make_unique<Lexed>();
  result->diagnostics = std::make_unique<Diagnostics>(result->sources);
  FileId file = result->sources.add_buffer("lex.isl", std::move(text));
  result->tokens = lex(result->sources, file, *result->diagnostics);
  return result;
}

std::vector<std::string> errors(const Lexed& lexed) {
  std::vector<std::string> out;
  for (const Diagnostic& d : lexed.diagnostics->all()) {
    out.push_back(std::to_string(d.range.begin.line) + ":" + std::to_string(d.range.begin.column) + " " + d.message);
  }
  return out;
}

double number_value(const std::string& spelling) {
  auto lexed = lex_text(spelling);
  EXPECT_TRUE(lexed->diagnostics->all().empty()) << spelling;
  EXPECT_EQ(lexed->tokens.size(), 2u) << spelling;
  EXPECT_EQ(lexed->tokens[0].kind, TokenKind::number) << spelling;
  return lexed->tokens[0].number;
}

TEST(Lexer, NumberFormsOfTheSpecification) {
  // Spec V.A: 0xH (hex), 0O (octal), D, .D, D.D, D., DeSD, .DeSD, D.DeSD, D.eSD; case-insensitive.
  EXPECT_EQ(number_value("0x1F"), 31);
  EXPECT_EQ(number_value("0XfF"), 255);
  EXPECT_EQ(number_value("017"), 15);
  EXPECT_EQ(number_value("00"), 0);
  EXPECT_EQ(number_value("0"), 0);
  EXPECT_EQ(number_value("42"), 42);
  EXPECT_EQ(number_value(".5"), 0.5);
  EXPECT_EQ(number_value("2.25"), 2.25);
  EXPECT_EQ(number_value("3."), 3);
  EXPECT_EQ(number_value("1e3"), 1000);
  EXPECT_EQ(number_value("1E+2"), 100);
  EXPECT_EQ(number_value("25e-2"), 0.25);
  EXPECT_EQ(number_value(".5e1"), 5);
  EXPECT_EQ(number_value("1.5E-1"), 0.15);
  EXPECT_EQ(number_value("2.e1"), 20);
  // A leading zero with a fraction or exponent is decimal, not octal.
  EXPECT_EQ(number_value("0.5"), 0.5);
  EXPECT_EQ(number_value("010.5"), 10.5);
  EXPECT_EQ(number_value("09e0"), 9);
}

std::string string_value(const std::string& literal) {
  auto lexed = lex_text(literal);
  EXPECT_TRUE(lexed->diagnostics->all().empty()) << literal << ": " << lexed->diagnostics->render_all();
  EXPECT_EQ(lexed->tokens[0].kind, TokenKind::string_literal);
  return lexed->tokens[0].string_value;
}

TEST(Lexer, StringEscapesOfTheSpecification) {
  EXPECT_EQ(string_value(R"("plain")"), "plain");
  EXPECT_EQ(string_value(R"("\n\t\v\b\r\f\a")"), "\n\t\v\b\r\f\a");
  EXPECT_EQ(string_value(R"("\\ \? \' \"")"), "\\ ? ' \"");
  EXPECT_EQ(string_value(R"("\101\60")"), "A0");  // octal, up to three digits
  EXPECT_EQ(string_value(R"("\1012")"), "A2");    // the fourth digit is a character
  EXPECT_EQ(string_value(R"("\x41\x6a")"), "Aj");
  EXPECT_EQ(string_value("\"caf\xC3\xA9\""), "caf\xC3\xA9");  // valid UTF-8 is kept as bytes
}

TEST(Lexer, CommentsBothStyles) {
  auto lexed = lex_text("a /* one\n two */ b // three\nc");
  ASSERT_EQ(lexed->tokens.size(), 4u);
  EXPECT_EQ(lexed->tokens[1].text, "b");
  EXPECT_EQ(lexed->tokens[1].range.begin.line, 2u);
  EXPECT_EQ(lexed->tokens[1].range.begin.column, 9u);
  EXPECT_EQ(lexed->tokens[2].text, "c");
  EXPECT_TRUE(lexed->tokens[2].at_line_start);
  EXPECT_FALSE(lexed->tokens[1].at_line_start);
}

TEST(Lexer, LineEndingsCrLfAndCr) {
  auto lexed = lex_text("a\r\nb\rc");
  ASSERT_EQ(lexed->tokens.size(), 4u);
  EXPECT_EQ(lexed->tokens[1].range.begin.line, 2u);
  EXPECT_EQ(lexed->tokens[2].range.begin.line, 3u);
  EXPECT_EQ(lexed->tokens[2].range.begin.column, 1u);
}

TEST(Lexer, KeywordsAndPunctuators) {
  auto lexed = lex_text("uniform varying parameter FB.rgb += -= *= /= == != <= >= && || ! do");
  std::vector<TokenKind> kinds;
  for (const Token& token : lexed->tokens) kinds.push_back(token.kind);
  std::vector<TokenKind> expected = {
      TokenKind::kw_uniform,  TokenKind::kw_varying,    TokenKind::kw_parameter, TokenKind::identifier,
      TokenKind::dot,         TokenKind::identifier,    TokenKind::plus_assign,  TokenKind::minus_assign,
      TokenKind::star_assign, TokenKind::slash_assign,  TokenKind::equal,        TokenKind::not_equal,
      TokenKind::less_equal,  TokenKind::greater_equal, TokenKind::and_and,      TokenKind::or_or,
      TokenKind::bang,        TokenKind::identifier,    TokenKind::end_of_file};
  EXPECT_EQ(kinds, expected);  // "do" is not an ISL keyword (Figure 3's toon uses it as a name)
}

TEST(Lexer, UnterminatedCommentAndString) {
  EXPECT_EQ(errors(*lex_text("a /* never closed")), std::vector<std::string>{"1:3 unterminated /* comment"});
  EXPECT_EQ(errors(*lex_text("s = \"open\nt")), std::vector<std::string>{"1:5 missing terminating '\"' character"});
  EXPECT_EQ(errors(*lex_text("s = \"open")), std::vector<std::string>{"1:5 missing terminating '\"' character"});
}

TEST(Lexer, NulBytesAreOneDiagnosticPerRun) {
  std::string text = "a ";
  text += std::string(3, '\0');
  text += " b \"x";
  text += '\0';
  text += "y\"";
  EXPECT_EQ(errors(*lex_text(text)),
            (std::vector<std::string>{"1:3 null character in source", "1:11 null character in string literal"}));
}

TEST(Lexer, InvalidUtf8) {
  // 0xC3 0x28 is an invalid two-byte sequence; 0xED 0xA0 0x80 encodes a surrogate; 0xC0 0xAF is overlong.
  EXPECT_EQ(errors(*lex_text("a \xC3\x28 b")), std::vector<std::string>{"1:3 invalid UTF-8 byte 0xC3"});
  EXPECT_EQ(errors(*lex_text("\"\xED\xA0\x80\"")), std::vector<std::string>{"1:2 invalid UTF-8 in string literal"});
  EXPECT_EQ(errors(*lex_text("\"\xC0\xAF\"")), std::vector<std::string>{"1:2 invalid UTF-8 in string literal"});
  EXPECT_EQ(errors(*lex_text("x = \xC3\xA9;")),
            std::vector<std::string>{"1:5 non-ASCII character outside a comment or string"});
  EXPECT_TRUE(errors(*lex_text("// comment \xFF\xFE anything\nx")).empty());
}

TEST(Lexer, SpellingOfEveryTokenKindIsDefined) {
  for (int kind = 0; kind <= static_cast<int>(TokenKind::bang); ++kind) {
    EXPECT_NE(std::string(token_kind_spelling(static_cast<TokenKind>(kind))), "");
  }
}

}  // namespace
}  // namespace mpshade::lang
