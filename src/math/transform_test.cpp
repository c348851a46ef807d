// Tests for the transform builders against the GLU / OpenGL / Direct3D formulas written out, plus the
// geometric properties each builder promises (where points go, handedness, depth ranges).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <tessera/math/transform.hpp>

namespace tessera {
namespace {

constexpr double kPi = std::numbers::pi;

double maxAbsDiff(const Mat4d& a, const Mat4d& b) {
  double worst = 0;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) worst = std::max(worst, std::fabs(a(r, c) - b(r, c)));
  return worst;
}
void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
// Clip -> NDC.
Vec3d project(const Mat4d& m, const Vec3d& p) {
  const Vec4d c = m * Vec4d(p, 1.0);
  return c.xyz() / c.w;
}
// A row-major m[row][col] array, as the reference code below writes the GL matrices.
Mat4d fromArray(const double a[4][4]) {
  return Mat4d::fromRows({a[0][0], a[0][1], a[0][2], a[0][3]}, {a[1][0], a[1][1], a[1][2], a[1][3]},
                         {a[2][0], a[2][1], a[2][2], a[2][3]}, {a[3][0], a[3][1], a[3][2], a[3][3]});
}

// ---- reference implementations, transcribed from GLU / the OpenGL man pages ------------------------------
// gluLookAt (Mesa libGLU): forward, side = forward x up (normalized), up' = side x forward; M rows are
// side, up', -forward; then glTranslated(-eye) multiplies on the right.
Mat4d gluLookAtRef(double ex, double ey, double ez, double cx, double cy, double cz, double ux, double uy,
                   double uz) {
  double f[3] = {cx - ex, cy - ey, cz - ez};
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fl;
  double s[3] = {f[1] * uz - f[2] * uy, f[2] * ux - f[0] * uz, f[0] * uy - f[1] * ux};
  const double sl = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (double& v : s) v /= sl;
  const double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
  const double m[4][4] = {
      {s[0], s[1], s[2], 0}, {u[0], u[1], u[2], 0}, {-f[0], -f[1], -f[2], 0}, {0, 0, 0, 1}};
  const double t[4][4] = {{1, 0, 0, -ex}, {0, 1, 0, -ey}, {0, 0, 1, -ez}, {0, 0, 0, 1}};
  return fromArray(m) * fromArray(t);
}
// gluPerspective (Mesa libGLU): deltaZ = far - near, cotangent = cos(radians) / sin(radians).
Mat4d gluPerspectiveRef(double fovyDeg, double aspect, double zNear, double zFar) {
  const double radians = fovyDeg / 2 * kPi / 180;
  const double deltaZ = zFar - zNear;
  const double cotangent = std::cos(radians) / std::sin(radians);
  const double m[4][4] = {{cotangent / aspect, 0, 0, 0},
                          {0, cotangent, 0, 0},
                          {0, 0, -(zFar + zNear) / deltaZ, -2 * zNear * zFar / deltaZ},
                          {0, 0, -1, 0}};
  return fromArray(m);
}
// glFrustum man page.
Mat4d glFrustumRef(double l, double r, double b, double t, double n, double f) {
  const double A = (r + l) / (r - l), B = (t + b) / (t - b), C = -(f + n) / (f - n), D = -2 * f * n / (f - n);
  const double m[4][4] = {
      {2 * n / (r - l), 0, A, 0}, {0, 2 * n / (t - b), B, 0}, {0, 0, C, D}, {0, 0, -1, 0}};
  return fromArray(m);
}
// glOrtho man page.
Mat4d glOrthoRef(double l, double r, double b, double t, double n, double f) {
  const double m[4][4] = {{2 / (r - l), 0, 0, -(r + l) / (r - l)},
                          {0, 2 / (t - b), 0, -(t + b) / (t - b)},
                          {0, 0, -2 / (f - n), -(f + n) / (f - n)},
                          {0, 0, 0, 1}};
  return fromArray(m);
}
// glRotate man page (axis normalized).
Mat4d glRotateRef(double angleDeg, double x, double y, double z) {
  const double len = std::sqrt(x * x + y * y + z * z);
  x /= len, y /= len, z /= len;
  const double c = std::cos(angleDeg * kPi / 180), s = std::sin(angleDeg * kPi / 180);
  const double m[4][4] = {{x * x * (1 - c) + c, x * y * (1 - c) - z * s, x * z * (1 - c) + y * s, 0},
                          {y * x * (1 - c) + z * s, y * y * (1 - c) + c, y * z * (1 - c) - x * s, 0},
                          {x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z * (1 - c) + c, 0},
                          {0, 0, 0, 1}};
  return fromArray(m);
}
// D3DXMatrixPerspectiveFovLH, transposed to column vectors: yScale = cot(fovY/2), xScale = yScale/aspect,
// row 2 = (0, 0, zf/(zf-zn), -zn*zf/(zf-zn)), row 3 = (0, 0, 1, 0).
Mat4d d3dPerspectiveFovLHRef(double fovy, double aspect, double zn, double zf) {
  const double yScale = 1 / std::tan(fovy / 2), xScale = yScale / aspect;
  const double m[4][4] = {
      {xScale, 0, 0, 0}, {0, yScale, 0, 0}, {0, 0, zf / (zf - zn), -zn * zf / (zf - zn)}, {0, 0, 1, 0}};
  return fromArray(m);
}
// D3DXMatrixOrthoOffCenterLH, transposed to column vectors.
Mat4d d3dOrthoOffCenterLHRef(double l, double r, double b, double t, double zn, double zf) {
  const double m[4][4] = {{2 / (r - l), 0, 0, (l + r) / (l - r)},
                          {0, 2 / (t - b), 0, (t + b) / (b - t)},
                          {0, 0, 1 / (zf - zn), zn / (zn - zf)},
                          {0, 0, 0, 1}};
  return fromArray(m);
}

// ---- affine -----------------------------------------------------------------------------------------------
TEST(TransformTest, TranslateAndScale) {
  EXPECT_EQ(transformPoint(translate(Vec3d(1, 2, 3)), Vec3d(10, 20, 30)), Vec3d(11, 22, 33));
  EXPECT_EQ(transformDirection(translate(Vec3d(1, 2, 3)), Vec3d(10, 20, 30)), Vec3d(10, 20, 30));
  EXPECT_EQ(transformPoint(scale(Vec3d(2, 3, 4)), Vec3d(1, 1, 1)), Vec3d(2, 3, 4));
  EXPECT_EQ(transformPoint(scale(0.5), Vec3d(2, 4, 6)), Vec3d(1, 2, 3));
  const Mat4d mirror = scale(Vec3d(-1, 1, 1));
  EXPECT_EQ(transformPoint(mirror, Vec3d(1, 2, 3)), Vec3d(-1, 2, 3));
  EXPECT_EQ(determinant(mirror), -1.0);
  EXPECT_EQ(inverse(translate(Vec3d(1, 2, 3))), translate(Vec3d(-1, -2, -3)));
  // Composition: translate * scale scales first.
  EXPECT_EQ(transformPoint(translate(Vec3d(1, 0, 0)) * scale(2.0), Vec3d(1, 1, 1)), Vec3d(3, 2, 2));
}

TEST(TransformTest, AxisRotationsAreRightHanded) {
  const double q = kPi / 2;
  expectNear(transformPoint(rotateZ(q), Vec3d(1, 0, 0)), Vec3d(0, 1, 0), 1e-15);
  expectNear(transformPoint(rotateX(q), Vec3d(0, 1, 0)), Vec3d(0, 0, 1), 1e-15);
  expectNear(transformPoint(rotateY(q), Vec3d(0, 0, 1)), Vec3d(1, 0, 0), 1e-15);
  for (double a : {-2.0, -0.3, 0.0, 0.7, 1.5, 3.0, 10.0}) {
    EXPECT_LT(maxAbsDiff(rotateX(a), glRotateRef(a * 180 / kPi, 1, 0, 0)), 1e-15);
    EXPECT_LT(maxAbsDiff(rotateY(a), glRotateRef(a * 180 / kPi, 0, 1, 0)), 1e-15);
    EXPECT_LT(maxAbsDiff(rotateZ(a), glRotateRef(a * 180 / kPi, 0, 0, 1)), 1e-15);
    // The deterministic double sin / cos agree with libm to the last bit or so.
    EXPECT_NEAR(rotateX(a)(1, 1), std::cos(a), 2e-16);
    EXPECT_NEAR(rotateX(a)(2, 1), std::sin(a), 2e-16);
  }
}

TEST(TransformTest, RotateArbitraryAxisMatchesGlRotate) {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec3d axis(d(rng), d(rng), d(rng) + 0.01);
    const double angle = 4 * kPi * d(rng);
    const Mat4d m = rotate(angle, axis);
    EXPECT_LT(maxAbsDiff(m, glRotateRef(angle * 180 / kPi, axis.x, axis.y, axis.z)), 1e-14);
    // A rotation: orthonormal, det +1, the axis is fixed.
    EXPECT_LT(maxAbsDiff(transpose(m) * m, Mat4d::identity()), 1e-14);
    EXPECT_NEAR(determinant(m), 1.0, 1e-14);
    expectNear(transformDirection(m, axis), axis, 1e-14);
  }
}

