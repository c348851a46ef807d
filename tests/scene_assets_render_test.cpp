// Every glTF model of the shared assets (../shared/assets/gltf) through the scene renderer: each image
// must show the model (a reasonable fraction of non-background pixels), and a few small CC0 / CC BY
// models are compared with golden images in tests/data/golden/ (attributions in its README.md).
//
// Skipped with a message when the shared assets are absent. Environment:
//   TESSERA_SCENE_IMAGE_DIR=DIR   also write every rendered image to DIR (to look at them);
//   TESSERA_UPDATE_GOLDENS=1      rewrite the golden images from this build instead of comparing.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <tessera/image/diff.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>
#include <tessera/scene/load.hpp>
#include <tessera/scene/render.hpp>

#include "scene_render_util.hpp"

namespace tessera {
namespace {

namespace fs = std::filesystem;

const fs::path kGltfDir = fs::path(TESSERA_SHARED_DIR) / "assets" / "gltf";
const fs::path kGoldenDir = fs::path(TESSERA_TEST_DATA_DIR) / "golden";

Image8 toImage(const ColorTarget& c) {
  Image8 image;
  image.width = c.width();
  image.height = c.height();
  image.rgba = c.toRGBA8();
  return image;
}

Image8 renderModel(const fs::path& file, int width, int height) {
  const scene::Scene s = scene::loadScene(file.string());
  scene::RenderOptions o;
  test::Frame f(width, height);
  Renderer renderer(2);
  scene::renderScene(s, o, f.color, f.depth, renderer);
  return toImage(f.color);
}

double coveredFraction(const Image8& image, const Vec3f& background) {
  const int bg[3] = {int(std::lround(background.x * 255.0f)), int(std::lround(background.y * 255.0f)),
                     int(std::lround(background.z * 255.0f))};
  size_t covered = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(int(image.rgba[i + size_t(c)]) - bg[c]) > 2) {
        ++covered;
        break;
      }
    }
  }
  return double(covered) / double(size_t(image.width) * size_t(image.height));
}

std::vector<fs::path> gltfModels() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kGltfDir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".gltf" || ext == ".glb")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SceneAssets, EveryGltfModelRendersVisibly) {
  if (!fs::is_directory(kGltfDir)) GTEST_SKIP() << "no shared glTF assets at " << kGltfDir;
  const char* outDir = std::getenv("TESSERA_SCENE_IMAGE_DIR");
  const std::vector<fs::path> files = gltfModels();
  ASSERT_GE(files.size(), 30u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const scene::Scene s = scene::loadScene(file.string());
    const Image8 image = renderModel(file, 160, 120);
    if (outDir) {
      const std::string name = file.parent_path().filename().string() + "_" + file.stem().string() + ".png";
      writePng((fs::path(outDir) / name).string(), image);
    }
    // Points and lines cover a few percent of the image; surfaces framed by the automatic camera
    // (the bounding sphere fits the image) cover much more.
    bool surfaces = false;
    for (const scene::Mesh& m : s.meshes)
      for (const scene::Primitive& p : m.primitives) surfaces = surfaces || p.triangleCount() > 0;
    const double fraction = coveredFraction(image, scene::RenderOptions{}.background);
    EXPECT_GT(fraction, surfaces ? 0.04 : 0.005);
    EXPECT_LT(fraction, 0.95);
  }
}

// Goldens: 128 x 96 renders with the default options. Tolerance: the renderer is deterministic (the
// same bits at every lane width and thread count), so a golden only moves when code moves. What the
// goldens exist to catch (a flipped texture v, a wrong colour space, reversed winding, a transposed
// rotation) changes most of a model's pixels by tens of levels; the pipeline work going on beside this
// (texture filtering and rasterizer fast paths) may legitimately move a pixel by a rounding step or
// flip the coverage of edge pixels. So: at most 2% of pixels may differ by more than 8 levels, and the
// PSNR must stay above 30 dB.
constexpr int kGoldenTolerance = 8;
constexpr double kGoldenMaxFraction = 0.02;
constexpr double kGoldenMinPsnr = 30.0;

class SceneGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(SceneGolden, MatchesItsGoldenImage) {
  const fs::path file = kGltfDir / GetParam();
  if (!fs::exists(file)) GTEST_SKIP() << "no shared asset " << file;
  const Image8 image = renderModel(file, 128, 96);
  const fs::path golden = kGoldenDir / (file.stem().string() + ".png");
  if (std::getenv("TESSERA_UPDATE_GOLDENS")) {
    writePng(golden.string(), image);
    GTEST_SKIP() << "wrote " << golden;
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " missing: run with TESSERA_UPDATE_GOLDENS=1";
  const Image8 want = readPng(golden.string());
  const ImageDiff d = compareImages(image, want, kGoldenTolerance);
  EXPECT_LE(d.fractionOverTolerance(), kGoldenMaxFraction)
      << "max error " << d.maxError << ", PSNR " << d.psnr;
  EXPECT_GE(d.psnr, kGoldenMinPsnr) << "max error " << d.maxError;
}

INSTANTIATE_TEST_SUITE_P(SmallModels, SceneGolden,
                         ::testing::Values("BoxTextured/BoxTextured.gltf",
                                           "TextureCoordinateTest/TextureCoordinateTest.gltf",
                                           "BoxVertexColors/BoxVertexColors.gltf",
                                           "TextureTransformTest/TextureTransformTest.gltf",
                                           "OrientationTest/OrientationTest.gltf"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return fs::path(info.param).stem().string();
                         });

}  // namespace
}  // namespace tessera
