// More checker and folding diagnostics: element targets, chained values, strings, return values.
uniform float badreturn() { return "s"; }
parameter string stringfunction() { return "s"; }
uniform float stringformal(parameter string s = "a") { return 1; }
uniform float takes_two(uniform float a[2] = {1, 2}) { return a[0]; }
varying string vs;
surface more_errors(parameter float p = 1)
{
  varying color v;
  varying color vl = {1, 1, 1, 1};
  uniform float u;
  uniform color uc;
  uniform float three[3] = {1, 2, 3};
  uc[uc] = 1;
  uc[p] = 1;
  v[0] = 1;
  u[0] = 1;
  uc = u = color(1, 1, 1, 1);
  u = takes_two(three);
}
// EXPECT: more_errors.isl:2:36: error: the return value of 'badreturn' must be a float, not a string (uniform string)
// EXPECT: more_errors.isl:3:1: error: strings are always uniform (spec III)
// EXPECT: more_errors.isl:4:28: error: strings are always uniform (spec III)
// EXPECT: more_errors.isl:6:1: error: strings are always uniform (spec III), not varying
// EXPECT: more_errors.isl:10:22: error: the initial value of 'vl': a varying value cannot be initialised with a list
// EXPECT: more_errors.isl:14:6: error: an index of an assignment target must be a float, not uniform color
// EXPECT: more_errors.isl:15:6: error: an index of an assignment target must be uniform, but this value is parameter (spec VI: currently the index must be uniform)
// EXPECT: more_errors.isl:16:3: error: varying colors cannot be set by element
// EXPECT: more_errors.isl:17:3: error: cannot index uniform float
// EXPECT: more_errors.isl:18:3: error: the chained value (uniform color) cannot be assigned to uniform float
// EXPECT: more_errors.isl:19:17: error: argument 1 ('a') of 'takes_two' must be uniform float[2], not uniform float[3]
