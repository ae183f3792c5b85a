// The one way Trillium includes OpenGL: the 4.5 core profile prototypes of <GL/glcorearb.h>.
//
// No loader: with glvnd, libOpenGL.so exports every core entry point up to 4.6 and dispatches
// to the vendor of the context that is current (EGL or GLX alike), so the prototypes resolve at
// link time against OpenGL::OpenGL. Extension entry points (none used today) would go through
// eglGetProcAddress. Include this header instead of any other GL header.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>  // IWYU pragma: export
