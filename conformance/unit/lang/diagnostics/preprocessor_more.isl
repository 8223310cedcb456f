// More preprocessor diagnostics.
#ifndef
#endif
#elif Y
// EXPECT: preprocessor_more.isl:2:2: error: #ifndef needs a macro name
// EXPECT: preprocessor_more.isl:4:1: error: #elif is not supported; use #ifdef or #ifndef
