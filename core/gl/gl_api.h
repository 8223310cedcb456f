// The one place that includes the OpenGL and OSMesa headers, with prototypes for GL 4.5.
//
// Debian's libOSMesa exports almost every GL entry point directly, so the prototypes link without a
// loader; the few it does not export are fetched in gl_entry_points.h.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
