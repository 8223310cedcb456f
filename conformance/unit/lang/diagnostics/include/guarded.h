// A header with a classic include guard: a second #include of it adds nothing.
#ifndef GUARDED_H
#define GUARDED_H
uniform float guarded_value = 1;
#endif
