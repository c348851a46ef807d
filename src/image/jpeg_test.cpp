// readJpeg / decodeJpeg / readImage. The JPEGs are written here by libjpeg's own compressor
// (jpeg_mem_dest), so their contents are known: the decoder is checked against the source pixels within
// the loss of the codec, and broken files are made by cutting or patching valid ones.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <stdio.h>

#include <tessera/core/error.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/jpeg.hpp>
#include <tessera/image/png.hpp>

namespace tessera {
namespace {

using Bytes = std::vector<uint8_t>;

struct EncodeOptions {
  int components = 3;  // 1 grey, 3 RGB, 4 CMYK
  int quality = 95;
  bool progressive = false;
  bool subsample = true;    // 4:2:0 for RGB
  bool adobeMarker = true;  // CMYK: jpeg_set_defaults writes Adobe's APP14 marker; false drops it
};

// Encodes `pixels` (width * height * components bytes) with libjpeg. The default error handler exits the
// process, which a valid encode never reaches.
Bytes encodeJpeg(const Bytes& pixels, int width, int height, const EncodeOptions& o) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long outSize = 0;
  jpeg_mem_dest(&c, &out, &outSize);
  c.image_width = static_cast<JDIMENSION>(width);
  c.image_height = static_cast<JDIMENSION>(height);
  c.input_components = o.components;
  c.in_color_space = o.components == 1 ? JCS_GRAYSCALE : o.components == 3 ? JCS_RGB : JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, o.quality, TRUE);
  if (o.components == 3 && !o.subsample) {
    for (int i = 0; i < 3; ++i) c.comp_info[i].h_samp_factor = c.comp_info[i].v_samp_factor = 1;
  }
  if (o.components == 4) c.write_Adobe_marker = o.adobeMarker ? TRUE : FALSE;
  if (o.progressive) jpeg_simple_progression(&c);
  jpeg_start_compress(&c, TRUE);
  const size_t stride = static_cast<size_t>(width) * static_cast<size_t>(o.components);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels.data() + c.next_scanline * stride);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  jpeg_destroy_compress(&c);
  Bytes file(out, out + outSize);
  std::free(out);
  return file;
}

// A smooth RGB gradient (JPEG's loss on it is small).
Bytes gradient(int width, int height, int components) {
  Bytes p;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int r = x * 255 / std::max(1, width - 1), g = y * 255 / std::max(1, height - 1), b = (r + g) / 2;
      const int v[4] = {r, g, b, 128};
      for (int c = 0; c < components; ++c)
        p.push_back(static_cast<uint8_t>(components == 1 ? (r + g) / 2 : v[c]));
    }
  }
  return p;
}

int maxDifference(const Image8& image, const Bytes& source, int components) {
  int worst = 0;
  for (int i = 0; i < image.width * image.height; ++i) {
    for (int c = 0; c < 3; ++c) {
      const int want = source[static_cast<size_t>(i * components + (components == 1 ? 0 : c))];
      worst = std::max(worst, std::abs(image.rgba[static_cast<size_t>(4 * i + c)] - want));
    }
  }
  return worst;
}

Image8 decode(const Bytes& b) { return decodeJpeg(b.data(), b.size(), "pic.jpg"); }

void expectFormatError(const Bytes& b, const std::string& what) {
  try {
    decode(b);
    ADD_FAILURE() << what << ": accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Format) << what << ": " << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("pic.jpg: ", 0), 0u) << e.what();
  }
}

TEST(Jpeg, DecodesRgbGreyAndProgressive) {
  const int w = 37, h = 21;  // not multiples of the 16x16 MCU
  const Bytes rgb = gradient(w, h, 3);
  for (bool progressive : {false, true}) {
    for (bool subsample : {false, true}) {
      const Image8 image = decode(encodeJpeg(rgb, w, h, {3, 95, progressive, subsample}));
      ASSERT_EQ(image.width, w);
      ASSERT_EQ(image.height, h);
      EXPECT_LE(maxDifference(image, rgb, 3), subsample ? 24 : 8) << progressive << subsample;
      for (int i = 0; i < w * h; ++i) ASSERT_EQ(image.rgba[static_cast<size_t>(4 * i + 3)], 255);
    }
  }
  const Bytes grey = gradient(w, h, 1);
  const Image8 g = decode(encodeJpeg(grey, w, h, {1, 95, false, true}));
  EXPECT_LE(maxDifference(g, grey, 1), 4);
  for (int i = 0; i < w * h; ++i) {
    ASSERT_EQ(g.rgba[static_cast<size_t>(4 * i)], g.rgba[static_cast<size_t>(4 * i + 1)]);
    ASSERT_EQ(g.rgba[static_cast<size_t>(4 * i)], g.rgba[static_cast<size_t>(4 * i + 2)]);
  }
}

TEST(Jpeg, CmykFollowsTheAdobeMarker) {
  const int w = 16, h = 8;
  // With Adobe's APP14 marker the samples are inverted (255 = no ink): R = C K / 255.
  Bytes cmyk;
  for (int i = 0; i < w * h; ++i) cmyk.insert(cmyk.end(), {255, 128, 0, 255});
  Image8 image = decode(encodeJpeg(cmyk, w, h, {4, 100, false, false, true}));
  EXPECT_NEAR(image.rgba[0], 255, 3);
  EXPECT_NEAR(image.rgba[1], 128, 3);
  EXPECT_NEAR(image.rgba[2], 0, 3);
  EXPECT_EQ(image.rgba[3], 255);
  // Without it, 0 = no ink: R = (255 - C)(255 - K) / 255.
  cmyk.clear();
  for (int i = 0; i < w * h; ++i) cmyk.insert(cmyk.end(), {0, 128, 255, 0});
  image = decode(encodeJpeg(cmyk, w, h, {4, 100, false, false, false}));
  EXPECT_NEAR(image.rgba[0], 255, 3);
  EXPECT_NEAR(image.rgba[1], 127, 3);
  EXPECT_NEAR(image.rgba[2], 0, 3);
  EXPECT_EQ(image.rgba[3], 255);
}

