// JPEG files into Image8, through libjpeg-turbo (docs/adr/0005-jpeg-libjpeg-turbo.md), and readImage(),
// which picks the PNG or JPEG reader by the file's signature.
//
// Reading accepts baseline, extended and progressive JPEGs (Huffman or arithmetic coded) with 1, 3 or 4
// components: greyscale replicates to R = G = B, YCbCr and RGB convert to RGB (libjpeg-turbo's integer
// colour conversion and its default "fancy" upsampling, so the bits are the same on every CPU for a given
// libjpeg-turbo version), CMYK and YCCK convert as R = C K / 255 (Adobe's inverted CMYK when the file
// has an Adobe APP14 marker, else R = (255 - C)(255 - K) / 255), rounded; alpha is always 255. No ICC
// profile or gamma is applied. The DCT method is JDCT_ISLOW (accurate integer).
//
// Errors are tessera::Error and always name the file:
//   Io             the file cannot be opened or read;
//   Format         not a JPEG, truncated (every cut before the EOI marker is refused), or corrupt: any
//                  libjpeg error, and every libjpeg warning about corrupt data ("premature end of data
//                  segment", "bad Huffman code", ...) is an error here rather than a grey block. Only
//                  the harmless warnings are ignored: unknown JFIF revision, unknown Adobe transform, bad
//                  ICC marker, and extraneous bytes between markers;
//   LimitExceeded  width or height above kMaxImageSide or more than kMaxImagePixels pixels, refused right
//                  after the header and before any decompression memory is allocated; more than 1000
//                  scans (progressive files can otherwise make decoding take arbitrarily long).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <tessera/image/image.hpp>

namespace tessera {

// Reads the JPEG file at `path`.
Image8 readJpeg(const std::string& path);

// Decodes a JPEG held in memory (`size` bytes at `data`); `name` stands for the file in error messages.
Image8 decodeJpeg(const uint8_t* data, size_t size, const std::string& name);

// Reads a PNG or JPEG file, chosen by its first bytes (PNG: 89 50 4E 47 0D 0A 1A 0A; JPEG: FF D8 FF),
// not by its name. Other files: tessera::Error (Format) "not a PNG or JPEG file".
Image8 readImage(const std::string& path);
// The same for bytes in memory.
Image8 decodeImage(const uint8_t* data, size_t size, const std::string& name);

}  // namespace tessera
