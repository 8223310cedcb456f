// Diagnostics that only evaluation of the uniform part can find.
surface fold_errors()
{
  uniform float ch = 4;
  if (FB[ch] > 0.5) FB = 1;
  repeat (1e9) FB *= 0.5;
}
// EXPECT: fold_errors.isl:5:10: error: framebuffer channel index 4 is not 0 (red) to 3 (alpha)
// EXPECT: fold_errors.isl:6:11: warning: repeat count 1000000000 is too large to unroll
