// Opening input files for the decoders (PNG, JPEG, DDS): one error message
// and one close-on-every-path rule for all of them.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include <tessera/core/error.hpp>

namespace tessera::image {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FileHandle = std::unique_ptr<std::FILE, FileCloser>;

// `path` opened for binary reading; throws Error(Io) naming the path and the reason.
inline FileHandle openForReading(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) throw Error(ErrorCode::Io, path + ": cannot open for reading: " + std::strerror(errno));
  return FileHandle(file);
}

}  // namespace tessera::image
