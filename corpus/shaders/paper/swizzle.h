// swizzle.h: channel-swizzle matrices for transform(FB, m), included by toon (Figure 3 of Peercy et
// al. 2000). Not printed in the paper; written by mpshade. ISL colours are row vectors and
// transform computes FB * m, so column j of m says where output channel j comes from: rgba_rrra
// copies red into red, green and blue and keeps alpha.
#ifndef SWIZZLE_H
#define SWIZZLE_H

uniform matrix rgba_rrra = matrix(1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1);
uniform matrix rgba_ggga = matrix(0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1);
uniform matrix rgba_aaaa = matrix(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1);

#endif
