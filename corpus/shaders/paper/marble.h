// marble.h: the lookup table Figure 2 of Peercy et al. 2000 includes. The paper does not print this
// header; its contents are written by mpshade (plausibly): a colour ramp from white marble through
// grey veins, applied per channel by lookup(FB, tab).
#ifndef MARBLE_H
#define MARBLE_H

table tab = {{0.95, 0.93, 0.90, 1}, {0.90, 0.88, 0.85, 1}, {0.70, 0.68, 0.66, 1},
             {0.35, 0.33, 0.32, 1}, {0.80, 0.78, 0.75, 1}, {0.97, 0.96, 0.94, 1}};

#endif
