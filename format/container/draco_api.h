// The exported entry points of libtrillium_format_draco.so (built with hidden visibility, so
// that nothing of Draco leaks out: draco_mesh.h says why).
#pragma once

#define TRILLIUM_FORMAT_DRACO_API __attribute__((visibility("default")))
