// Tangent frames (from vertex tangents and from quad derivatives), normal-texel decoding and
// perturbation; tone curves and the sRGB transfer functions against their formulas in double.
#include <cmath>

#include <gtest/gtest.h>

#include <tessera/shading/normal_mapping.hpp>
#include <tessera/shading/tonemap.hpp>
#include <tessera/texture/format.hpp>

#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using test::expectClose;
using test::expectClose3;
using test::toDouble;
using test::unitD;
using test::unitF;

void expectOrthonormal(const TangentFrame<float>& f) {
  EXPECT_NEAR(length(f.tangent), 1.0f, 1e-6f);
  EXPECT_NEAR(length(f.bitangent), 1.0f, 1e-6f);
  EXPECT_NEAR(length(f.normal), 1.0f, 1e-6f);
  EXPECT_NEAR(dot(f.tangent, f.normal), 0.0f, 1e-6f);
  EXPECT_NEAR(dot(f.bitangent, f.normal), 0.0f, 1e-6f);
  EXPECT_NEAR(dot(f.tangent, f.bitangent), 0.0f, 1e-6f);
}

TEST(NormalMapping, VertexTangentFrameFollowsGltfHandedness) {
  const Vec3f n = unitF({0.1, 0.2, 1.0});
  const Vec4f t{1.0f, 0.0f, 0.3f, 1.0f};  // not orthogonal to n: Gram-Schmidt fixes it
  const TangentFrame<float> f = tangentFrame(n, t);
  expectOrthonormal(f);
  expectClose3(f.bitangent, toDouble(cross(f.normal, f.tangent)), 1e-6, 1e-7, "B = N x T");
  const TangentFrame<float> mirrored = tangentFrame(n, Vec4f{1.0f, 0.0f, 0.3f, -1.0f});
  EXPECT_EQ(mirrored.tangent, f.tangent);
  EXPECT_EQ(mirrored.bitangent, -f.bitangent);
  // The flat texel (0.5, 0.5, 1) -> (0, 0, 1) leaves the normal alone.
  const Vec3f flat = decodeNormalTexel(Vec3f(0.5f, 0.5f, 1.0f));
  EXPECT_EQ(flat, Vec3f(0.0f, 0.0f, 1.0f));
  expectClose3(perturbNormal(f, flat), toDouble(f.normal), 1e-6, 1e-7, "flat texel");
  // +x in the texel tilts the normal towards T.
  const Vec3f tilted = perturbNormal(f, decodeNormalTexel(Vec3f(0.75f, 0.5f, 1.0f)));
  EXPECT_GT(dot(tilted, f.tangent), 0.4f);
}

TEST(NormalMapping, DecodeAppliesTheScaleToXyOnly) {
  const Vec3f rgb{0.8f, 0.3f, 0.9f};
  for (float scale : {1.0f, 0.5f, 2.0f}) {
    const Vec3d raw{(0.8 * 2 - 1) * scale, (0.3 * 2 - 1) * scale, 0.9 * 2 - 1};
    expectClose3(decodeNormalTexel(rgb, scale), unitD(raw), 1e-6, 1e-7, "scale " + std::to_string(scale));
  }
}

// A quad of fragments over the plane P = origin + a x + b y_image, with uv = uv0 + J (x, y_image); the
// lanes in the 2x2 order (0, 0), (1, 0), (0, 1), (1, 1).
TangentFrame<Float<4>> derivativeFrame(Convention convention, const Vec3d& a, const Vec3d& b, const Vec2d& du,
                                       const Vec2d& dv, const Vec3d& n) {
  FragmentInput<Float<4>> in{};
  in.convention = convention;
  Vec3<Float<4>> p;
  Vec2<Float<4>> uv;
  const int xs[4] = {0, 1, 0, 1}, ys[4] = {0, 0, 1, 1};
  for (int i = 0; i < 4; ++i) {
    const Vec3d q = Vec3d{0.3, -0.2, 0.5} + a * double(xs[i]) + b * double(ys[i]);
    p.x.set(i, float(q.x));
    p.y.set(i, float(q.y));
    p.z.set(i, float(q.z));
    uv.x.set(i, float(0.25 + du.x * xs[i] + du.y * ys[i]));
    uv.y.set(i, float(0.5 + dv.x * xs[i] + dv.y * ys[i]));
  }
  const Vec3<Float<4>> nl(Float<4>(float(n.x)), Float<4>(float(n.y)), Float<4>(float(n.z)));
  return tangentFrameFromDerivatives(in, nl, p, uv);
}
Vec3f lane0(const Vec3<Float<4>>& v) { return {v.x[0], v.y[0], v.z[0]}; }

