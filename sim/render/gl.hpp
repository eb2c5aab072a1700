#pragma once
// OpenGL 3.3 core entry points. libOSMesa exports every GL function itself, so they are linked
// directly; an EGL backend would load them with eglGetProcAddress instead.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
