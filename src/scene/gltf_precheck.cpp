#include "scene/gltf_precheck.hpp"

#include <cstring>

#include <nlohmann/json.hpp>

#include <tessera/core/error.hpp>

#include "scene/load_util.hpp"

namespace tessera::scene::detail {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

[[noreturn]] void bad(const std::string& file, const std::string& message) {
  fail(ErrorCode::Format, file, message);
}

// A non-negative integer member of `o`, or -1 when absent or not one.
int64_t unsignedMember(const nlohmann::json& o, const char* key) {
  const auto it = o.find(key);
  if (it == o.end() || !it->is_number_unsigned()) return -1;
  const uint64_t v = it->get<uint64_t>();
  return v > uint64_t(INT64_MAX) ? INT64_MAX : int64_t(v);
}

}  // namespace

std::span<const uint8_t> checkGlbContainer(const std::string& file, std::span<const uint8_t> bytes) {
  if (bytes.size() < 20)
    bad(file, "GLB header truncated: " + std::to_string(bytes.size()) + " bytes (at least 20 needed)");
  if (le32(bytes.data()) != kGlbMagic) bad(file, "GLB magic is not 'glTF'");
  const uint32_t version = le32(bytes.data() + 4);
  if (version != 2) bad(file, "GLB version " + std::to_string(version) + " is not 2");
  const uint32_t length = le32(bytes.data() + 8);
  if (length != bytes.size())
    bad(file, "GLB length " + std::to_string(length) + " does not match the file size " +
                  std::to_string(bytes.size()) + (length > bytes.size() ? " (truncated file)" : ""));
  std::span<const uint8_t> json;
  size_t offset = 12;
  for (int chunk = 0; offset < length; ++chunk) {
    const std::string name = "GLB chunk " + std::to_string(chunk);
    if (length - offset < 8) bad(file, name + " header truncated at byte " + std::to_string(offset));
    const uint32_t chunkLength = le32(bytes.data() + offset);
    const uint32_t chunkType = le32(bytes.data() + offset + 4);
    if (chunkLength > length - offset - 8)
      bad(file, name + " length " + std::to_string(chunkLength) + " exceeds the " +
                    std::to_string(length - offset - 8) + " bytes left in the file");
    if (chunkLength % 4 != 0)
      bad(file, name + " length " + std::to_string(chunkLength) + " is not a multiple of 4");
    if (chunk == 0) {
      if (chunkType != kChunkJson) bad(file, "GLB chunk 0 type is not JSON");
      json = bytes.subspan(offset + 8, chunkLength);
    } else if (chunk == 1 && chunkType != kChunkBin) {
      bad(file, "GLB chunk 1 type is not BIN");
    }
    offset += 8 + size_t(chunkLength);
  }
  if (json.empty()) bad(file, "GLB has no JSON chunk");
  return json;
}

void precheckGltfJson(const std::string& file, std::span<const uint8_t> text) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (bracket != std::string::npos) what.erase(0, bracket + 2);  // drop "[json.exception.parse_error.101]"
    bad(file, "invalid JSON: " + what);
  }
  if (!root.is_object()) bad(file, "the JSON root is not an object");

  const auto arrayOf = [&](const char* key) -> const nlohmann::json* {
    const auto it = root.find(key);
    return it != root.end() && it->is_array() ? &*it : nullptr;
  };
  const nlohmann::json* images = arrayOf("images");
  if (!images) return;
  const nlohmann::json* views = arrayOf("bufferViews");
  const nlohmann::json* buffers = arrayOf("buffers");
  for (size_t i = 0; i < images->size(); ++i) {
    const nlohmann::json& image = (*images)[i];
    if (!image.is_object() || !image.contains("bufferView")) continue;
    const std::string name = "images[" + std::to_string(i) + "].bufferView";
    const int64_t v = unsignedMember(image, "bufferView");
    if (v < 0 || !views || size_t(v) >= views->size())
      bad(file, name + " " + image["bufferView"].dump() + " is out of range (" +
                    std::to_string(views ? views->size() : 0) + " bufferViews)");
    const nlohmann::json& view = (*views)[size_t(v)];
    const std::string viewName = "bufferViews[" + std::to_string(v) + "]";
    if (!view.is_object()) bad(file, viewName + " is not an object");
    const int64_t b = unsignedMember(view, "buffer");
    if (b < 0 || !buffers || size_t(b) >= buffers->size() || !(*buffers)[size_t(b)].is_object())
      bad(file, viewName + ".buffer is missing or out of range");
    const int64_t offset = std::max<int64_t>(0, unsignedMember(view, "byteOffset"));
    const int64_t length = unsignedMember(view, "byteLength");
    const int64_t bufferLength = unsignedMember((*buffers)[size_t(b)], "byteLength");
    if (length < 0 || bufferLength < 0 || offset > bufferLength || length > bufferLength - offset)
      bad(file, name + ": " + viewName + " (byteOffset " + std::to_string(offset) + ", byteLength " +
                    std::to_string(length) + ") exceeds buffers[" + std::to_string(b) + "] (byteLength " +
                    std::to_string(bufferLength) + ")");
  }
}

}  // namespace tessera::scene::detail
