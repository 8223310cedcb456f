// Parser diagnostics: every statement has one independent error, and parsing resumes after each.
surface syntax_errors()
{
  uniform color k;
  uniform float x;
  FB = ;
  FB = color(1, 2;
  uniform float;
  float y = 1;
  uniform z = 1;
  FB + 1;
  else FB = 1;
  if (FB[0] > 0 FB = 1;
  FB = 1 2;
  FB = -+1;
  FB.r = 1 +;
  FB = k.;
  k[1 = 2;
  table t = {1};
  x = x += 1;
  FB = color;
  FB = color(1 2);
  FB = (1;
  uniform float q[2] = {1, 2;
  uniform float r[2.5];
  uniform float s[n];
}
)
surface (
uniform float f(uniform float a = 1) return a;
uniform float g(x) { return 1; }
uniform float h(uniform float) { return 1; }
uniform float i(uniform float a = 1 uniform float b = 2) { return a; }
table 5;
table t2 = 5;
table t3 5;
uniform float j() { return 1 1; }
surface s4 { }
table t5 = {1}
uniform float after_table = 1;
// EXPECT: syntax_errors.isl:6:8: error: expected an expression, found ';'
// EXPECT: syntax_errors.isl:7:18: error: expected ')' to close the arguments of 'color', found ';'
// EXPECT: syntax_errors.isl:8:16: error: expected a variable name, found ';'
// EXPECT: syntax_errors.isl:9:3: error: declaration needs a data class (uniform, parameter or varying) before 'float'
// EXPECT: syntax_errors.isl:10:11: error: expected a type (float, color, matrix or string), found identifier 'z'
// EXPECT: syntax_errors.isl:11:9: error: expected an assignment operator (=, +=, -=, *=, /=) after the expression, found ';'
// EXPECT: syntax_errors.isl:12:3: error: 'else' without a matching 'if'
// EXPECT: syntax_errors.isl:13:17: error: expected ')' to close the 'if' condition, found identifier 'FB'
// EXPECT: syntax_errors.isl:14:10: error: expected ';' after the assignment, found number '2'
// EXPECT: syntax_errors.isl:15:9: error: ISL has no unary '+'
// EXPECT: syntax_errors.isl:16:13: error: expected an expression, found ';'
// EXPECT: syntax_errors.isl:17:10: error: expected channel letters (r, g, b, a) after '.', found ';'
// EXPECT: syntax_errors.isl:18:7: error: expected ']' to close the index, found '='
// EXPECT: syntax_errors.isl:19:3: error: a table must be declared at file scope
// EXPECT: syntax_errors.isl:20:9: error: a chained assignment can only use '='
// EXPECT: syntax_errors.isl:21:13: error: expected '(' after 'color'
// EXPECT: syntax_errors.isl:22:16: error: expected ',' or ')' in the arguments of 'color', found number '2'
// EXPECT: syntax_errors.isl:23:10: error: expected ')' to close the parenthesis, found ';'
// EXPECT: syntax_errors.isl:24:29: error: expected '}' at the end of the initialiser list, found ';'
// EXPECT: syntax_errors.isl:25:19: error: array size must be an integer constant between 1 and 65536
// EXPECT: syntax_errors.isl:26:19: error: array size must be an integer constant, found identifier 'n'
// EXPECT: syntax_errors.isl:28:1: error: expected a declaration or a shader or function definition, found ')'
// EXPECT: syntax_errors.isl:29:9: error: expected a name for the shader, found '('
// EXPECT: syntax_errors.isl:30:38: error: expected '{' to begin the body of 'f', found 'return'
// EXPECT: syntax_errors.isl:31:17: error: expected a formal parameter declaration, found identifier 'x'
// EXPECT: syntax_errors.isl:32:30: error: expected a parameter name, found ')'
// EXPECT: syntax_errors.isl:33:37: error: expected ')' at the end of the formal parameters, found 'uniform'
// EXPECT: syntax_errors.isl:34:7: error: expected a table name after 'table', found number '5'
// EXPECT: syntax_errors.isl:35:12: error: expected '{' to begin the table entries, found number '5'
// EXPECT: syntax_errors.isl:36:10: error: expected '=' after the table name, found number '5'
// EXPECT: syntax_errors.isl:37:30: error: expected ';' after the return value, found number '1'
// EXPECT: syntax_errors.isl:38:12: error: expected '(' after the function name, found '{'
// EXPECT: syntax_errors.isl:40:1: error: expected ';' after the table, found 'uniform'
