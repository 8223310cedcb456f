// Assignment diagnostics: the FB forms (spec VII.A), varying variables, element assignment (spec V, VI).
surface assign_errors(parameter color pc = 1; parameter matrix pm = 1)
{
  varying color v;
  uniform float u;
  uniform color uc;
  uniform string s;
  parameter float pfa[2] = {1, 2};
  FB /= 2;
  FB.r = diffuse();
  FB += blend(v);
  v = texture("t");
  v += FB;
  FB.rg = pc;
  FB.gr = pc;
  FB.rgbx = pc;
  u.r = 1;
  FB[0] = 1;
  pi = 3;
  lightVector = pc;
  pc[0] = 1;
  pm[0] = pc;
  pfa[0] = 1;
  s += "x";
  uniform matrix um;
  um /= 2;
  pfa = pfa;
  u = pc[0];
  u = v;
  FB.r = v[0];
  assign_errors = 1;
  nothing = 1;
  1 = u;
  FB = u = 1;
  FB = v + v;
  FB = blend(texture("t"));
  FB = -v;
}
// EXPECT: assign_errors.isl:9:3: error: 'FB /= value' (an isl+ extension: use --dialect isl+ or a .islp file); isl assigns into FB with =, +=, -= and *=
// EXPECT: assign_errors.isl:10:10: error: the result of 'diffuse' can only be assigned to all of FB (spec VII.A: FB.r = f() is not allowed)
// EXPECT: assign_errors.isl:11:9: error: 'blend' can only be assigned with 'FB = blend(...)'; save FB in a variable first to combine (spec VII.A)
// EXPECT: assign_errors.isl:12:3: error: in isl a varying variable can only be assigned FB ('v = FB', spec VII.A) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: assign_errors.isl:13:3: error: in isl a varying variable can only be assigned FB ('v = FB', spec VII.A) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: assign_errors.isl:15:3: error: invalid channel mask '.gr': use the letters r, g, b, a in that order, each at most once
// EXPECT: assign_errors.isl:16:3: error: invalid channel mask '.rgbx': use the letters r, g, b, a in that order, each at most once
// EXPECT: assign_errors.isl:17:3: error: channel masks (.r) apply only to FB
// EXPECT: assign_errors.isl:18:3: error: assign FB channels with a channel mask (FB.r = value), not FB[i]
// EXPECT: assign_errors.isl:19:3: error: cannot assign to 'pi': it is predefined and read-only
// EXPECT: assign_errors.isl:20:3: error: lightVector can only be changed inside a light shader
// EXPECT: assign_errors.isl:21:3: error: parameter color values cannot be set by element (spec VI.B, VI.C)
// EXPECT: assign_errors.isl:22:3: error: parameter matrix values cannot be set by element (spec VI.B, VI.C)
// EXPECT: assign_errors.isl:24:3: error: strings can only be assigned with '='
// EXPECT: assign_errors.isl:26:3: error: matrices cannot be divided ('/=' is not defined for matrices, spec V.C)
// EXPECT: assign_errors.isl:27:3: error: cannot assign a whole array; assign its elements
// EXPECT: assign_errors.isl:28:7: error: the value assigned with '=' into 'u' must be uniform, but this value is parameter: uniform values are fixed when the shader is compiled
// EXPECT: assign_errors.isl:29:7: error: cannot assign a varying value to uniform float 'u'
// EXPECT: assign_errors.isl:30:10: error: in isl a framebuffer channel FB[i] can only be compared with a value (if (FB[0] > 0.5) ...) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: assign_errors.isl:31:3: error: cannot assign to 'assign_errors': it is a function
// EXPECT: assign_errors.isl:32:3: error: use of undeclared identifier 'nothing'
// EXPECT: assign_errors.isl:33:3: error: cannot assign to this expression (assign to a variable, an element, or FB)
// EXPECT: assign_errors.isl:34:3: error: a chained assignment (a = b = value) can only set uniform and parameter values
// EXPECT: assign_errors.isl:35:8: error: arithmetic on varying values (an isl+ extension: use --dialect isl+ or a .islp file); isl combines varying values only through FB (FB += v, FB *= v)
// EXPECT: assign_errors.isl:36:14: error: in isl argument 1 ('v') of 'blend' must be FB, a varying variable, or a uniform or parameter value (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: assign_errors.isl:37:8: error: arithmetic on varying values (an isl+ extension: use --dialect isl+ or a .islp file); isl combines varying values only through FB (FB += v, FB *= v)
