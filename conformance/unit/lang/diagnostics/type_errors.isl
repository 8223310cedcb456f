// Type diagnostics of expressions (spec V-VII): operands, relations, indexes, names.
surface type_errors(uniform string name = "t"; uniform color c = 1; uniform matrix m = 1)
{
  uniform float a;
  uniform float b = name + 1;
  uniform color d = c * m;
  uniform matrix e = m / m;
  uniform float f = -name;
  if (!a) FB = 1;
  if (a && a > 1) FB = 1;
  if (name < name) FB = 1;
  if (c == name) FB = 1;
  if (a) FB = 1;
  a = a[0];
  a = c[c];
  a = undefined_name;
  a = sin;
  a = {1, 2};
  a = (a < 1);
  a = type_errors;
  FB = FB.rgb;
  if (c < 1) FB = 1;
  if (m == 1) FB = 1;
  parameter float p = 1;
  uniform float ufa[2] = {1, 2};
  a = ufa[p];
  a = ufa;
  a = p;
}
// EXPECT: type_errors.isl:5:21: error: invalid operands to '+': uniform string and uniform float
// EXPECT: type_errors.isl:6:21: error: invalid operands to '*': uniform color and uniform matrix (a color and a matrix do not combine)
// EXPECT: type_errors.isl:7:22: error: matrices cannot be divided (spec V.C has +, - and * for matrices)
// EXPECT: type_errors.isl:8:21: error: cannot negate uniform string
// EXPECT: type_errors.isl:9:7: error: the operand of '!' must be a relation (a comparison), not uniform float
// EXPECT: type_errors.isl:10:7: error: the operands of '&&' must be relations (comparisons), not uniform float
// EXPECT: type_errors.isl:11:7: error: '<' compares floats; string values can only be compared with == and !=
// EXPECT: type_errors.isl:12:7: error: cannot compare uniform color with uniform string
// EXPECT: type_errors.isl:13:7: error: the condition of 'if' must be a relation (a comparison such as x > 0.5), not uniform float
// EXPECT: type_errors.isl:14:7: error: cannot index uniform float (only colors, matrices and arrays)
// EXPECT: type_errors.isl:15:9: error: an index must be a float, not uniform color
// EXPECT: type_errors.isl:16:7: error: use of undeclared identifier 'undefined_name'
// EXPECT: type_errors.isl:17:7: error: 'sin' is a built-in function; call it with (...)
// EXPECT: type_errors.isl:18:7: error: a {…} list can only be the initial value of a declaration
// EXPECT: type_errors.isl:19:8: error: a relation cannot be used as a value (the value assigned with '=' into 'a'): relations are only conditions of if, and cannot be stored
// EXPECT: type_errors.isl:20:7: error: 'type_errors' is a function; call it with (...)
// EXPECT: type_errors.isl:21:8: error: a channel mask such as FB.rgb can only be the target of an assignment
// EXPECT: type_errors.isl:22:7: error: '<' compares floats; color values can only be compared with == and !=
// EXPECT: type_errors.isl:26:11: error: an array index must be uniform, but this value is parameter (spec VI: currently the index must be uniform)
// EXPECT: type_errors.isl:27:7: error: the value assigned with '=' into 'a' must be uniform float, not uniform float[2]
// EXPECT: type_errors.isl:28:7: error: the value assigned with '=' into 'a' must be uniform, but this value is parameter: uniform values are fixed when the shader is compiled
