// Figure 3 of Peercy et al. 2000 (shipRockRot): rot spreading over a rock over time. The figure elides
// the parameters ("..."); mpshade declares the three textures the body uses. Older forms: several
// names in one declaration (varying color a, b, c), FB = diffuse without parentheses, FB op= texture.
// OCR repairs: "¢ = FB" is c = FB, "co s" is cos, "tl" is t1, and the closing brace is added.
#include "threshtab.h"

surface shipRockRot(uniform string rot = "rot"; uniform string t1 = "rock"; uniform string t2 = "moss") {
  varying color a, b, c;
  FB = texture(rot); FB *=.5;
  FB += .32*(1-cos(.08*frame));
  FB = lookup(FB,mtab); c = FB;
  FB = color(1,1,1,1); FB -=c;
  FB *= texture(t1); a = FB;
  FB = texture(t2);
  FB *= texture(rot);
  FB = diffuse;
  FB *= color(.5,.2,0,1); b = FB;
  FB = specular(30.);
  FB += b; FB *= texture(t2);
  FB *=c; FB += a;
}
