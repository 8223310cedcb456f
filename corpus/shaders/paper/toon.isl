// Figure 3 of Peercy et al. 2000 (toon), as printed: an older-form table, transform(FB, m) and
// lookup(FB, t), and a parameter named "do" (not a keyword in ISL). OCR repair: the table's second
// entry closes with '}' (printed ')').
#include "swizzle.h"
table greentable = { {0,.2,0,1},
                     {0,.4,0,1} };
surface toon(uniform float do = 1.;
             uniform float edge = .25 ) {
  FB = environment("park.env");
  if (do > .5) {
    FB += edge;
    FB =transform(FB,rgba_rrra);
    FB =lookup(FB,greentable);
    FB += environment("sun");
  }
}
