// tinygltf's configuration, the same in every translation unit that includes it (the macros change
// the TinyGLTF class, so they must agree): no stb_image, no image writing, no external image reading.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