TEST(TransformTest, ShearMovesEachCoordinateByTheOthers) {
  const Mat4d m = shear(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
  // x' = x + 1 y + 2 z, y' = 3 x + y + 4 z, z' = 5 x + 6 y + z.
  EXPECT_EQ(transformPoint(m, Vec3d(1, 10, 100)), Vec3d(1 + 10 + 200, 3 + 10 + 400, 5 + 60 + 100));
  EXPECT_EQ(transformPoint(shear(0.5, 0.0, 0.0, 0.0, 0.0, 0.0), Vec3d(0, 2, 7)), Vec3d(1, 2, 7));
}

// ---- view -------------------------------------------------------------------------------------------------
TEST(TransformTest, LookAtMatchesGluLookAt) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-10, 10);
  for (int i = 0; i < 200; ++i) {
    const Vec3d eye(d(rng), d(rng), d(rng)), center(d(rng), d(rng), d(rng)), up(d(rng), d(rng), d(rng));
    const Mat4d m = lookAt(eye, center, up);
    const Mat4d ref = gluLookAtRef(eye.x, eye.y, eye.z, center.x, center.y, center.z, up.x, up.y, up.z);
    EXPECT_LT(maxAbsDiff(m, ref), 1e-12) << i;
  }
}

TEST(TransformTest, LookAtPutsCenterDownMinusZ) {
  const Vec3d eye(1, 2, 3), center(4, -2, 3), up(0, 0, 1);
  const Mat4d m = lookAt(eye, center, up);
  expectNear(transformPoint(m, eye), Vec3d(0, 0, 0), 1e-15);
  expectNear(transformPoint(m, center), Vec3d(0, 0, -5), 1e-14);
  const Vec3d upView = transformDirection(m, up);
  EXPECT_NEAR(upView.x, 0.0, 1e-15);
  EXPECT_GT(upView.y, 0.0);
  EXPECT_NEAR(determinant(m), 1.0, 1e-14);  // a rigid motion, no mirror
  // Default camera: eye on +Z looking at the origin is the identity rotation.
  EXPECT_LT(maxAbsDiff(lookAt(Vec3d(0, 0, 5), Vec3d(0, 0, 0), Vec3d(0, 1, 0)), translate(Vec3d(0, 0, -5))),
            1e-15);
}

