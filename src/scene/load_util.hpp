// What the scene loaders share: error messages that start with the file, bounded file reading, path
// resolution (Windows separators, letter case), decoded-image caching and smooth normals.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::scene::detail {

// Error(code, "<file>: <message>").
[[noreturn]] void fail(ErrorCode code, const std::string& file, const std::string& message);

// The whole file, refused (LimitExceeded) above `limit` bytes before it is read; Io errors name
// `what` (the field that referenced the file, e.g. "buffers[0].uri") when it is not empty.
std::vector<uint8_t> readFileBytes(const std::string& path, int64_t limit, const std::string& what = "");

// The folder part of `path` with its trailing '/', or "" for a bare file name.
std::string directoryOf(const std::string& path);
// `path`'s extension in lower case, with the dot (".gltf"), or "".
std::string lowerExtension(const std::string& path);
std::string toLower(std::string s);

// A file name relative to `directory` as asset files write it, made into a path that exists when
// possible: '\' become '/', a leading "./" is dropped, and when the exact path does not exist each
// component is matched case-insensitively against its folder's entries (OBJ files written on
// Windows). Returns the exact path (directory + name) when nothing matches, so that the caller's
// open reports it.
std::string resolveRelativePath(const std::string& directory, const std::string& name);

// Decodes each image file once, however many textures or materials refer to it.
class ImageCache {
 public:
  // Index into scene.images of the image at `path` (resolved already), decoding and appending it on
  // first use; `what` names the referencing field for an Io error.
  int imageFor(Scene& scene, const std::string& path, const std::string& what);

 private:
  std::map<std::string, int> indexOfPath_;
};

// Area-weighted smooth vertex normals of the triangles of `p` (its topology's triangles; nothing for
// points and lines): each triangle adds its unnormalized cross product (|cross| = 2 x area) to its
// three vertices, then every sum is normalized. A vertex of only degenerate triangles gets (0, 0, 1).
void computeSmoothNormals(Primitive& p);

// Calls fn(a, b, c) with the vertex numbers of every triangle `p` draws, in drawing order
// (strips alternate winding so every triangle keeps the first one's orientation).
template <class Fn> void forEachTriangle(const Primitive& p, Fn&& fn) {
  const size_t n = p.elementCount();
  auto at = [&](size_t i) -> uint32_t { return p.indices.empty() ? uint32_t(i) : p.indices[i]; };
  switch (p.topology) {
    case Topology::Triangles:
      for (size_t i = 0; i + 2 < n; i += 3) fn(at(i), at(i + 1), at(i + 2));
      break;
    case Topology::TriangleStrip:
      for (size_t i = 0; i + 2 < n; ++i) {
        if (i % 2 == 0)
          fn(at(i), at(i + 1), at(i + 2));
        else
          fn(at(i + 1), at(i), at(i + 2));
      }
      break;
    case Topology::TriangleFan:
      for (size_t i = 1; i + 1 < n; ++i) fn(at(0), at(i), at(i + 1));
      break;
    default: break;
  }
}

}  // namespace tessera::scene::detail
