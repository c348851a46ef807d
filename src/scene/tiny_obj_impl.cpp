// The one translation unit that compiles tinyobjloader (docs/adr/0007-scene-loaders.md), in single
// precision, so that it is built with the project's flags and sanitizers rather than linked from
// Debian's libtinyobjloader.so.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