TEST(TransformTest, LookAtLHPutsCenterDownPlusZ) {
  const Vec3d eye(1, 2, 3), center(4, -2, 3), up(0, 0, 1);
  const Mat4d lh = lookAtLH(eye, center, up);
  expectNear(transformPoint(lh, center), Vec3d(0, 0, 5), 1e-14);
  EXPECT_GT(transformDirection(lh, up).y, 0.0);
  // LH view = diag(-1, 1, -1) * RH view: same up, forward and right both flipped.
  EXPECT_LT(maxAbsDiff(lh, scale(Vec3d(-1, 1, -1)) * lookAt(eye, center, up)), 1e-14);
}

// ---- projections ------------------------------------------------------------------------------------------
TEST(TransformTest, PerspectiveMatchesGluPerspective) {
  for (double fovyDeg : {30.0, 60.0, 90.0, 120.0})
    for (double aspect : {0.5, 1.0, 16.0 / 9})
      for (auto [n, f] : {std::pair{0.1, 100.0}, std::pair{1.0, 10.0}, std::pair{0.01, 1e5}}) {
        const Mat4d m = perspective(fovyDeg * kPi / 180, aspect, n, f);
        EXPECT_LT(maxAbsDiff(m, gluPerspectiveRef(fovyDeg, aspect, n, f)), 1e-12 * f) << fovyDeg;
      }
}

