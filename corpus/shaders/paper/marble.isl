// Figure 2 of Peercy, Olano, Airey, Ungar (SIGGRAPH 2000): "SIMD Computation of a Shader", as printed,
// in the older ISL of the paper: FB = lookup(FB, tab), FB = diffuse without parentheses, FB += f(...).
// OCR repairs: "tX"/"X" are x (identifiers are case-sensitive), a stray '|' and margin marks dropped,
// and the body braces, which the figure omits, added.
#include "marble.h"
surface marble()
{
  varying color a;
  uniform string tx;
  uniform float x; x = 1/2;

  tx = "noisebw.tx";

  FB = texture(tx,scale(x,x,x));
  repeat(3) {
    x = x*.5;
    FB *= .5;
    FB += texture(tx,scale(x,x,x));
  }
  FB = lookup(FB,tab);
  a=FB;
  FB = diffuse;
  FB*=a;
  FB += environment("env");
}
