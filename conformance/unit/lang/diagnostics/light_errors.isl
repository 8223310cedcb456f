// Light shader diagnostics: lightVector is writable here, the lighting sums are not callable.
distantlight light_errors()
{
  lightVector = color(0, 0, 1, 0);
  FB = diffuse();
}
// EXPECT: light_errors.isl:5:8: error: 'diffuse' sums over the light shaders and cannot be called inside a light shader
