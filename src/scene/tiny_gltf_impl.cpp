// The one translation unit that compiles tinygltf (docs/adr/0007-scene-loaders.md). Built here rather
// than linked from Debian's libtinygltf.so so that no stb_image code is compiled in (images are
// decoded by tessera's own readers through a loader callback), external images are not read by
// tinygltf (the loader resolves and reads them itself, with its limits and error messages), and the
// parser is instrumented under ASan/UBSan with the rest of the loaders.
#define TINYGLTF_IMPLEMENTATION
#include "scene/tiny_gltf_config.hpp"
