// A header that includes itself: the preprocessor must refuse the cycle, not loop.
#include "self.h"