TEST(TransformTest, PerspectiveDepthRanges) {
  const double n = 0.5, f = 50, fovy = 1.0, aspect = 1.5;
  const Mat4d gl = perspective(fovy, aspect, n, f, ClipDepth::MinusOneToOne);
  const Mat4d zo = perspective(fovy, aspect, n, f, ClipDepth::ZeroToOne);
  EXPECT_NEAR(project(gl, Vec3d(0, 0, -n)).z, -1.0, 1e-14);
  EXPECT_NEAR(project(gl, Vec3d(0, 0, -f)).z, 1.0, 1e-14);
  EXPECT_NEAR(project(zo, Vec3d(0, 0, -n)).z, 0.0, 1e-14);
  EXPECT_NEAR(project(zo, Vec3d(0, 0, -f)).z, 1.0, 1e-14);
  // w = -z_view for both.
  EXPECT_EQ((zo * Vec4d(0, 0, -7, 1)).w, 7.0);
  // The top of the field of view maps to y = 1, the right edge to x = 1.
  const double d = 3, halfH = d * std::tan(fovy / 2);
  EXPECT_NEAR(project(gl, Vec3d(0, halfH, -d)).y, 1.0, 1e-14);
  EXPECT_NEAR(project(zo, Vec3d(halfH * aspect, 0, -d)).x, 1.0, 1e-14);
  // Both depth ranges agree after the affine remap z01 = (z + 1) / 2.
  for (double z : {-0.6, -2.0, -13.0, -49.0})
    EXPECT_NEAR(project(zo, Vec3d(0, 0, z)).z, (project(gl, Vec3d(0, 0, z)).z + 1) / 2, 1e-14);
  // Float, as used: build in double, cast.
  const Mat4f glf(gl);
  const Vec4f c = glf * Vec4f(0, 0, -static_cast<float>(f), 1);
  EXPECT_NEAR(c.z / c.w, 1.0f, 1e-6f);
}

TEST(TransformTest, FrustumMatchesGlFrustum) {
  const double cases[][6] = {{-1, 1, -1, 1, 1, 10}, {-2, 1, -0.5, 1.5, 0.1, 100}, {0.5, 3, -3, -1, 2, 5}};
  for (const auto& k : cases) {
    EXPECT_LT(maxAbsDiff(frustum(k[0], k[1], k[2], k[3], k[4], k[5]),
                         glFrustumRef(k[0], k[1], k[2], k[3], k[4], k[5])),
              1e-14);
    const Mat4d zo = frustum(k[0], k[1], k[2], k[3], k[4], k[5], ClipDepth::ZeroToOne);
    // The near-plane corners map to the NDC corners at depth 0; the far plane is depth 1.
    const Vec3d lb = project(zo, Vec3d(k[0], k[2], -k[4])), rt = project(zo, Vec3d(k[1], k[3], -k[4]));
    expectNear(lb, Vec3d(-1, -1, 0), 1e-14);
    expectNear(rt, Vec3d(1, 1, 0), 1e-14);
    EXPECT_NEAR(project(zo, Vec3d(0, 0, -k[5])).z, 1.0, 1e-14);
  }
  // perspective == the symmetric frustum.
  const double fovy = 0.9, aspect = 1.25, n = 0.3, f = 30, t = n * std::tan(fovy / 2), r = t * aspect;
  for (auto depth : {ClipDepth::MinusOneToOne, ClipDepth::ZeroToOne})
    EXPECT_LT(maxAbsDiff(perspective(fovy, aspect, n, f, depth), frustum(-r, r, -t, t, n, f, depth)), 1e-13);
}

TEST(TransformTest, OrthoMatchesGlOrtho) {
  const double cases[][6] = {{-1, 1, -1, 1, -1, 1}, {0, 640, 480, 0, -10, 10}, {-3, 5, -2, 7, 0.5, 20}};
  for (const auto& k : cases) {
    const Mat4d m = ortho(k[0], k[1], k[2], k[3], k[4], k[5]);
    EXPECT_LT(maxAbsDiff(m, glOrthoRef(k[0], k[1], k[2], k[3], k[4], k[5])), 1e-15);
    expectNear(project(m, Vec3d(k[0], k[2], -k[4])), Vec3d(-1, -1, -1), 1e-14);
    expectNear(project(m, Vec3d(k[1], k[3], -k[5])), Vec3d(1, 1, 1), 1e-14);
    const Mat4d zo = ortho(k[0], k[1], k[2], k[3], k[4], k[5], ClipDepth::ZeroToOne);
    expectNear(project(zo, Vec3d(k[0], k[2], -k[4])), Vec3d(-1, -1, 0), 1e-14);
    expectNear(project(zo, Vec3d(k[1], k[3], -k[5])), Vec3d(1, 1, 1), 1e-14);
  }
  // The identity box is glOrtho(-1, 1, -1, 1, 1, -1) (z not flipped).
  EXPECT_EQ(ortho(-1.0, 1.0, -1.0, 1.0, 1.0, -1.0), Mat4d::identity());
}

