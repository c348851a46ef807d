// readPng / writePng / decodePng. Test PNGs of every colour type are built
// byte by byte here (zlib for IDAT, our own CRC), independently of libpng's
// encoder, so the decoder is checked against files we know the meaning of.
#include <png.h>
#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <chrono>
#include <csetjmp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/core/error.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>

#include "error_test_util.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

uint32_t crc32Of(const uint8_t* data, size_t n, uint32_t crc = 0) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void putBe32(Bytes& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void putChunk(Bytes& out, const char type[5], const Bytes& data) {
  putBe32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  putBe32(out, crc32Of(out.data() + start, out.size() - start));
}

Bytes ihdr(uint32_t width, uint32_t height, int bitDepth, int colourType) {
  Bytes d;
  putBe32(d, width);
  putBe32(d, height);
  d.push_back(static_cast<uint8_t>(bitDepth));
  d.push_back(static_cast<uint8_t>(colourType));
  d.push_back(0);  // deflate
  d.push_back(0);  // adaptive filtering
  d.push_back(0);  // not interlaced
  return d;
}

// A complete PNG: `rows` are packed scanlines (without filter bytes); `extra`
// chunks (PLTE, tRNS) go between IHDR and IDAT.
Bytes makePng(uint32_t width, uint32_t height, int bitDepth, int colourType, const std::vector<Bytes>& rows,
              const std::vector<std::pair<const char*, Bytes>>& extra = {}) {
  Bytes raw;
  for (const Bytes& row : rows) {
    raw.push_back(0);  // filter type None
    raw.insert(raw.end(), row.begin(), row.end());
  }
  uLongf packedSize = compressBound(static_cast<uLong>(raw.size()));
  Bytes packed(packedSize);
  EXPECT_EQ(compress(packed.data(), &packedSize, raw.data(), static_cast<uLong>(raw.size())), Z_OK);
  packed.resize(packedSize);

  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  putChunk(png, "IHDR", ihdr(width, height, bitDepth, colourType));
  for (const auto& [type, data] : extra) putChunk(png, type, data);
  putChunk(png, "IDAT", packed);
  putChunk(png, "IEND", {});
  return png;
}

Image8 decode(const Bytes& png) { return decodePng(png.data(), png.size(), "test.png"); }

std::array<uint8_t, 4> px(const Image8& image, int x, int y) {
  const uint8_t* p = image.at(x, y);
  return {p[0], p[1], p[2], p[3]};
}
using Rgba = std::array<uint8_t, 4>;

Image8 makeTestImage(int width, int height) {
  Image8 image(width, height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = image.at(x, y);
      p[0] = static_cast<uint8_t>(x * 7 + y * 3);
      p[1] = static_cast<uint8_t>(x * y);
      p[2] = static_cast<uint8_t>(255 - x);
      p[3] = static_cast<uint8_t>((x + y) * 11);
    }
  }
  return image;
}

Bytes readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeFile(const fs::path& path, const uint8_t* data, size_t n) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(n));
}

class PngFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ =
        fs::temp_directory_path() / ("tessera_png_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Expects `fn` to throw tessera::Error with `code` and a message containing every one of `parts`.
using test::expectError;

// ---- round trip and atomic writing ----------------------------------------------------------------------

TEST_F(PngFileTest, RoundTripKeepsEveryByte) {
  const Image8 image = makeTestImage(37, 23);
  const std::string path = (dir_ / "round.png").string();
  writePng(path, image);
  const Image8 back = readPng(path);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgba, image.rgba);
}

TEST_F(PngFileTest, RoundTripOnePixelAndWideImage) {
  for (auto [w, h] : {std::pair{1, 1}, std::pair{1000, 2}, std::pair{2, 700}}) {
    const Image8 image = makeTestImage(w, h);
    const std::string path = (dir_ / "x.png").string();
    writePng(path, image);
    EXPECT_EQ(readPng(path), image) << w << "x" << h;
  }
}

