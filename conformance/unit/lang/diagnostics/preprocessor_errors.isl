// Preprocessor diagnostics; the guarded and once-only headers are included twice without error.
#include "include/missing.h"
#include nothing
#define
#define F(x) x
#frobnicate
#if 1
#endif
#endif
#else
#define A 1
#define A 2
#pragma weird
#undef
#ifdef
#endif
#include "include/self.h"
#ifdef A extra
#else
#else
#endif
#include "include/guarded.h"
#include "include/guarded.h"
#include "include/once.h"
#include "include/once.h"
#include ""
#include <nothing.h>
#include <unclosed
#include "include/guarded.h" x
#include "include/bad_body.h"
#ifdef NOT_DEFINED
#frobnicate_in_skipped_branch_is_ignored
surface skipped() { FB = 1; }
// EXPECT: preprocessor_errors.isl:2:1: error: 'include/missing.h' file not found (searched: conformance/unit/lang/diagnostics/include/missing.h, conformance/unit/lang/diagnostics/include/include/missing.h)
// EXPECT: preprocessor_errors.isl:3:1: error: #include expects "FILENAME" or <FILENAME>
// EXPECT: preprocessor_errors.isl:4:2: error: #define needs a macro name
// EXPECT: preprocessor_errors.isl:5:10: error: function-like macros are not supported (only object-like #define)
// EXPECT: preprocessor_errors.isl:6:2: error: unknown preprocessor directive '#frobnicate'
// EXPECT: preprocessor_errors.isl:7:1: error: #if is not supported; use #ifdef or #ifndef
// EXPECT: preprocessor_errors.isl:9:1: error: #endif without #ifdef or #ifndef
// EXPECT: preprocessor_errors.isl:10:1: error: #else without #ifdef or #ifndef
// EXPECT: preprocessor_errors.isl:12:9: warning: 'A' redefined
// EXPECT: preprocessor_errors.isl:11:9: note: previous definition is here
// EXPECT: preprocessor_errors.isl:13:1: warning: unknown #pragma ignored
// EXPECT: preprocessor_errors.isl:14:2: error: #undef needs a macro name
// EXPECT: preprocessor_errors.isl:15:2: error: #ifdef needs a macro name
// EXPECT: self.h:2:1: error: #include of 'self.h' includes itself (include cycle)
// EXPECT: preprocessor_errors.isl:18:10: warning: extra tokens at end of #ifdef directive
// EXPECT: preprocessor_errors.isl:20:1: error: #else after #else
// EXPECT: preprocessor_errors.isl:26:1: error: empty file name in #include
// EXPECT: preprocessor_errors.isl:27:1: error: 'nothing.h' file not found (searched: conformance/unit/lang/diagnostics/include/nothing.h)
// EXPECT: preprocessor_errors.isl:28:1: error: missing '>' in #include <file>
// EXPECT: preprocessor_errors.isl:29:30: warning: extra tokens at end of #include directive
// EXPECT: preprocessor_errors.isl:31:1: error: unterminated conditional directive (missing #endif)
// EXPECT: bad_body.h:2:29: error: the initial value of 'from_header' must be a float, not a string (uniform string)
