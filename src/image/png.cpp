// libpng glue. libpng reports errors by longjmp()ing to a setjmp() the caller
// armed; a longjmp skips C++ destructors, and non-volatile locals of the
// function that called setjmp are indeterminate after it. So every decode and
// encode is split into phases: each phase is a small function that arms setjmp,
// owns no object with a destructor and keeps its results in a State struct
// that lives in the caller; every allocation and every throw happens in the
// caller, between phases, where RAII cleans up. Between phases only
// png_get_*() calls are made, which never raise errors (the jmp_buf then points
// into a returned frame).
#include <fcntl.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <tessera/core/error.hpp>
#include <tessera/image/png.hpp>

#include "image/file.hpp"

namespace tessera {
namespace {

constexpr size_t kSignatureBytes = 8;

// libpng's message for the last error; filled by onError() before it longjmps.
struct ErrorSink {
  char message[512] = {};
  ErrorCode code = ErrorCode::Format;  // Io when a read/write call of ours failed
};

[[noreturn]] void onError(png_structp png, png_const_charp message) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

// Warnings (unknown sRGB profiles, CRC errors of ancillary chunks, which are
// then skipped) do not stop a decode and are not worth printing from a library.
void onWarning(png_structp, png_const_charp) {}

// Bytes come from a FILE or from memory; the callbacks below see only this.
struct Source {
  std::FILE* file = nullptr;
  const uint8_t* data = nullptr;
  size_t size = 0;
  size_t pos = 0;
  ErrorSink* sink = nullptr;
};

// Reads exactly n bytes or returns false (sink->code set to Io on an I/O error).
bool readBytes(Source& source, uint8_t* out, size_t n) {
  if (source.file) {
    const size_t got = std::fread(out, 1, n, source.file);
    if (got == n) return true;
    if (std::ferror(source.file)) {
      source.sink->code = ErrorCode::Io;
      std::snprintf(source.sink->message, sizeof source.sink->message, "read failed: %s",
                    std::strerror(errno));
    } else {
      std::snprintf(source.sink->message, sizeof source.sink->message, "unexpected end of file (truncated)");
    }
    return false;
  }
  if (source.size - source.pos < n) {
    std::snprintf(source.sink->message, sizeof source.sink->message, "unexpected end of file (truncated)");
    return false;
  }
  std::memcpy(out, source.data + source.pos, n);
  source.pos += n;
  return true;
}

void onRead(png_structp png, png_bytep out, size_t n) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (!readBytes(*source, out, n)) png_longjmp(png, 1);  // message already in the sink
}

// Owns the libpng read structs; destroys them however the decode ends.
struct ReadState {
  ErrorSink sink;
  Source source;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  ReadState() = default;
  ReadState(const ReadState&) = delete;
  ReadState& operator=(const ReadState&) = delete;
  ~ReadState() { png_destroy_read_struct(&png, &info, nullptr); }
};

bool withinLimits(png_uint_32 width, png_uint_32 height) {
  return width <= static_cast<png_uint_32>(kMaxImageSide) &&
         height <= static_cast<png_uint_32>(kMaxImageSide) &&
         uint64_t{width} * height <= static_cast<uint64_t>(kMaxImagePixels);
}

enum class HeaderResult { Ok, Failed, TooLarge };

// Phase 1: the header, up to the first IDAT chunk. The size is checked right
// after IHDR: png_read_update_info() already allocates (and clears) row buffers
// of the file's width, which for a 2^31-pixel-wide header is gigabytes.
HeaderResult readHeader(ReadState& s) {
  if (setjmp(png_jmpbuf(s.png))) return HeaderResult::Failed;
  png_set_read_fn(s.png, &s.source, onRead);
  // Our own limits are checked by the caller with the values in the message;
  // lift libpng's (1,000,000 per side) to the format's so it does not refuse first.
  png_set_user_limits(s.png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  png_set_sig_bytes(s.png, static_cast<int>(kSignatureBytes));
  png_read_info(s.png, s.info);

  int bitDepth = 0, colourType = 0;
  png_get_IHDR(s.png, s.info, &s.width, &s.height, &bitDepth, &colourType, nullptr, nullptr, nullptr);
  if (!withinLimits(s.width, s.height)) return HeaderResult::TooLarge;
  const bool hasTrns = png_get_valid(s.png, s.info, PNG_INFO_tRNS) != 0;
  if (colourType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (colourType == PNG_COLOR_TYPE_GRAY && bitDepth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if (hasTrns) png_set_tRNS_to_alpha(s.png);
  if (bitDepth == 16) png_set_scale_16(s.png);  // rounds (v * 255 + 32767) / 65535, unlike strip_16
  if (colourType == PNG_COLOR_TYPE_GRAY || colourType == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_gray_to_rgb(s.png);
  }
  if ((colourType & PNG_COLOR_MASK_ALPHA) == 0 && !hasTrns) png_set_add_alpha(s.png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  return HeaderResult::Ok;
}

// Phase 2: the pixels, then the chunks after them up to IEND, so that a file
// cut anywhere before its end is refused rather than half-read.
bool readPixels(ReadState& s, png_bytepp rows) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_read_image(s.png, rows);
  png_read_end(s.png, nullptr);
  return true;
}

[[noreturn]] void throwPngError(const std::string& name, const ErrorSink& sink) {
  const char* kind = sink.code == ErrorCode::Io ? "cannot read PNG" : "malformed PNG";
  throw Error(sink.code, name + ": " + kind + ": " + sink.message);
}

Image8 decode(ReadState& s, const std::string& name) {
  s.source.sink = &s.sink;
  uint8_t signature[kSignatureBytes];
  if (!readBytes(s.source, signature, kSignatureBytes) || png_sig_cmp(signature, 0, kSignatureBytes) != 0) {
    if (s.sink.code == ErrorCode::Io) throwPngError(name, s.sink);
    throw Error(ErrorCode::Format, name + ": not a PNG file (bad signature)");
  }
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s.sink, onError, onWarning);
  if (!s.png) throw Error(ErrorCode::Io, name + ": cannot create a libpng read struct (out of memory)");
  s.info = png_create_info_struct(s.png);
  if (!s.info) throw Error(ErrorCode::Io, name + ": cannot create a libpng info struct (out of memory)");

  const HeaderResult header = readHeader(s);
  if (header == HeaderResult::Failed) throwPngError(name, s.sink);
  if (header == HeaderResult::TooLarge) {
    throw Error(ErrorCode::LimitExceeded, name + ": PNG size " + std::to_string(s.width) + "x" +
                                              std::to_string(s.height) + " is above the limit of " +
                                              std::to_string(kMaxImageSide) + " pixels per side and " +
                                              std::to_string(kMaxImagePixels) + " pixels");
  }
  const size_t rowBytes = png_get_rowbytes(s.png, s.info);
  if (png_get_channels(s.png, s.info) != 4 || png_get_bit_depth(s.png, s.info) != 8 ||
      rowBytes != size_t{s.width} * 4) {
    throw Error(ErrorCode::Unsupported, name + ": libpng did not convert this PNG to 8-bit RGBA");
  }

  Image8 image(static_cast<int>(s.width), static_cast<int>(s.height));
  std::vector<png_bytep> rows(s.height);
  for (png_uint_32 y = 0; y < s.height; ++y) rows[y] = image.rgba.data() + y * rowBytes;
  if (!readPixels(s, rows.data())) throwPngError(name, s.sink);
  return image;
}

// ---- writing -------------------------------------------------------------------------------------------

// Owns the libpng write structs and the temporary file; unless commit() ran,
// closes and deletes the temporary file however the write ends.
struct WriteState {
  ErrorSink sink;
  std::FILE* file = nullptr;
  std::string tempPath;
  png_structp png = nullptr;
  png_infop info = nullptr;
  WriteState() = default;
  WriteState(const WriteState&) = delete;
  WriteState& operator=(const WriteState&) = delete;
  ~WriteState() {
    png_destroy_write_struct(&png, &info);
    if (file) std::fclose(file);
    if (!tempPath.empty()) ::unlink(tempPath.c_str());
  }
};

void onWrite(png_structp png, png_bytep data, size_t n) {
  auto* s = static_cast<WriteState*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, n, s->file) != n) {
    s->sink.code = ErrorCode::Io;
    std::snprintf(s->sink.message, sizeof s->sink.message, "write failed: %s", std::strerror(errno));
    png_longjmp(png, 1);
  }
}

void onFlush(png_structp) {}  // the FILE is flushed and checked once, after the last row

// The only phase of writing: header, rows, IEND.
bool encode(WriteState& s, const Image8& image, png_bytepp rows) {
  if (setjmp(png_jmpbuf(s.png))) return false;
  png_set_write_fn(s.png, &s, onWrite, onFlush);
  png_set_IHDR(s.png, s.info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height),
               8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // libpng's defaults, spelled out: zlib level 6 and adaptive choice among all five filters
  // give the smallest files, and golden images are committed. Level 1 with the Up filter
  // encodes a 1920x1080 render ~4x faster but 2.7x larger (docs/adr/0002-png-libpng.md).
  png_set_compression_level(s.png, 6);
  png_set_filter(s.png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
  png_write_info(s.png, s.info);
  png_write_image(s.png, rows);
  png_write_end(s.png, nullptr);
  return true;
}

// Opens a new file beside `path` (same folder, so the rename cannot cross file
// systems). Mode 0666 less the umask, as a plain fopen would create it.
void openTemp(WriteState& s, const std::string& path) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string candidate = path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw Error(ErrorCode::Io,
                  path + ": cannot create a temporary file to write the PNG: " + std::strerror(errno));
    }
    s.file = ::fdopen(fd, "wb");
    if (!s.file) {
      const int saved = errno;
      ::close(fd);
      ::unlink(candidate.c_str());
      throw Error(ErrorCode::Io, path + ": cannot open the temporary file: " + std::strerror(saved));
    }
    s.tempPath = std::move(candidate);
    return;
  }
  throw Error(ErrorCode::Io, path + ": cannot find a free temporary file name beside it");
}

}  // namespace

