// libjpeg-turbo glue. libjpeg reports errors through error_exit(), which must not return; ours
// longjmp()s to a setjmp() the caller armed. A longjmp skips C++ destructors, and non-volatile locals of
// the function that called setjmp are indeterminate after it, so (as in png.cpp) the decode is split
// into phases: each phase is a small function that arms setjmp, owns no object with a destructor and
// keeps everything in a State struct that lives in the caller; every allocation and every throw happens
// in the caller, between phases, under RAII. Between phases only plain reads of the decompress struct's
// fields are made, which never raise errors. The State's destructor calls jpeg_destroy_decompress(),
// which frees all of libjpeg's memory however the decode ended.
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <jerror.h>
#include <jpeglib.h>
#include <stdio.h>  // jpeglib.h needs FILE and size_t declared first

#include <tessera/core/error.hpp>
#include <tessera/image/jpeg.hpp>
#include <tessera/image/png.hpp>

#include "image/file.hpp"

namespace tessera {
namespace {

constexpr int kMaxScans = 1000;  // progressive files have ~10; libjpeg-turbo's djpeg -maxscans advice

struct ErrorSink {
  jpeg_error_mgr mgr;  // first member: libjpeg's err pointer is cast back to ErrorSink*
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX + 64];
  ErrorCode code;
};

[[noreturn]] void onError(j_common_ptr cinfo) {
  auto* sink = reinterpret_cast<ErrorSink*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, sink->message);
  // libjpeg's own size limit (JPEG_MAX_DIMENSION, 65500 per side) is checked in the header, before ours.
  if (cinfo->err->msg_code == JERR_IMAGE_TOO_BIG) sink->code = ErrorCode::LimitExceeded;
  std::longjmp(sink->jump, 1);
}

// Warnings the data is still fine after: metadata libjpeg ignores, and padding between markers.
bool harmless(int messageCode) {
  return messageCode == JWRN_JFIF_MAJOR || messageCode == JWRN_ADOBE_XFORM || messageCode == JWRN_BOGUS_ICC ||
         messageCode == JWRN_EXTRANEOUS_DATA;
}

// level < 0: a warning. libjpeg's default only counts corrupt-data warnings and goes on, filling the
// rest of a truncated file with grey; here they stop the decode.
void onMessage(j_common_ptr cinfo, int level) {
  if (level >= 0 || harmless(cinfo->err->msg_code)) return;
  auto* sink = reinterpret_cast<ErrorSink*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, sink->message);
  std::longjmp(sink->jump, 1);
}

void onProgress(j_common_ptr cinfo) {
  auto* d = reinterpret_cast<j_decompress_ptr>(cinfo);
  if (d->input_scan_number > kMaxScans) {
    auto* sink = reinterpret_cast<ErrorSink*>(cinfo->err);
    std::snprintf(sink->message, sizeof sink->message, "more than %d scans", kMaxScans);
    sink->code = ErrorCode::LimitExceeded;
    std::longjmp(sink->jump, 1);
  }
}

