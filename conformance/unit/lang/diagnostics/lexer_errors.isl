// Lexer diagnostics: number forms (spec V.A), string escapes (spec V.E), characters, identifiers.
surface lexer_errors()
{
  uniform float a = 08;
  uniform float b = 0x;
  uniform float c = 1e;
  uniform float d = 2f;
  uniform string s = "a\qb";
  uniform string t = "\x";
  uniform string u = "\400";
  uniform string v = "\x1FF";
  uniform float e = 1; @
  uniform float _f = 1;
  uniform float g = 1 $ ;
}
// EXPECT: lexer_errors.isl:4:21: error: invalid digit '8' in octal constant
// EXPECT: lexer_errors.isl:5:21: error: hexadecimal constant has no digits after '0x'
// EXPECT: lexer_errors.isl:6:21: error: exponent has no digits
// EXPECT: lexer_errors.isl:7:22: error: invalid suffix 'f' on number
// EXPECT: lexer_errors.isl:8:24: error: unknown escape sequence '\q'
// EXPECT: lexer_errors.isl:9:23: error: \x used with no following hex digits
// EXPECT: lexer_errors.isl:10:23: error: octal escape sequence out of range (above \377)
// EXPECT: lexer_errors.isl:11:23: error: hex escape sequence out of range (above \xff)
// EXPECT: lexer_errors.isl:12:24: error: unexpected character '@'
// EXPECT: lexer_errors.isl:13:17: error: identifiers must begin with a letter (spec IV), not '_'
// EXPECT: lexer_errors.isl:14:23: error: unexpected character '$'