TEST(Jpeg, EveryTruncatedPrefixIsRefused) {
  for (bool progressive : {false, true}) {
    const Bytes file = encodeJpeg(gradient(24, 16, 3), 24, 16, {3, 80, progressive, true});
    ASSERT_NO_THROW(decode(file));
    for (size_t n = 0; n < file.size(); ++n) {
      expectFormatError(Bytes(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(n)),
                        "prefix of " + std::to_string(n) + " bytes");
    }
  }
}

TEST(Jpeg, CorruptBytesNeverCrash) {
  // Each byte in turn flipped: either decoded or refused with a tessera::Error, never a crash or leak
  // (run under ASan / LeakSanitizer in CI's sanitizer build).
  const Bytes file = encodeJpeg(gradient(16, 16, 3), 16, 16, {3, 75, true, true});
  int refused = 0;
  for (size_t i = 0; i < file.size(); ++i) {
    Bytes b = file;
    b[i] ^= 0x5A;
    try {
      decode(b);
    } catch (const Error& e) {
      ++refused;
      EXPECT_TRUE(e.code() == ErrorCode::Format || e.code() == ErrorCode::LimitExceeded) << e.what();
    }
  }
  EXPECT_GT(refused, 0);
}

// The offset of the SOFn marker's height field (FF C0..C3, then length, precision, height, width).
size_t sofDimensions(const Bytes& file) {
  for (size_t i = 2; i + 9 < file.size(); ++i) {
    if (file[i] == 0xFF && file[i + 1] >= 0xC0 && file[i + 1] <= 0xC2) return i + 5;
  }
  ADD_FAILURE() << "no SOF marker";
  return 0;
}

TEST(Jpeg, AbsurdSizesAreRefusedBeforeDecompressing) {
  for (bool progressive : {false, true}) {
    const Bytes file = encodeJpeg(gradient(8, 8, 3), 8, 8, {3, 90, progressive, true});
    const size_t at = sofDimensions(file);
    Bytes b = file;
    b[at] = 0x9C;  // height 40000, width 40000: above kMaxImageSide, below libjpeg's 65500
    b[at + 1] = 0x40;
    b[at + 2] = 0x9C;
    b[at + 3] = 0x40;
    try {
      decode(b);
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::LimitExceeded) << e.what();
      EXPECT_NE(std::string(e.what()).find("pic.jpg: JPEG size 40000x40000 is above the limit"),
                std::string::npos)
          << e.what();
    }
    b[at] = b[at + 1] = b[at + 2] = b[at + 3] = 0xFF;  // 65535: libjpeg's own limit (65500) refuses it first
    try {
      decode(b);
      FAIL();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::LimitExceeded) << e.what();
    }
    b = file;
    b[at] = 0x7F;  // 32512 x 32512: each side fits, the pixel count (2^29.98) does not
    b[at + 2] = 0x7F;
    EXPECT_THROW(decode(b), Error);
    b = file;
    b[at] = 0;  // height 0: "Empty JPEG image (DNL not supported)"
    b[at + 1] = 0;
    expectFormatError(b, "height 0");
  }
}

TEST(Jpeg, NotAJpeg) {
  expectFormatError(Bytes{}, "empty");
  expectFormatError(Bytes{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, "garbage");
  expectFormatError(Bytes{0xFF, 0xD8}, "SOI only");
}

TEST(Jpeg, ReadImagePicksTheDecoderBySignature) {
  const std::string base =
      (std::filesystem::temp_directory_path() / ("tessera_jpeg_test_" + std::to_string(::getpid()))).string();
  const std::string jpgPath = base + ".png";  // misleading extension on purpose
  const std::string pngPath = base + ".jpg";
  const std::string txtPath = base + ".txt";
  const Bytes jpg = encodeJpeg(gradient(10, 6, 3), 10, 6, {3, 95, false, false});
  {
    std::ofstream out(jpgPath, std::ios::binary);
    out.write(reinterpret_cast<const char*>(jpg.data()), static_cast<std::streamsize>(jpg.size()));
    std::ofstream txt(txtPath, std::ios::binary);
    txt << "hello";
  }
  Image8 png(3, 2);
  png.fill(1, 2, 3, 4);
  writePng(pngPath, png);

  const Image8 a = readImage(jpgPath);
  EXPECT_EQ(a.width, 10);
  EXPECT_EQ(a, readJpeg(jpgPath));
  EXPECT_EQ(a, decodeImage(jpg.data(), jpg.size(), "mem"));
  EXPECT_EQ(readImage(pngPath), png);
  try {
    readImage(txtPath);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Format);
    EXPECT_EQ(std::string(e.what()), txtPath + ": not a PNG or JPEG file (unknown signature)");
  }
  // A truncated file on disk: named, Format.
  {
    std::ofstream out(jpgPath, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(jpg.data()), static_cast<std::streamsize>(jpg.size() / 2));
  }
  try {
    readJpeg(jpgPath);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Format);
    EXPECT_EQ(std::string(e.what()).rfind(jpgPath + ": malformed JPEG: ", 0), 0u) << e.what();
  }
  for (const std::string& p : {jpgPath, pngPath, txtPath}) std::filesystem::remove(p);
  EXPECT_THROW(readJpeg(jpgPath), Error);
  EXPECT_THROW(readImage(jpgPath), Error);
}

}  // namespace
}  // namespace tessera