Image8 readPng(const std::string& path) {
  ReadState s;
  // Closed on every path out; declared after s so that it closes before libpng's structs go.
  const image::FileHandle handle = image::openForReading(path);
  std::FILE* file = handle.get();
  s.source.file = file;
  return decode(s, path);
}

Image8 decodePng(const uint8_t* data, size_t size, const std::string& name) {
  if (!data && size != 0) throw Error(ErrorCode::InvalidArgument, name + ": null PNG data");
  ReadState s;
  s.source.data = data;
  s.source.size = size;
  return decode(s, name);
}

void writePng(const std::string& path, const Image8& image) {
  checkImage(image, path.c_str());
  if (image.empty()) {
    throw Error(ErrorCode::InvalidArgument, path + ": cannot write a " + std::to_string(image.width) + "x" +
                                                std::to_string(image.height) +
                                                " image as PNG (needs at least 1x1)");
  }
  WriteState s;
  openTemp(s, path);
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s.sink, onError, onWarning);
  if (!s.png) throw Error(ErrorCode::Io, path + ": cannot create a libpng write struct (out of memory)");
  s.info = png_create_info_struct(s.png);
  if (!s.info) throw Error(ErrorCode::Io, path + ": cannot create a libpng info struct (out of memory)");

  // libpng takes non-const row pointers but does not modify rows when no transform is set.
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  const size_t rowBytes = static_cast<size_t>(image.width) * 4;
  for (size_t y = 0; y < rows.size(); ++y) rows[y] = const_cast<png_bytep>(image.rgba.data() + y * rowBytes);
  if (!encode(s, image, rows.data())) {
    throw Error(ErrorCode::Io, path + ": cannot write PNG: " + s.sink.message);
  }

  // A full disk often shows only here, when buffered bytes are flushed.
  std::FILE* file = s.file;
  s.file = nullptr;
  if (std::fflush(file) != 0 || std::ferror(file)) {
    const int saved = errno;
    std::fclose(file);
    throw Error(ErrorCode::Io, path + ": cannot write PNG: " + std::strerror(saved));
  }
  if (std::fclose(file) != 0) {
    throw Error(ErrorCode::Io, path + ": cannot write PNG: " + std::strerror(errno));
  }
  if (std::rename(s.tempPath.c_str(), path.c_str()) != 0) {
    throw Error(ErrorCode::Io, path + ": cannot rename the temporary file " + s.tempPath +
                                   " over it: " + std::strerror(errno));
  }
  s.tempPath.clear();  // committed: nothing left to delete
}

}  // namespace tessera
