#include "scene/gltf_accessors.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include <tessera/core/error.hpp>
#include <tessera/scene/load.hpp>

#include "scene/load_util.hpp"

namespace tessera::scene::detail {
namespace {

static_assert(std::endian::native == std::endian::little, "glTF data is little-endian; so is the reader");

// Accessors without a buffer view are all zeros (or sparse substitutions into zeros): their size is not
// backed by any bytes of the file, so they get a tighter limit than kMaxSceneElements.
constexpr size_t kMaxImplicitElements = size_t{1} << 20;

std::string at(const char* array, int64_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

int componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT (5124) is not allowed in glTF 2.0 accessors; DOUBLE is tinygltf's own
  }
}

int componentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;  // matrices: not vertex attributes or indices
  }
}

template <class T> T load(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// glTF 2.0 section 3.11 (normalized integers): f = max(c / (2^(b-1) - 1), -1) signed, c / (2^b - 1)
// unsigned.
float toFloat(int type, bool normalized, const uint8_t* p) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float c = float(load<int8_t>(p));
      return normalized ? std::max(c / 127.0f, -1.0f) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float c = float(load<uint8_t>(p));
      return normalized ? c / 255.0f : c;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float c = float(load<int16_t>(p));
      return normalized ? std::max(c / 32767.0f, -1.0f) : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float c = float(load<uint16_t>(p));
      return normalized ? c / 65535.0f : c;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      const float c = float(load<uint32_t>(p));
      return normalized ? c / 4294967295.0f : c;
    }
    default: return load<float>(p);
  }
}

uint32_t toIndex(int type, const uint8_t* p) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<uint16_t>(p);
    default: return load<uint32_t>(p);
  }
}

}  // namespace

void GltfAccessors::fail(const std::string& message) const {
  detail::fail(ErrorCode::Format, file_, message);
}

std::span<const uint8_t> GltfAccessors::viewBytes(int index, const std::string& use) const {
  if (index < 0 || size_t(index) >= model_.bufferViews.size())
    fail(use + ": bufferView " + std::to_string(index) + " is out of range (" +
         std::to_string(model_.bufferViews.size()) + " bufferViews)");
  const tinygltf::BufferView& view = model_.bufferViews[size_t(index)];
  const std::string name = at("bufferViews", index);
  if (view.buffer < 0 || size_t(view.buffer) >= model_.buffers.size())
    fail(name + ".buffer " + std::to_string(view.buffer) + " is out of range (" +
         std::to_string(model_.buffers.size()) + " buffers)");
  const std::vector<unsigned char>& data = model_.buffers[size_t(view.buffer)].data;
  // Compared as offset <= size and length <= size - offset, so no sum can overflow.
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
    fail(name + " (byteOffset " + std::to_string(view.byteOffset) + ", byteLength " +
         std::to_string(view.byteLength) + ") exceeds buffers[" + std::to_string(view.buffer) +
         "] (byteLength " + std::to_string(data.size()) + ")");
  if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0))
    fail(name + ".byteStride " + std::to_string(view.byteStride) + " is not a multiple of 4 in [4, 252]");
  return {data.data() + view.byteOffset, view.byteLength};
}

const tinygltf::Accessor& GltfAccessors::accessor(int index, const std::string& use) const {
  if (index < 0 || size_t(index) >= model_.accessors.size())
    fail(use + ": accessor " + std::to_string(index) + " is out of range (" +
         std::to_string(model_.accessors.size()) + " accessors)");
  return model_.accessors[size_t(index)];
}

size_t GltfAccessors::count(int index, const std::string& use) const { return accessor(index, use).count; }

