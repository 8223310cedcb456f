// The one place that includes the OpenGL and OSMesa headers, with prototypes for GL 4.5.
//
// Debian's libOSMesa exports every GL entry point directly, so the prototypes link without a loader.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
