// threshtab.h: the table shipRockRot (Figure 3 of Peercy et al. 2000) includes. Not printed in the
// paper; written by mpshade (plausibly): a threshold ramp that turns the rot texture into a sharp
// mask, 0 below about 0.45 and 1 above about 0.55.
#ifndef THRESHTAB_H
#define THRESHTAB_H

table mtab = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0},
              {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}, {1, 1, 1, 1}};

#endif
