// PNG files in and out of Image8, through libpng (see docs/adr/0002-png-libpng.md).
//
// Reading accepts every PNG colour type and bit depth (grey, grey+alpha,
// palette, RGB, RGBA; 1 to 16 bits; interlaced or not) and converts it to 8-bit
// RGBA: palettes and tRNS expand to RGBA, grey replicates to R=G=B, missing
// alpha becomes 255, 16-bit samples scale to 8 bits with rounding. No gamma or
// colour-space conversion is applied: the stored sample values are returned.
//
// Errors are tessera::Error and always name the file:
//   Io             the file cannot be opened, read, written or renamed;
//   Format         not a PNG, truncated, or corrupt (bad CRC of a critical chunk, bad zlib data);
//   LimitExceeded  width or height above kMaxImageSide or more than kMaxImagePixels pixels,
//                  refused after reading the header and before allocating pixel memory;
//   InvalidArgument / Mismatch  writing an empty image or one whose rgba size is wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <tessera/image/image.hpp>

namespace tessera {

// Reads the PNG file at `path`.
Image8 readPng(const std::string& path);

// Decodes a PNG held in memory (`size` bytes at `data`); `name` stands for the
// file in error messages. Same rules as readPng.
Image8 decodePng(const uint8_t* data, size_t size, const std::string& name);

// Writes `image` (at least 1x1) to `path` as an 8-bit RGBA PNG. The file is
// written to a temporary file in the same folder and renamed over `path`, so a
// reader never sees a partial file and a failure leaves `path` as it was.
void writePng(const std::string& path, const Image8& image);

}  // namespace tessera