TEST(TransformTest, LeftHandedProjections) {
  const double fovy = 1.1, aspect = 4.0 / 3, n = 0.2, f = 200;
  const Mat4d zo = perspectiveLH(fovy, aspect, n, f);  // default ZeroToOne
  EXPECT_LT(maxAbsDiff(zo, d3dPerspectiveFovLHRef(fovy, aspect, n, f)), 1e-12);
  EXPECT_NEAR(project(zo, Vec3d(0, 0, n)).z, 0.0, 1e-14);
  EXPECT_NEAR(project(zo, Vec3d(0, 0, f)).z, 1.0, 1e-13);
  const Mat4d no = perspectiveLH(fovy, aspect, n, f, ClipDepth::MinusOneToOne);
  EXPECT_NEAR(project(no, Vec3d(0, 0, n)).z, -1.0, 1e-14);
  EXPECT_NEAR(project(no, Vec3d(0, 0, f)).z, 1.0, 1e-13);
  // LH projection = RH projection after mirroring z (view z -> -z).
  for (auto depth : {ClipDepth::MinusOneToOne, ClipDepth::ZeroToOne})
    EXPECT_LT(maxAbsDiff(perspectiveLH(fovy, aspect, n, f, depth),
                         perspective(fovy, aspect, n, f, depth) * scale(Vec3d(1, 1, -1))),
              1e-13);

  const Mat4d o = orthoLH(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0);
  EXPECT_LT(maxAbsDiff(o, d3dOrthoOffCenterLHRef(-2, 3, -1, 4, 0.5, 9)), 1e-15);
  expectNear(project(o, Vec3d(-2, -1, 0.5)), Vec3d(-1, -1, 0), 1e-15);
  expectNear(project(o, Vec3d(3, 4, 9)), Vec3d(1, 1, 1), 1e-15);
  const Mat4d o2 = orthoLH(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0, ClipDepth::MinusOneToOne);
  expectNear(project(o2, Vec3d(3, 4, 0.5)), Vec3d(1, 1, -1), 1e-15);
  EXPECT_LT(maxAbsDiff(o2, ortho(-2.0, 3.0, -1.0, 4.0, 0.5, 9.0) * scale(Vec3d(1, 1, -1))), 1e-15);
}

// ---- normals ----------------------------------------------------------------------------------------------
TEST(TransformTest, NormalMatrixKeepsNormalsPerpendicular) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> d(-1, 1);
  const Mat4d model = translate(Vec3d(3, -1, 2)) * rotate(0.7, Vec3d(1, 2, 3)) * scale(Vec3d(5, 0.2, -2)) *
                      shear(0.3, 0.0, 0.0, 0.0, 0.0, 0.1);
  const Mat3d nm = normalMatrix(model);
  double naiveWorst = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3d n = normalize(Vec3d(d(rng), d(rng), d(rng)));
    // A tangent: anything perpendicular to n.
    const Vec3d t = cross(n, Vec3d(d(rng), d(rng), d(rng)));
    const Vec3d tw = transformDirection(model, t);
    const Vec3d nw = normalize(nm * n);
    EXPECT_NEAR(dot(nw, tw) / length(tw), 0.0, 1e-13);
    naiveWorst = std::max(naiveWorst, std::fabs(dot(normalize(Mat3d(model) * n), tw)) / length(tw));
  }
  EXPECT_GT(naiveWorst, 0.1);  // sanity: the plain model matrix does not keep them perpendicular
  // For a pure rotation the normal matrix is the rotation itself.
  const Mat4d r = rotate(1.2, Vec3d(0, 1, 1));
  const Mat3d nr = normalMatrix(r), r3(r);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(nr(a, b), r3(a, b), 1e-15);
}

TEST(TransformTest, FloatBuildersAgreeWithDouble) {
  // float builders use the float lane sin / cos; they must agree with double-then-cast to float rounding.
  const Mat4f a = rotate(0.8f, Vec3f(1, 2, 2));
  const Mat4f b = Mat4f(rotate(0.8, Vec3d(1, 2, 2)));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a(r, c), b(r, c), 1e-6f);
  const Mat4f p = perspective(1.0f, 1.5f, 0.1f, 100.0f);
  const Mat4f pd = Mat4f(perspective(1.0, 1.5, 0.1, 100.0));
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(p(r, c), pd(r, c), 1e-6f * std::max(1.0f, std::fabs(pd(r, c))));
}

}  // namespace
}  // namespace tessera