TEST(NormalMapping, DerivativeFrameMatchesTheGltfConvention) {
  // A plane facing +z, x right and y up the screen (image y down), u right and v down: glTF's
  // standard layout, whose vertex tangent would be (1, 0, 0, +1), so T = +x and B = +y (up the image).
  const Vec3d a{0.01, 0, 0}, b{0, -0.01, 0}, n{0, 0, 1};
  for (Convention c : {Convention::OpenGL, Convention::Direct3D}) {
    const TangentFrame<Float<4>> f = derivativeFrame(c, a, b, {0.02, 0.0}, {0.0, 0.02}, n);
    expectClose3(lane0(f.tangent), {1, 0, 0}, 0, 1e-6, "T");
    expectClose3(lane0(f.bitangent), {0, 1, 0}, 0, 1e-6, "B");
    // It agrees with the vertex-tangent frame of the same layout.
    const TangentFrame<float> fromVertex = tangentFrame(Vec3f(0, 0, 1), Vec4f(1, 0, 0, 1));
    expectClose3(lane0(f.bitangent), toDouble(fromVertex.bitangent), 0, 1e-6, "same as w = +1");
  }
  // A mirrored island (u runs left): T flips, B still points up the image.
  const TangentFrame<Float<4>> m = derivativeFrame(Convention::OpenGL, a, b, {-0.02, 0.0}, {0.0, 0.02}, n);
  expectClose3(lane0(m.tangent), {-1, 0, 0}, 0, 1e-6, "mirrored T");
  expectClose3(lane0(m.bitangent), {0, 1, 0}, 0, 1e-6, "mirrored B");
}

TEST(NormalMapping, DerivativeFrameRecoversDPduOnATiltedPlane) {
  // An arbitrary plane and an affine, sheared uv map: T must be dP/du made orthogonal to N, computed
  // here by inverting the 2x2 uv Jacobian in double.
  const Vec3d a{0.012, 0.004, -0.003}, b{-0.002, -0.009, 0.005};
  const Vec3d n = unitD(cross(a, b)) * -1.0;      // either orientation of the plane
  const Vec2d du{0.03, 0.01}, dv{-0.005, 0.025};  // (du/dx, du/dy), (dv/dx, dv/dy)
  const double det = du.x * dv.y - dv.x * du.y;
  const Vec3d dPdu = (a * dv.y - b * dv.x) / det;
  const Vec3d dPdv = (b * du.x - a * du.y) / det;
  const TangentFrame<Float<4>> f = derivativeFrame(Convention::OpenGL, a, b, du, dv, n);
  const Vec3d tWant = unitD(dPdu - n * dot(n, dPdu));
  expectClose3(lane0(f.tangent), tWant, 0, 2e-4, "T");  // float derivatives of ~1e-2 steps: ~1e-5 relative
  EXPECT_LT(dot(toDouble(lane0(f.bitangent)), dPdv), 0.0) << "B points to decreasing v";
  EXPECT_NEAR(std::fabs(dot(toDouble(lane0(f.bitangent)), unitD(cross(n, tWant)))), 1.0, 1e-4);
  // All four lanes hold the one frame (coarse derivatives).
  for (int i = 1; i < 4; ++i) EXPECT_EQ(f.tangent.x[i], f.tangent.x[0]);
}

TEST(NormalMapping, DegenerateUvFallsBackToAFrameAroundN) {
  const TangentFrame<Float<4>> f =
      derivativeFrame(Convention::OpenGL, {0.01, 0, 0}, {0, -0.01, 0}, {0.0, 0.0}, {0.0, 0.0}, {0, 0, 1});
  const TangentFrame<float> f0{lane0(f.tangent), lane0(f.bitangent), lane0(f.normal)};
  expectOrthonormal(f0);
}

// ---- tone mapping and sRGB ----------------------------------------------------------------------------

double srgbEncodeD(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }
double srgbDecodeD(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

TEST(ToneMap, SrgbTransferFunctionsMatchIec61966) {
  for (double c : {0.0, 0.001, 0.0031308, 0.004, 0.01, 0.1, 0.18, 0.5, 0.73, 0.999, 1.0}) {
    expectClose(linearToSrgb(float(c)), srgbEncodeD(c), 2e-6, 1e-7, "encode " + std::to_string(c));
    expectClose(srgbToLinear(float(c)), srgbDecodeD(c), 3e-6, 1e-8, "decode " + std::to_string(c));
    expectClose(srgbToLinear(linearToSrgb(float(c))), c, 1e-5, 1e-7, "round trip");
  }
  EXPECT_EQ(linearToSrgb(-0.5f), 0.0f);
  EXPECT_EQ(linearToSrgb(7.0f), linearToSrgb(1.0f));
  EXPECT_EQ(linearToSrgb(std::nanf("")), 0.0f);
  // The 8-bit encoder of the texture formats agrees to the byte.
  for (int i = 0; i <= 100; ++i) {
    const float c = float(i) / 100.0f;
    EXPECT_EQ(int(std::lround(linearToSrgb(c) * 255.0f)), int(texel::linearToSrgb8(c))) << c;
  }
}

TEST(ToneMap, ReinhardAcesAndExposure) {
  for (double c : {0.0, 0.05, 0.5, 1.0, 4.0, 100.0}) {
    expectClose(toneMapReinhard(Vec3f(float(c))).x, c / (1 + c), 1e-6, 0.0, "Reinhard");
    const double aces = std::clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
    expectClose(toneMapAces(Vec3f(float(c))).y, aces, 1e-5, 1e-7, "ACES");
  }
  EXPECT_EQ(toneMapAces(Vec3f(1e6f)).z, 1.0f);
  expectClose(exposureFromEv100(0.0f), 1.0 / 1.2, 1e-6, 0.0, "EV 0");
  expectClose(exposureFromEv100(3.0f), 1.0 / (1.2 * 8.0), 1e-6, 0.0, "EV 3");
  EXPECT_EQ(applyExposure(Vec3f(1.0f, 2.0f, 4.0f), 0.5f), Vec3f(0.5f, 1.0f, 2.0f));
}

}  // namespace
}  // namespace tessera::shading
