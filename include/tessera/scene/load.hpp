// Loading scenes from files (A13): glTF 2.0 (.gltf with external or data-URI buffers and images,
// .glb), Wavefront OBJ with MTL materials, and PLY. Choices and alternatives: docs/adr/0007.
//
// Every loader returns a Scene that passes validate() (scene.hpp), in glTF's conventions (texture
// coordinates with t = 0 at the image's top row: OBJ and PLY v is flipped). Images are decoded with
// tessera's own PNG/JPEG readers (readImage / decodeImage), so the same limits apply to them.
//
// glTF 2.0: every accessor component type (with the normalized flag) converted to float, byteStride /
// interleaving, sparse accessors, all 7 primitive modes, TRS and matrix nodes, perspective and
// orthographic cameras, KHR_lights_punctual, KHR_texture_transform, every scene of the file (the
// default scene is the active one). Skins, morph targets and animations are ignored (the static
// bind pose is loaded; Scene::warnings says what was ignored). Required extensions other than those
// above are refused (Unsupported).
// OBJ/MTL: polygons fan-triangulated, negative (relative) indices, lines (l) and points (p), smooth
// area-weighted normals computed when the file has none, Windows '\' separators and letter case of
// texture file names forgiven, usemtl of an undefined material -> the default material (a warning).
// PLY: ascii, binary_little_endian and binary_big_endian; element vertex with x y z, optional nx ny nz,
// texture coordinates (s t, u v or texture_u texture_v) and colours (red green blue [alpha], uchar
// scaled by 1/255 or float); element face with a list property vertex_indices (or vertex_index) of any
// count and index type, polygons fanned; every other element and property skipped by its size. The
// header's counts are checked against the file's size before anything is allocated.
//
// Errors: tessera::Error whose message starts with the file's path and names the field, its value and
// the limit, e.g. "Box.gltf: accessors[2].count 1000 exceeds bufferViews[1] (byteLength 288)".
//   Io             a file (the scene, a .bin, a texture, an .mtl) cannot be opened or read;
//   Format         malformed content: bad JSON, a truncated GLB or PLY, an accessor past its buffer
//                  view, an index past the vertex count, a number that does not parse, a bad data URI;
//   LimitExceeded  a declared size above kMaxSceneFileBytes / kMaxSceneElements, refused before
//                  anything of that size is allocated;
//   Unsupported    a well-formed file using something not implemented (e.g. a required extension);
//   InvalidArgument an unknown file extension.
// No input file causes undefined behaviour (the broken-file corpus tests/data/broken/ runs under
// AddressSanitizer and UndefinedBehaviorSanitizer).
#pragma once

#include <cstdint>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene {

// Largest file (scene, buffer, image or material file) a loader reads: 1 GiB.
constexpr int64_t kMaxSceneFileBytes = int64_t{1} << 30;
// Largest count of vertices, indices or accessor elements in one primitive or accessor: 2^28.
constexpr int64_t kMaxSceneElements = int64_t{1} << 28;

// Loads `path`, choosing the reader by its extension, case-insensitively: .gltf and .glb (glTF 2.0),
// .obj, .ply. Any other extension: Error(InvalidArgument) naming the path and the extensions known.
Scene loadScene(const std::string& path);

Scene loadGltf(const std::string& path);  // .gltf or .glb (told apart by the file's first bytes)
Scene loadObj(const std::string& path);
Scene loadPly(const std::string& path);

}  // namespace tessera::scene
