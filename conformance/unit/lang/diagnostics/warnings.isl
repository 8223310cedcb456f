// Warnings: legal but dubious code. The last three come from uniform folding.
surface warnings(uniform float k = 1)
{
  varying color saved;
  uniform float u = 1;
  ;
  if (FB[0] > 0.5) {
    saved = FB;
    u = 2;
  }
  FB = saved;
  FB *= u;
  FB += saved;
  FB = k / 0;
  uniform float arr[2] = {1, 2};
  FB = arr[2];
  uniform color c = color(1, 2, 3, 4);
  FB = c[4];
  uniform matrix m = 1;
  FB = m[4][1];
  FB = m[5];
}
// EXPECT: warnings.isl:6:3: warning: empty statement
// EXPECT: warnings.isl:11:8: warning: 'saved' is read after a varying 'if' that assigns it; its value here is undefined (spec X: use it only inside the if)
// EXPECT: warnings.isl:8:5: note: assigned here, inside the varying 'if'
// EXPECT: warnings.isl:12:9: warning: 'u' is read after a varying 'if' that assigns it; its value here is undefined (spec X: use it only inside the if)
// EXPECT: warnings.isl:9:5: note: assigned here, inside the varying 'if'
// EXPECT: warnings.isl:14:8: warning: division by zero in a uniform expression (the result is infinite or NaN)
// EXPECT: warnings.isl:16:12: warning: array index 2 is outside 0..1 (the spec leaves the result undefined)
// EXPECT: warnings.isl:18:10: warning: color channel index 4 is outside 0..3 (the spec leaves the result undefined)
// EXPECT: warnings.isl:20:8: warning: matrix element index 17 is outside 0..15 (the spec leaves the result undefined)
// EXPECT: warnings.isl:21:10: warning: matrix row index 5 is outside 0..3 (the spec leaves the result undefined)
