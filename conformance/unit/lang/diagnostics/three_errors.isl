// Three independent errors: all three are reported, and nothing else.
surface three_errors(uniform float scale_factor = 2)
{
  FB = texture("wood", scale_factor, 1, 2);
  FB *= undefined_color;
  uniform float u = FB;
}
// EXPECT: three_errors.isl:4:8: error: 'texture' takes 1, 2 or 3 arguments, but 4 were given
// EXPECT: three_errors.isl:5:9: error: use of undeclared identifier 'undefined_color'
// EXPECT: three_errors.isl:6:21: error: the initial value of 'u' must be a float, not a color (varying color)
