// Call diagnostics: built-in signatures (spec VIII), user functions (spec XI), the isl+ boundary.
uniform float twice(uniform float x = 0) { return 2 * x; }
uniform float forever(uniform float x = 0) { return forever(x); }
surface call_errors(parameter float p = 1)
{
  uniform float u;
  u = sin(1, 2);
  u = atan();
  u = clamp(1, 2);
  u = frobnicate(1);
  u = noise(color(1, 1, 1, 1));
  FB = sin(FB);
  u = sin(u < 1);
  FB = texture(1);
  FB = specular(p, 1);
  u = twice(1, 2);
  u = twice(p);
  u = u(1);
  u = call_errors();
  setupLight(1);
  sin(1);
  FB = lookup(FB, 1);
}
// EXPECT: call_errors.isl:3:53: error: recursive call to 'forever': ISL functions cannot recurse (each call is expanded into passes)
// EXPECT: call_errors.isl:7:7: error: 'sin' takes 1 argument, but 2 were given
// EXPECT: call_errors.isl:8:7: error: 'atan' takes 1 or 2 arguments, but 0 were given
// EXPECT: call_errors.isl:9:7: error: 'clamp' takes 3 arguments, but 2 were given
// EXPECT: call_errors.isl:10:7: error: unknown function 'frobnicate'
// EXPECT: call_errors.isl:11:7: error: 'noise' is an isl+ built-in (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: call_errors.isl:12:8: error: 'sin' with arguments (varying color) (an isl+ extension: use --dialect isl+ or a .islp file)
// EXPECT: call_errors.isl:13:11: error: argument 1 ('r') of 'sin' must be a float of class parameter or earlier, not uniform relation
// EXPECT: call_errors.isl:14:8: error: no signature of 'texture' accepts (uniform float)
// EXPECT: note: candidate: varying color texture(uniform string texturename)
// EXPECT: note: candidate: varying color texture(uniform float texturearray[])
// EXPECT: note: candidate: varying color texture(uniform color texturearray[])
// EXPECT: call_errors.isl:15:17: error: argument 1 ('lightnum') of 'specular' must be a float of class uniform, not parameter float
// EXPECT: call_errors.isl:16:7: error: 'twice' takes 1 argument, but 2 were given
// EXPECT: call_errors.isl:2:15: note: 'twice' is defined here
// EXPECT: call_errors.isl:17:13: error: argument 1 ('x') of 'twice' must be uniform, but this value is parameter: uniform values are fixed when the shader is compiled
// EXPECT: call_errors.isl:18:7: error: 'u' is a variable, not a function
// EXPECT: call_errors.isl:6:17: note: declared here
// EXPECT: call_errors.isl:19:7: error: 'call_errors' is a shader and cannot be called
// EXPECT: call_errors.isl:21:3: error: the result of 'sin' is unused; assign it (FB = sin(...);)
// EXPECT: call_errors.isl:22:8: error: no signature of 'lookup' accepts (uniform float)
// EXPECT: note: candidate: varying color lookup(parameter float lut[])
// EXPECT: note: candidate: varying color lookup(parameter color lut[])