struct State {
  ErrorSink sink;
  jpeg_decompress_struct cinfo;
  jpeg_progress_mgr progress;
  bool created = false;
  State() {
    std::memset(&sink, 0, sizeof sink);
    std::memset(&cinfo, 0, sizeof cinfo);
    std::memset(&progress, 0, sizeof progress);
    sink.code = ErrorCode::Format;
  }
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  ~State() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

// Phase 1: create the decompressor, attach the source, read the header up to the first SOS.
bool readHeader(State& s, const uint8_t* data, size_t size, std::FILE* file) {
  s.cinfo.err = jpeg_std_error(&s.sink.mgr);
  s.sink.mgr.error_exit = onError;
  s.sink.mgr.emit_message = onMessage;
  if (setjmp(s.sink.jump)) return false;
  s.created = true;  // jpeg_destroy on a struct whose creation failed is safe (its mem is null)
  jpeg_create_decompress(&s.cinfo);
  s.progress.progress_monitor = onProgress;
  s.cinfo.progress = &s.progress;
  if (file) {
    jpeg_stdio_src(&s.cinfo, file);
  } else {
    jpeg_mem_src(&s.cinfo, data, static_cast<unsigned long>(size));
  }
  jpeg_read_header(&s.cinfo, TRUE);
  return true;
}

// Phase 2: decompress every scanline into `rows`, then read on to the EOI marker.
bool readPixels(State& s, JSAMPROW* rows) {
  if (setjmp(s.sink.jump)) return false;
  jpeg_start_decompress(&s.cinfo);
  while (s.cinfo.output_scanline < s.cinfo.output_height) {
    jpeg_read_scanlines(&s.cinfo, rows + s.cinfo.output_scanline,
                        s.cinfo.output_height - s.cinfo.output_scanline);
  }
  jpeg_finish_decompress(&s.cinfo);
  return true;
}

[[noreturn]] void throwJpegError(const std::string& name, const State& s, std::FILE* file) {
  if (file && std::ferror(file)) {
    throw Error(ErrorCode::Io, name + ": cannot read JPEG: " + std::strerror(errno));
  }
  const char* kind = s.sink.code == ErrorCode::LimitExceeded ? "JPEG above the limits" : "malformed JPEG";
  throw Error(s.sink.code, name + ": " + kind + ": " + s.sink.message);
}

Image8 decode(const uint8_t* data, size_t size, std::FILE* file, const std::string& name) {
  State s;
  if (!readHeader(s, data, size, file)) throwJpegError(name, s, file);
  const JDIMENSION width = s.cinfo.image_width, height = s.cinfo.image_height;
  if (width > static_cast<JDIMENSION>(kMaxImageSide) || height > static_cast<JDIMENSION>(kMaxImageSide) ||
      uint64_t{width} * height > static_cast<uint64_t>(kMaxImagePixels)) {
    throw Error(ErrorCode::LimitExceeded, name + ": JPEG size " + std::to_string(width) + "x" +
                                              std::to_string(height) + " is above the limit of " +
                                              std::to_string(kMaxImageSide) + " pixels per side and " +
                                              std::to_string(kMaxImagePixels) + " pixels");
  }
  if (width == 0 || height == 0) {  // libjpeg refuses these itself; kept so the Image8 below is never empty
    throw Error(ErrorCode::Format, name + ": malformed JPEG: empty image");
  }
  const J_COLOR_SPACE in = s.cinfo.jpeg_color_space;
  const bool cmyk = in == JCS_CMYK || in == JCS_YCCK;
  s.cinfo.out_color_space = cmyk ? JCS_CMYK : JCS_EXT_RGBA;
  s.cinfo.dct_method = JDCT_ISLOW;
  // Everything libjpeg allocates for this image (component buffers; the whole-image coefficient buffer of
  // a progressive file: 2 bytes per coefficient, 3 full-resolution components at most) stays within this;
  // with no backing store, more is an error rather than a swap storm.
  s.cinfo.mem->max_memory_to_use = static_cast<long>(uint64_t{width} * height * 8 + (64 << 20));

  Image8 image(static_cast<int>(width), static_cast<int>(height));
  std::vector<JSAMPROW> rows(height);
  for (JDIMENSION y = 0; y < height; ++y) rows[y] = image.rgba.data() + size_t{y} * width * 4;
  if (!readPixels(s, rows.data())) throwJpegError(name, s, file);
  if (s.cinfo.output_components != 4) {
    throw Error(ErrorCode::Unsupported, name + ": libjpeg did not convert this JPEG to 4 channels");
  }
  if (cmyk) {
    // Adobe (Photoshop) writes CMYK inverted, 255 = no ink; without its APP14 marker, 0 = no ink.
    const bool inverted = s.cinfo.saw_Adobe_marker != 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
      uint8_t* p = image.rgba.data() + i;
      int k = p[3];
      if (!inverted) k = 255 - k;
      for (int c = 0; c < 3; ++c) {
        const int v = inverted ? p[c] : 255 - p[c];
        p[c] = static_cast<uint8_t>((v * k + 127) / 255);
      }
      p[3] = 255;
    }
  }
  return image;
}

}  // namespace

Image8 readJpeg(const std::string& path) {
  const image::FileHandle handle = image::openForReading(path);
  std::FILE* file = handle.get();
  return decode(nullptr, 0, file, path);
}

Image8 decodeJpeg(const uint8_t* data, size_t size, const std::string& name) {
  if (!data && size != 0) throw Error(ErrorCode::InvalidArgument, name + ": null JPEG data");
  if (size == 0) throw Error(ErrorCode::Format, name + ": malformed JPEG: empty input");
  return decode(data, size, nullptr, name);
}

namespace {

enum class Signature { Png, Jpeg, Unknown };

Signature sniff(const uint8_t* p, size_t n) {
  static const uint8_t kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (n >= 8 && std::memcmp(p, kPng, 8) == 0) return Signature::Png;
  if (n >= 3 && p[0] == 0xFF && p[1] == 0xD8 && p[2] == 0xFF) return Signature::Jpeg;
  return Signature::Unknown;
}

[[noreturn]] void throwUnknown(const std::string& name) {
  throw Error(ErrorCode::Format, name + ": not a PNG or JPEG file (unknown signature)");
}

}  // namespace

Image8 readImage(const std::string& path) {
  uint8_t head[8] = {};
  size_t got = 0;
  {
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) throw Error(ErrorCode::Io, path + ": cannot open for reading: " + std::strerror(errno));
    got = std::fread(head, 1, sizeof head, file);
    const bool failed = std::ferror(file) != 0;
    const int saved = errno;
    std::fclose(file);
    if (failed) throw Error(ErrorCode::Io, path + ": read failed: " + std::strerror(saved));
  }
  switch (sniff(head, got)) {
    case Signature::Png: return readPng(path);
    case Signature::Jpeg: return readJpeg(path);
    case Signature::Unknown: break;
  }
  throwUnknown(path);
}

Image8 decodeImage(const uint8_t* data, size_t size, const std::string& name) {
  if (!data && size != 0) throw Error(ErrorCode::InvalidArgument, name + ": null image data");
  switch (sniff(data, size)) {
    case Signature::Png: return decodePng(data, size, name);
    case Signature::Jpeg: return decodeJpeg(data, size, name);
    case Signature::Unknown: break;
  }
  throwUnknown(name);
}

}  // namespace tessera
