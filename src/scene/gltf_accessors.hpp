// Reading glTF accessors out of a tinygltf::Model with every range checked (glTF 2.0 section 3.6):
// buffer views against their buffers, accessors (offset, count, stride) against their views, sparse
// substitutions against both, before anything is read. tinygltf checks none of these.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "scene/tiny_gltf_config.hpp"

namespace tessera::scene::detail {

class GltfAccessors {
 public:
  GltfAccessors(const std::string& file, const tinygltf::Model& model) : file_(file), model_(model) {}

  // Accessor `index` converted to floats, count * components values (normalized integers mapped to
  // [0, 1] / [-1, 1] as glTF 3.11 says); its type must have one of `components` components. `use`
  // names the referencing field in errors. *componentsOut receives the type's components.
  std::vector<float> readFloats(int index, std::initializer_list<int> components, const std::string& use,
                                int* componentsOut = nullptr) const;
  // A SCALAR unsigned byte / short / int accessor, each value checked to be < vertexCount.
  std::vector<uint32_t> readIndices(int index, size_t vertexCount, const std::string& use) const;
  // The element count of accessor `index` (checked to be in range).
  size_t count(int index, const std::string& use) const;
  // The bytes of buffer view `index`, checked against its buffer.
  std::span<const uint8_t> viewBytes(int index, const std::string& use) const;

 private:
  struct Raw {
    int componentType = 0;
    int components = 0;
    size_t count = 0;
    bool normalized = false;
    std::vector<uint8_t> packed;  // count * components * componentSize bytes, tightly packed
  };
  const tinygltf::Accessor& accessor(int index, const std::string& use) const;
  Raw readRaw(int index, const std::string& use) const;
  [[noreturn]] void fail(const std::string& message) const;

  std::string file_;
  const tinygltf::Model& model_;
};

}  // namespace tessera::scene::detail