GltfAccessors::Raw GltfAccessors::readRaw(int index, const std::string& use) const {
  const tinygltf::Accessor& a = accessor(index, use);
  const std::string name = at("accessors", index);
  Raw raw;
  raw.componentType = a.componentType;
  raw.components = componentCount(a.type);
  raw.count = a.count;
  raw.normalized = a.normalized;
  const size_t size = size_t(componentSize(a.componentType));
  if (size == 0)
    fail(name + ".componentType " + std::to_string(a.componentType) + " is not a glTF component type");
  if (raw.components == 0)
    fail(name + ".type " + std::to_string(a.type) + " is not SCALAR or VEC2..4 (" + use + ")");
  if (a.count == 0) fail(name + ".count is 0 (at least 1 is required)");
  if (a.count > size_t(kMaxSceneElements))
    throw Error(ErrorCode::LimitExceeded, file_ + ": " + name + ".count " + std::to_string(a.count) +
                                              " is above the limit of " + std::to_string(kMaxSceneElements));
  const size_t elementBytes = size * size_t(raw.components);

  if (a.bufferView >= 0) {
    const std::span<const uint8_t> bytes = viewBytes(a.bufferView, name + ".bufferView");
    const int declaredStride = model_.bufferViews[size_t(a.bufferView)].byteStride;
    const size_t stride = declaredStride ? size_t(declaredStride) : elementBytes;
    if (stride < elementBytes)
      fail(at("bufferViews", a.bufferView) + ".byteStride " + std::to_string(stride) + " is below the " +
           std::to_string(elementBytes) + "-byte elements of " + name);
    // count <= 2^28 and stride <= 252, so the product fits; byteOffset is compared first.
    const size_t span = stride * (a.count - 1) + elementBytes;
    if (a.byteOffset > bytes.size() || span > bytes.size() - a.byteOffset)
      fail(name + ".count " + std::to_string(a.count) + " exceeds " + at("bufferViews", a.bufferView) +
           " (byteLength " + std::to_string(bytes.size()) + "; needs " + std::to_string(a.byteOffset + span) +
           " bytes from byteOffset " + std::to_string(a.byteOffset) + " with stride " +
           std::to_string(stride) + ")");
    raw.packed.resize(a.count * elementBytes);
    for (size_t i = 0; i < a.count; ++i)
      std::memcpy(raw.packed.data() + i * elementBytes, bytes.data() + a.byteOffset + i * stride,
                  elementBytes);
  } else {
    if (a.count > kMaxImplicitElements)
      throw Error(ErrorCode::LimitExceeded, file_ + ": " + name + ".count " + std::to_string(a.count) +
                                                " without a bufferView is above the limit of " +
                                                std::to_string(kMaxImplicitElements));
    raw.packed.assign(a.count * elementBytes, 0);
  }

  if (a.sparse.isSparse) {
    const std::string sparse = name + ".sparse";
    const int n = a.sparse.count;
    if (n < 1 || size_t(n) > a.count)
      fail(sparse + ".count " + std::to_string(n) + " is not in [1, " + std::to_string(a.count) + "]");
    const int indexType = a.sparse.indices.componentType;
    if (indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(sparse + ".indices.componentType " + std::to_string(indexType) +
           " is not an unsigned integer type");
    const size_t indexBytes = size_t(componentSize(indexType));
    const std::span<const uint8_t> ib =
        viewBytes(a.sparse.indices.bufferView, sparse + ".indices.bufferView");
    const std::span<const uint8_t> vb = viewBytes(a.sparse.values.bufferView, sparse + ".values.bufferView");
    const int64_t io = a.sparse.indices.byteOffset, vo = a.sparse.values.byteOffset;
    if (io < 0 || uint64_t(io) + uint64_t(n) * indexBytes > ib.size())
      fail(sparse + ".indices (byteOffset " + std::to_string(io) + ", " + std::to_string(n) +
           " indices) exceeds " + at("bufferViews", a.sparse.indices.bufferView) + " (byteLength " +
           std::to_string(ib.size()) + ")");
    if (vo < 0 || uint64_t(vo) + uint64_t(n) * elementBytes > vb.size())
      fail(sparse + ".values (byteOffset " + std::to_string(vo) + ", " + std::to_string(n) +
           " values) exceeds " + at("bufferViews", a.sparse.values.bufferView) + " (byteLength " +
           std::to_string(vb.size()) + ")");
    int64_t previous = -1;
    for (int k = 0; k < n; ++k) {
      const uint32_t target = toIndex(indexType, ib.data() + io + size_t(k) * indexBytes);
      if (target >= a.count)
        fail(sparse + ".indices[" + std::to_string(k) + "] " + std::to_string(target) + " is not below " +
             name + ".count " + std::to_string(a.count));
      if (int64_t(target) <= previous)
        fail(sparse + ".indices[" + std::to_string(k) + "] " + std::to_string(target) +
             " is not greater than the previous index " + std::to_string(previous));
      previous = target;
      std::memcpy(raw.packed.data() + size_t(target) * elementBytes,
                  vb.data() + vo + size_t(k) * elementBytes, elementBytes);
    }
  }
  return raw;
}

std::vector<float> GltfAccessors::readFloats(int index, std::initializer_list<int> components,
                                             const std::string& use, int* componentsOut) const {
  Raw raw = readRaw(index, use);
  if (std::find(components.begin(), components.end(), raw.components) == components.end()) {
    std::string allowed;
    for (int c : components) allowed += (allowed.empty() ? "" : " or ") + std::to_string(c);
    fail(use + ": " + at("accessors", index) + " has " + std::to_string(raw.components) +
         " components, expected " + allowed);
  }
  if (componentsOut) *componentsOut = raw.components;
  const size_t size = size_t(componentSize(raw.componentType));
  const size_t values = raw.count * size_t(raw.components);
  std::vector<float> out(values);
  for (size_t i = 0; i < values; ++i) {
    out[i] = toFloat(raw.componentType, raw.normalized, raw.packed.data() + i * size);
    if (!std::isfinite(out[i]))
      fail(use + ": " + at("accessors", index) + " value " + std::to_string(i) + " is not finite");
  }
  return out;
}

std::vector<uint32_t> GltfAccessors::readIndices(int index, size_t vertexCount,
                                                 const std::string& use) const {
  Raw raw = readRaw(index, use);
  const std::string name = at("accessors", index);
  if (raw.components != 1) fail(use + ": " + name + " is not SCALAR");
  if (raw.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
      raw.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      raw.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    fail(use + ": " + name + ".componentType " + std::to_string(raw.componentType) +
         " is not an unsigned byte, short or int");
  const size_t size = size_t(componentSize(raw.componentType));
  std::vector<uint32_t> out(raw.count);
  for (size_t i = 0; i < raw.count; ++i) {
    out[i] = toIndex(raw.componentType, raw.packed.data() + i * size);
    if (out[i] >= vertexCount)
      fail(use + "[" + std::to_string(i) + "] " + std::to_string(out[i]) + " (" + name +
           ") is not below the vertex count " + std::to_string(vertexCount));
  }
  return out;
}

}  // namespace tessera::scene::detail
