#include "scene/load_util.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <tessera/image/jpeg.hpp>
#include <tessera/scene/load.hpp>

#include "image/file.hpp"

namespace tessera::scene::detail {

void fail(ErrorCode code, const std::string& file, const std::string& message) {
  throw Error(code, file + ": " + message);
}

std::vector<uint8_t> readFileBytes(const std::string& path, int64_t limit, const std::string& what) {
  const std::string prefix = what.empty() ? path : what + " '" + path + "'";
  std::FILE* raw = std::fopen(path.c_str(), "rb");
  if (!raw) throw Error(ErrorCode::Io, prefix + ": cannot open for reading: " + std::strerror(errno));
  image::FileHandle file(raw);
  struct stat info {};
  if (::fstat(::fileno(raw), &info) != 0 || !S_ISREG(info.st_mode))
    throw Error(ErrorCode::Io, prefix + ": not a regular file");
  if (int64_t(info.st_size) > limit)
    throw Error(ErrorCode::LimitExceeded, prefix + ": " + std::to_string(info.st_size) +
                                              " bytes is above the limit of " + std::to_string(limit));
  std::vector<uint8_t> bytes(size_t(info.st_size));
  if (!bytes.empty() && std::fread(bytes.data(), 1, bytes.size(), raw) != bytes.size())
    throw Error(ErrorCode::Io, prefix + ": read failed");
  return bytes;
}

std::string directoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string toLower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string lowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  return toLower(path.substr(dot));
}

std::string resolveRelativePath(const std::string& directory, const std::string& name) {
  namespace fs = std::filesystem;
  std::string relative = name;
  std::replace(relative.begin(), relative.end(), '\\', '/');
  while (relative.rfind("./", 0) == 0) relative.erase(0, 2);
  const std::string exact = directory + relative;
  std::error_code ec;
  if (relative.empty() || relative[0] == '/' || fs::exists(exact, ec)) return exact;

  // Walk the components, taking the entry whose lower-case name matches at each step.
  fs::path current = directory.empty() ? fs::path(".") : fs::path(directory);
  fs::path result = directory.empty() ? fs::path() : fs::path(directory);
  for (const fs::path& component : fs::path(relative)) {
    const std::string want = toLower(component.string());
    if (want == "." || want == "..") {
      current /= component;
      result /= component;
      continue;
    }
    bool found = false;
    for (fs::directory_iterator it(current, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string entry = it->path().filename().string();
      if (toLower(entry) == want) {
        current /= entry;
        result /= entry;
        found = true;
        break;
      }
    }
    if (!found) return exact;
  }
  return result.string();
}

int ImageCache::imageFor(Scene& scene, const std::string& path, const std::string& what) {
  const auto it = indexOfPath_.find(path);
  if (it != indexOfPath_.end()) return it->second;
  const std::vector<uint8_t> bytes = readFileBytes(path, kMaxSceneFileBytes, what);
  SceneImage image;
  image.name = std::filesystem::path(path).filename().string();
  image.uri = path;
  image.pixels = decodeImage(bytes.data(), bytes.size(), path);
  const int index = int(scene.images.size());
  scene.images.push_back(std::move(image));
  indexOfPath_.emplace(path, index);
  return index;
}

void computeSmoothNormals(Primitive& p) {
  std::vector<Vec3f> sums(p.positions.size(), Vec3f(0.0f));
  forEachTriangle(p, [&](uint32_t a, uint32_t b, uint32_t c) {
    const Vec3f& pa = p.positions[a];
    const Vec3f n = cross(p.positions[b] - pa, p.positions[c] - pa);
    sums[a] += n;
    sums[b] += n;
    sums[c] += n;
  });
  p.normals.resize(p.positions.size());
  for (size_t i = 0; i < sums.size(); ++i) {
    const Vec3f& s = sums[i];
    const float len = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
    p.normals[i] = (len > 0.0f && std::isfinite(len)) ? s * (1.0f / len) : Vec3f(0.0f, 0.0f, 1.0f);
  }
}

}  // namespace tessera::scene::detail