TEST_F(PngFileTest, WriteLeavesNoTemporaryFileAndReplacesExisting) {
  const std::string path = (dir_ / "out.png").string();
  writePng(path, makeTestImage(4, 4));
  writePng(path, makeTestImage(5, 3));
  EXPECT_EQ(readPng(path), makeTestImage(5, 3));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "out.png");
  }
  EXPECT_EQ(files, 1);
}

TEST_F(PngFileTest, FailedWriteLeavesOldFileAndNoTemporary) {
  const std::string path = (dir_ / "keep.png").string();
  writePng(path, makeTestImage(3, 3));
  Image8 broken = makeTestImage(3, 3);
  broken.rgba.pop_back();  // size no longer matches 3x3
  expectError([&] { writePng(path, broken); }, ErrorCode::Mismatch, {path});
  expectError([&] { writePng(path, Image8{}); }, ErrorCode::InvalidArgument, {path, "0x0"});
  EXPECT_EQ(readPng(path), makeTestImage(3, 3));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(PngFileTest, FailedRenameRemovesTheTemporaryFile) {
  // The whole PNG is written to the temporary file, then rename() onto a folder fails.
  const fs::path target = dir_ / "taken.png";
  fs::create_directory(target);
  expectError([&] { writePng(target.string(), makeTestImage(8, 8)); }, ErrorCode::Io, {target.string()});
  EXPECT_TRUE(fs::is_directory(target));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(PngFileTest, WriteIntoMissingFolderNamesThePath) {
  const std::string path = (dir_ / "no" / "such" / "dir" / "a.png").string();
  expectError([&] { writePng(path, makeTestImage(2, 2)); }, ErrorCode::Io, {path});
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(PngFileTest, MissingFileIsAnIoErrorNamingIt) {
  const std::string path = (dir_ / "absent.png").string();
  expectError([&] { readPng(path); }, ErrorCode::Io, {path});
}

TEST_F(PngFileTest, NonPngFileIsAFormatError) {
  const fs::path path = dir_ / "text.png";
  const std::string text = "this is not a PNG file at all";
  writeFile(path, reinterpret_cast<const uint8_t*>(text.data()), text.size());
  expectError([&] { readPng(path.string()); }, ErrorCode::Format, {path.string(), "not a PNG"});
}

// ---- truncated and corrupt files ------------------------------------------------------------------------

TEST(PngDecode, EveryTruncatedPrefixIsRefused) {
  const Image8 image = makeTestImage(19, 11);
  const Bytes png = makePng(19, 11, 8, PNG_COLOR_TYPE_RGB_ALPHA, [&] {
    std::vector<Bytes> rows;
    for (int y = 0; y < 11; ++y) rows.emplace_back(image.at(0, y), image.at(0, y) + 19 * 4);
    return rows;
  }());
  ASSERT_EQ(decode(png), image);
  for (size_t n = 0; n < png.size(); ++n) {
    // A copy of exactly n bytes, so ASan sees any read past the prefix.
    const Bytes prefix(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      decodePng(prefix.data(), prefix.size(), "cut.png");
      ADD_FAILURE() << "prefix of " << n << " of " << png.size() << " bytes was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Format) << n << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("cut.png"), std::string::npos) << e.what();
    }
  }
}

TEST_F(PngFileTest, TruncatedFilesAreRefusedNamingTheFile) {
  const std::string full = (dir_ / "full.png").string();
  writePng(full, makeTestImage(64, 32));
  const Bytes png = readFile(full);
  for (size_t n : {size_t{0}, size_t{5}, size_t{8}, size_t{20}, size_t{33}, png.size() / 2, png.size() - 13,
                   png.size() - 1}) {
    const fs::path cut = dir_ / ("cut" + std::to_string(n) + ".png");
    writeFile(cut, png.data(), n);
    expectError([&] { readPng(cut.string()); }, ErrorCode::Format, {cut.string()});
  }
}

TEST(PngDecode, CorruptBytesAreRefused) {
  const Bytes good = makePng(4, 4, 8, PNG_COLOR_TYPE_GRAY, std::vector<Bytes>(4, Bytes{1, 2, 3, 4}));
  ASSERT_NO_THROW(decode(good));
  // Byte 8 + 8 + 5 is inside IHDR's data (CRC then fails); the last IDAT data byte breaks the zlib stream.
  for (size_t at : {size_t{1}, size_t{8 + 8 + 5}, size_t{8 + 25 + 8 + 3}, good.size() - 12 - 5}) {
    Bytes bad = good;
    bad[at] ^= 0x5A;
    expectError([&] { decode(bad); }, ErrorCode::Format, {"test.png"});
  }
}

TEST(PngDecode, GarbageZlibDataWithValidCrcIsRefused) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  putChunk(png, "IHDR", ihdr(8, 8, 8, PNG_COLOR_TYPE_RGB));
  putChunk(png, "IDAT", Bytes(40, 0xAB));
  putChunk(png, "IEND", {});
  expectError([&] { decode(png); }, ErrorCode::Format, {"test.png"});
}

long peakRssKib() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// A header claiming a huge image, followed by a tiny IDAT: refused from the
// header alone. Had the pixels been allocated first, 10^6 x 10^6 x 4 bytes
// would have thrown std::bad_alloc (or aborted under ASan), not this error;
// had libpng's row buffers been set up first (png_read_update_info), a
// 2^31-wide row would have taken gigabytes and tens of seconds to clear.
TEST(PngDecode, AbsurdDimensionsAreRefusedBeforeAllocation) {
  struct Case {
    uint32_t width, height;
    std::string text;
  };
  for (const Case& c : {Case{1000000, 1000000, "1000000x1000000"}, Case{2147483647u, 1, "2147483647x1"},
                        Case{40000, 1, "40000x1"}, Case{1, 32769, "1x32769"},
                        Case{30000, 30000, "30000x30000"}}) {  // each side fits, the pixel count does not
    Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    putChunk(png, "IHDR", ihdr(c.width, c.height, 8, PNG_COLOR_TYPE_RGB_ALPHA));
    putChunk(png, "IDAT", Bytes{0x78, 0x9C, 0x03, 0x00});
    putChunk(png, "IEND", {});
    const long rssBefore = peakRssKib();
    const auto start = std::chrono::steady_clock::now();
    expectError([&] { decode(png); }, ErrorCode::LimitExceeded, {"test.png", c.text});
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5)) << c.text;
    EXPECT_LT(peakRssKib() - rssBefore, 256 * 1024) << c.text << ": peak RSS grew by this many KiB";
  }
}

