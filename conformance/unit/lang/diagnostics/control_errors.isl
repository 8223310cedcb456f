// Statement diagnostics: conditions, repeat counts, the return rules (spec X, XI), the isl boundary.
uniform float early(uniform float x = 0)
{
  return x;
  x = 1;
  return x;
}
uniform float nested(uniform float x = 0)
{
  if (x > 0) return x;
  return 0;
}
surface control_errors()
{
  uniform color c;
  repeat (c) FB = 1;
  repeat (1 < 2) FB = 1;
  repeat (FB[0]) FB = 1;
  while (1 < 2) FB = 1;
  if (FB[0] > FB[1]) FB = 1;
  if (FB[0] > 0 && FB[1] > 0) FB = 1;
  if (!(FB[0] > 0)) FB = 1;
  return;
}
// EXPECT: control_errors.isl:4:3: error: return can only be the last statement of a function (spec XI)
// EXPECT: control_errors.isl:10:14: error: return can only be the last statement of a function (spec XI)
// EXPECT: control_errors.isl:16:11: error: the count of 'repeat' must be a float, not uniform color
// EXPECT: control_errors.isl:17:11: error: 'repeat' takes a count, not a relation
// EXPECT: control_errors.isl:18:11: error: in isl a framebuffer channel FB[i] can only be compared with a value (if (FB[0] > 0.5) ...) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: control_errors.isl:19:3: error: while loops are not part of isl (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: control_errors.isl:20:7: error: in isl a varying relation has the form FB[channel] > value, with a uniform or parameter float value (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: control_errors.isl:21:7: error: combining varying relations with '&&' (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: control_errors.isl:22:7: error: '!' on a varying relation (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: control_errors.isl:23:3: error: return needs a value (spec XI: 'return value;')
