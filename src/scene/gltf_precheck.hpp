// Checks made before a glTF file is handed to tinygltf 2.7, for what tinygltf trusts:
//   - the GLB container (glTF 2.0 section 4.4): tinygltf's BIN chunk test forgets the 8-byte chunk
//     header, so a crafted length makes it read past the file;
//   - the JSON text, parsed once with nlohmann::json to report syntax errors with line and column;
//   - images stored in buffer views: tinygltf takes &buffer.data[view.byteOffset] and byteLength
//     bytes from it without a range check.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace tessera::scene::detail {

// The JSON chunk of a GLB file after checking its header and chunk table; throws Error(Format)
// naming `file` and the field (magic, version, length, chunk length or type).
std::span<const uint8_t> checkGlbContainer(const std::string& file, std::span<const uint8_t> bytes);

// Parses `json` (the .gltf file or the GLB JSON chunk) and checks every images[i].bufferView range
// against the declared bufferViews and buffers byteLength; throws Error(Format).
void precheckGltfJson(const std::string& file, std::span<const uint8_t> json);

}  // namespace tessera::scene::detail