TEST(PngDecode, LargestAllowedSideIsAccepted) {
  // kMaxImageSide x 1 is within the limits: the header passes, and this file then
  // fails only for its missing pixel data, as a Format error.
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  putChunk(png, "IHDR", ihdr(kMaxImageSide, 1, 8, PNG_COLOR_TYPE_GRAY));
  putChunk(png, "IDAT", Bytes{0x78, 0x9C, 0x03, 0x00});
  putChunk(png, "IEND", {});
  expectError([&] { decode(png); }, ErrorCode::Format, {"test.png"});
}

// ---- colour types and bit depths ------------------------------------------------------------------------

TEST(PngDecode, Grey8BecomesOpaqueRgb) {
  const Image8 img = decode(makePng(3, 2, 8, PNG_COLOR_TYPE_GRAY, {Bytes{0, 100, 255}, Bytes{1, 2, 3}}));
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(px(img, 0, 0), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{100, 100, 100, 255}));
  EXPECT_EQ(px(img, 2, 0), (Rgba{255, 255, 255, 255}));
  EXPECT_EQ(px(img, 2, 1), (Rgba{3, 3, 3, 255}));
}

TEST(PngDecode, LowBitGreyExpandsToFullRange) {
  // 1-bit: 10 pixels 1011001110 packed MSB first.
  const Image8 one = decode(makePng(10, 1, 1, PNG_COLOR_TYPE_GRAY, {Bytes{0b10110011, 0b10000000}}));
  const int bits[10] = {1, 0, 1, 1, 0, 0, 1, 1, 1, 0};
  for (int x = 0; x < 10; ++x) {
    const uint8_t v = bits[x] ? 255 : 0;
    EXPECT_EQ(px(one, x, 0), (Rgba{v, v, v, 255})) << x;
  }
  // 4-bit: v -> v * 17.
  const Image8 four = decode(makePng(3, 1, 4, PNG_COLOR_TYPE_GRAY, {Bytes{0x0F, 0x70}}));
  EXPECT_EQ(px(four, 0, 0), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(px(four, 1, 0), (Rgba{255, 255, 255, 255}));
  EXPECT_EQ(px(four, 2, 0), (Rgba{119, 119, 119, 255}));
}

TEST(PngDecode, GreyAlpha8KeepsAlpha) {
  const Image8 img = decode(makePng(2, 1, 8, PNG_COLOR_TYPE_GRAY_ALPHA, {Bytes{10, 20, 200, 0}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{10, 10, 10, 20}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{200, 200, 200, 0}));
}

TEST(PngDecode, Grey16ScalesWithRounding) {
  // 0x12FF: the high byte alone would give 0x12 = 18; 4863 * 255 / 65535 = 18.9 rounds to 19.
  const Image8 img =
      decode(makePng(4, 1, 16, PNG_COLOR_TYPE_GRAY, {Bytes{0x00, 0x00, 0xFF, 0xFF, 0x12, 0xFF, 0x80, 0x80}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{0, 0, 0, 255}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{255, 255, 255, 255}));
  EXPECT_EQ(px(img, 2, 0), (Rgba{19, 19, 19, 255}));
  EXPECT_EQ(px(img, 3, 0), (Rgba{128, 128, 128, 255}));  // 0x8080 = 257 * 128
}

TEST(PngDecode, Rgb8GetsOpaqueAlpha) {
  const Image8 img = decode(makePng(2, 1, 8, PNG_COLOR_TYPE_RGB, {Bytes{1, 2, 3, 250, 251, 252}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{1, 2, 3, 255}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{250, 251, 252, 255}));
}

TEST(PngDecode, Rgba16ScalesEveryChannel) {
  const Image8 img = decode(
      makePng(1, 1, 16, PNG_COLOR_TYPE_RGB_ALPHA, {Bytes{0xFF, 0xFF, 0x00, 0x00, 0x12, 0xFF, 0x64, 0x64}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{255, 0, 19, 100}));  // 0x6464 = 257 * 100
}

TEST(PngDecode, Rgb16GetsOpaqueAlpha) {
  const Image8 img =
      decode(makePng(1, 1, 16, PNG_COLOR_TYPE_RGB, {Bytes{0x01, 0x01, 0x02, 0x02, 0xFE, 0xFE}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{1, 2, 254, 255}));
}

TEST(PngDecode, PaletteWithTransparencyExpands) {
  const Bytes plte = {255, 0, 0, 0, 255, 0, 0, 0, 255};  // red, green, blue
  const Bytes trns = {128, 0};                           // red half, green clear, blue opaque (implied)
  const Image8 img =
      decode(makePng(3, 1, 8, PNG_COLOR_TYPE_PALETTE, {Bytes{2, 0, 1}}, {{"PLTE", plte}, {"tRNS", trns}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{0, 0, 255, 255}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{255, 0, 0, 128}));
  EXPECT_EQ(px(img, 2, 0), (Rgba{0, 255, 0, 0}));
}

TEST(PngDecode, TwoBitPaletteWithoutTransparencyIsOpaque) {
  const Bytes plte = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120};
  // Indices 3, 0, 2, 1 packed MSB first: 11 00 10 01.
  const Image8 img = decode(makePng(4, 1, 2, PNG_COLOR_TYPE_PALETTE, {Bytes{0b11001001}}, {{"PLTE", plte}}));
  EXPECT_EQ(px(img, 0, 0), (Rgba{100, 110, 120, 255}));
  EXPECT_EQ(px(img, 1, 0), (Rgba{10, 20, 30, 255}));
  EXPECT_EQ(px(img, 2, 0), (Rgba{70, 80, 90, 255}));
  EXPECT_EQ(px(img, 3, 0), (Rgba{40, 50, 60, 255}));
}

TEST(PngDecode, ColourKeyTransparencyBecomesAlpha) {
  // RGB tRNS: the colour (1, 2, 3) is transparent.
  const Image8 rgb = decode(
      makePng(2, 1, 8, PNG_COLOR_TYPE_RGB, {Bytes{1, 2, 3, 1, 2, 4}}, {{"tRNS", Bytes{0, 1, 0, 2, 0, 3}}}));
  EXPECT_EQ(px(rgb, 0, 0), (Rgba{1, 2, 3, 0}));
  EXPECT_EQ(px(rgb, 1, 0), (Rgba{1, 2, 4, 255}));
  // Grey tRNS: grey 7 is transparent.
  const Image8 grey = decode(makePng(2, 1, 8, PNG_COLOR_TYPE_GRAY, {Bytes{7, 8}}, {{"tRNS", Bytes{0, 7}}}));
  EXPECT_EQ(px(grey, 0, 0), (Rgba{7, 7, 7, 0}));
  EXPECT_EQ(px(grey, 1, 0), (Rgba{8, 8, 8, 255}));
}

// Adam7 interlacing is easiest to produce with libpng's own writer; this
// helper follows the same setjmp rules as src/image/png.cpp (no destructors in
// the frame that arms setjmp).
bool writeInterlacedRgb(png_structp png, png_infop info, const Image8& image, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_ADAM7, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_set_interlace_handling(png);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  return true;
}

TEST_F(PngFileTest, InterlacedPngIsDeinterlaced) {
  const Image8 image = makeTestImage(13, 9);
  const fs::path path = dir_ / "adam7.png";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  std::vector<png_bytep> rows;
  for (int y = 0; y < image.height; ++y) rows.push_back(const_cast<png_bytep>(image.at(0, y)));
  const bool ok = writeInterlacedRgb(png, info, image, rows);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  ASSERT_TRUE(ok);
  EXPECT_EQ(readPng(path.string()), image);
}

// ---- Image8 ---------------------------------------------------------------------------------------------

TEST(Image8, ConstructorZeroesAndAtAddressesRowsTopFirst) {
  Image8 img(3, 2);
  ASSERT_EQ(img.rgba.size(), 24u);
  for (uint8_t v : img.rgba) EXPECT_EQ(v, 0);
  img.at(2, 1)[0] = 9;
  EXPECT_EQ(img.rgba[4 * (1 * 3 + 2)], 9);
  img.fill(1, 2, 3);
  EXPECT_EQ(px(img, 1, 1), (Rgba{1, 2, 3, 255}));
}

TEST(Image8, BadSizesAndCoordinatesThrow) {
  expectError([] { Image8(-1, 2); }, ErrorCode::InvalidArgument, {"-1x2"});
  expectError([] { Image8(kMaxImageSide + 1, 1); }, ErrorCode::LimitExceeded, {"32769x1"});
  expectError([] { Image8(20000, 20000); }, ErrorCode::LimitExceeded, {"20000x20000"});
  const Image8 img(2, 2);
  expectError([&] { img.at(2, 0); }, ErrorCode::OutOfRange, {"(2, 0)"});
  expectError([&] { img.at(0, -1); }, ErrorCode::OutOfRange, {"(0, -1)"});
}

}  // namespace
}  // namespace tessera
