// loadScene: the reader chosen by the file's extension (load.hpp).
#include <tessera/core/error.hpp>
#include <tessera/scene/load.hpp>

#include "scene/load_util.hpp"

namespace tessera::scene {

Scene loadScene(const std::string& path) {
  const std::string ext = detail::lowerExtension(path);
  if (ext == ".gltf" || ext == ".glb") return loadGltf(path);
  if (ext == ".obj") return loadObj(path);
  if (ext == ".ply") return loadPly(path);
  throw Error(ErrorCode::InvalidArgument,
              path + ": unknown scene file extension '" + ext + "' (known: .gltf, .glb, .obj, .ply)");
}

}  // namespace tessera::scene
