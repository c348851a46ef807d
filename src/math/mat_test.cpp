// Tests for Mat3 / Mat4: layout, products in the documented order, transpose, determinant, inverse,
// element-type conversion, and bit-identical results for scalar matrices times lane vectors.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include <tessera/math/mat.hpp>

namespace tessera {
namespace {

template <class T> Mat4<T> randomMat4(std::mt19937& rng, double lo = -2.0, double hi = 2.0) {
  std::uniform_real_distribution<double> d(lo, hi);
  Mat4<T> m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m(r, c) = T(d(rng));
  return m;
}
template <class T> Mat3<T> randomMat3(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  Mat3<T> m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m(r, c) = T(d(rng));
  return m;
}
template <class M> double maxAbsDiff(const M& a, const M& b, int n) {
  double worst = 0;
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) worst = std::max(worst, std::fabs(double(a(r, c)) - double(b(r, c))));
  return worst;
}
uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

TEST(MatTest, ColumnMajorLayoutAndAccessors) {
  const Mat4f m = Mat4f::fromRows({1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16});
  EXPECT_EQ(m(0, 1), 2.0f);  // row 0, column 1
  EXPECT_EQ(m(2, 0), 9.0f);
  EXPECT_EQ(m.col[3].x, 4.0f);
  EXPECT_EQ(m.col[0].w, 13.0f);
  // In memory: column after column, the float[16] glUniformMatrix4fv(transpose = GL_FALSE) takes.
  static_assert(sizeof(Mat4f) == 16 * sizeof(float));
  float raw[16];
  std::memcpy(raw, &m, sizeof raw);
  const float expected[16] = {1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15, 4, 8, 12, 16};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(raw[i], expected[i]) << i;
  EXPECT_EQ(m.row(1), Vec4f(5, 6, 7, 8));

  const Mat3d m3 = Mat3d::fromRows({1, 2, 3}, {4, 5, 6}, {7, 8, 9});
  EXPECT_EQ(m3(1, 2), 6.0);
  EXPECT_EQ(m3.col[2], Vec3d(3, 6, 9));
}

TEST(MatTest, IdentityAndZero) {
  const Mat4d id = Mat4d::identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(id(r, c), r == c ? 1.0 : 0.0);
  const Mat3f zero;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(zero(r, c), 0.0f);
  std::mt19937 rng(1);
  const Mat4d a = randomMat4<double>(rng);
  EXPECT_EQ(a * id, a);
  EXPECT_EQ(id * a, a);
}

TEST(MatTest, MatrixVectorProductWrittenOut) {
  const Mat4d m = Mat4d::fromRows({1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16});
  const Vec4d v(1, -1, 2, 0.5);
  EXPECT_EQ(m * v, Vec4d(1 - 2 + 6 + 2, 5 - 6 + 14 + 4, 9 - 10 + 22 + 6, 13 - 14 + 30 + 8));
  const Mat3d m3 = Mat3d::fromRows({1, 2, 3}, {4, 5, 6}, {7, 8, 9});
  EXPECT_EQ(m3 * Vec3d(1, 0, -1), Vec3d(-2, -2, -2));
}

TEST(MatTest, SumOrderIsColumnsLeftToRight) {
  // r = ((c0 x + c1 y) + c2 z) + c3 w, evaluated in float: pick values where another order differs.
  const Mat4f m = Mat4f::fromRows({1e8f, 1.0f, -1e8f, 1.0f}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0});
  const Vec4f v(1, 1, 1, 1);
  const float expected =
      ((1e8f * 1.0f + 1.0f * 1.0f) + -1e8f * 1.0f) + 1.0f * 1.0f;  // = 1 (the first 1 is lost)
  EXPECT_EQ((m * v).x, expected);
  EXPECT_EQ(expected, 1.0f);
}

TEST(MatTest, MatrixProductComposesRightToLeft) {
  std::mt19937 rng(2);
  for (int i = 0; i < 100; ++i) {
    const Mat4d a = randomMat4<double>(rng), b = randomMat4<double>(rng);
    const Vec4d v(0.3, -1.2, 2.5, 1.0);
    const Vec4d lhs = (a * b) * v, rhs = a * (b * v);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(lhs[k], rhs[k], 1e-12);
    // (A B).col[j] = A * B.col[j], bit for bit.
    const Mat4d ab = a * b;
    for (int j = 0; j < 4; ++j) EXPECT_EQ(ab.col[j], a * b.col[j]);
  }
  const Mat3d a = Mat3d::fromRows({1, 2, 0}, {0, 1, 0}, {0, 0, 1});
  const Mat3d b = Mat3d::fromRows({1, 0, 0}, {3, 1, 0}, {0, 0, 1});
  EXPECT_EQ(a * b, Mat3d::fromRows({7, 2, 0}, {3, 1, 0}, {0, 0, 1}));
  Mat3d c = a;
  c *= b;
  EXPECT_EQ(c, a * b);
}

TEST(MatTest, Transpose) {
  const Mat4d m = Mat4d::fromRows({1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16});
  const Mat4d t = transpose(m);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(t(r, c), m(c, r));
  EXPECT_EQ(transpose(t), m);
  const Mat3f m3 = Mat3f::fromRows({1, 2, 3}, {4, 5, 6}, {7, 8, 9});
  EXPECT_EQ(transpose(m3), Mat3f::fromRows({1, 4, 7}, {2, 5, 8}, {3, 6, 9}));
}

TEST(MatTest, DeterminantKnownValues) {
  EXPECT_EQ(determinant(Mat4d::identity()), 1.0);
  EXPECT_EQ(determinant(Mat4d(2.0)), 16.0);
  EXPECT_EQ(determinant(Mat3d::fromRows({2, 0, 1}, {1, 3, 2}, {1, 1, 1})), 2 * (3 - 2) - 0 + 1 * (1 - 3));
  // Upper triangular: product of the diagonal.
  EXPECT_EQ(determinant(Mat4d::fromRows({2, 7, 1, 8}, {0, 3, 2, 8}, {0, 0, -1, 4}, {0, 0, 0, 5})), -30.0);
  // A row swap flips the sign.
  EXPECT_EQ(determinant(Mat4d::fromRows({0, 1, 0, 0}, {1, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1})), -1.0);
  // Cofactor expansion along the first row, written out.
  const Mat4d m = Mat4d::fromRows({3, 2, 0, 1}, {4, 0, 1, 2}, {3, 0, 2, 1}, {9, 2, 3, 1});
  EXPECT_EQ(determinant(m), 24.0);
}

TEST(MatTest, DeterminantIsMultiplicative) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Mat4d a = randomMat4<double>(rng), b = randomMat4<double>(rng);
    const double lhs = determinant(a * b), rhs = determinant(a) * determinant(b);
    EXPECT_NEAR(lhs, rhs, 1e-11 * std::max(1.0, std::fabs(rhs)));
    const Mat3d c = randomMat3<double>(rng), d = randomMat3<double>(rng);
    EXPECT_NEAR(determinant(c * d), determinant(c) * determinant(d),
                1e-12 * std::max(1.0, std::fabs(determinant(c * d))));
    EXPECT_NEAR(determinant(transpose(a)), determinant(a), 1e-12 * std::max(1.0, std::fabs(determinant(a))));
  }
}

TEST(MatTest, InverseOfRandomMatricesDouble) {
  std::mt19937 rng(4);
  int tested = 0;
  for (int i = 0; i < 1000; ++i) {
    const Mat4d m = randomMat4<double>(rng);
    if (std::fabs(determinant(m)) < 0.05) continue;  // keep the condition number reasonable
    ++tested;
    const Mat4d inv = inverse(m);
    EXPECT_LT(maxAbsDiff(inv * m, Mat4d::identity(), 4), 1e-11);
    EXPECT_LT(maxAbsDiff(m * inv, Mat4d::identity(), 4), 1e-11);
    EXPECT_NEAR(determinant(inv) * determinant(m), 1.0, 1e-10);
  }
  EXPECT_GT(tested, 800);
  for (int i = 0; i < 1000; ++i) {
    const Mat3d m = randomMat3<double>(rng);
    if (std::fabs(determinant(m)) < 0.05) continue;
    EXPECT_LT(maxAbsDiff(inverse(m) * m, Mat3d::identity(), 3), 1e-12);
  }
}

TEST(MatTest, InverseOfRandomMatricesFloat) {
  std::mt19937 rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Mat4d md = randomMat4<double>(rng);
    if (std::fabs(determinant(md)) < 0.2) continue;
    const Mat4f m(md);
    EXPECT_LT(maxAbsDiff(inverse(m) * m, Mat4f::identity(), 4), 2e-4);
    const Mat3f m3(md);
    if (std::fabs(determinant(m3)) < 0.2) continue;
    EXPECT_LT(maxAbsDiff(inverse(m3) * m3, Mat3f::identity(), 3), 1e-4);
  }
}

TEST(MatTest, InverseOfKnownAffineMatrix) {
  // Translation by (1, 2, 3) after scale by 2: inverse is scale 1/2 after translation by -(1, 2, 3).
  const Mat4d m = Mat4d::fromRows({2, 0, 0, 1}, {0, 2, 0, 2}, {0, 0, 2, 3}, {0, 0, 0, 1});
  const Mat4d expected = Mat4d::fromRows({0.5, 0, 0, -0.5}, {0, 0.5, 0, -1}, {0, 0, 0.5, -1.5}, {0, 0, 0, 1});
  EXPECT_EQ(inverse(m), expected);
}

TEST(MatTest, SingularInverseGivesNonFinite) {
  const Mat4d m = Mat4d::fromRows({1, 2, 3, 4}, {2, 4, 6, 8}, {0, 1, 0, 1}, {1, 0, 1, 0});
  EXPECT_EQ(determinant(m), 0.0);
  const Mat4d inv = inverse(m);  // must not throw
  bool anyNonFinite = false;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) anyNonFinite |= !std::isfinite(inv(r, c));
  EXPECT_TRUE(anyNonFinite);
  const Mat3f zero;
  EXPECT_TRUE(std::isnan(inverse(zero)(0, 0)));
}

TEST(MatTest, ElementTypeConversionAndBlocks) {
  const Mat4d md =
      Mat4d::fromRows({0.1, 0.2, 0.3, 0.4}, {1, 2, 3, 4}, {1.0 / 3, 2.0 / 3, 1, 2}, {0, 0, 0, 1});
  const Mat4f mf = Mat4f(md);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(mf(r, c), static_cast<float>(md(r, c)));
  const Mat4d back(mf);
  EXPECT_EQ(back(0, 0), double(0.1f));

  const Mat3d ul = upperLeft(md);
  EXPECT_EQ(ul, Mat3d::fromRows({0.1, 0.2, 0.3}, {1, 2, 3}, {1.0 / 3, 2.0 / 3, 1}));
  const Mat3f ulf(md);  // upper-left with conversion
  EXPECT_EQ(ulf, Mat3f(ul));
  const Mat4d embedded(ul);
  EXPECT_EQ(embedded,
            Mat4d::fromRows({0.1, 0.2, 0.3, 0}, {1, 2, 3, 0}, {1.0 / 3, 2.0 / 3, 1, 0}, {0, 0, 0, 1}));
}

TEST(MatTest, AffineHelpers) {
  const Mat4d m = Mat4d::fromRows({2, 0, 0, 1}, {0, 3, 0, 2}, {0, 0, 4, 3}, {0, 0, 0, 1});
  EXPECT_EQ(transformPoint(m, Vec3d(1, 1, 1)), Vec3d(3, 5, 7));
  EXPECT_EQ(transformDirection(m, Vec3d(1, 1, 1)), Vec3d(2, 3, 4));
}

template <int N> void checkLaneProductMatchesScalar(std::mt19937& rng) {
  using F = simd::Float<N>;
  std::uniform_real_distribution<float> d(-100.0f, 100.0f);
  for (int iter = 0; iter < 200; ++iter) {
    const Mat4f m = randomMat4<float>(rng, -3.0, 3.0);
    const Mat3f m3(m);
    Vec4<F> v;
    Vec3<F> v3;
    float in[4][N];
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < N; ++i) in[k][i] = d(rng);
    for (int i = 0; i < N; ++i) {
      v.x.set(i, in[0][i]);
      v.y.set(i, in[1][i]);
      v.z.set(i, in[2][i]);
      v.w.set(i, in[3][i]);
    }
    v3 = v.xyz();
    const Vec4<F> r = m * v;  // the shader form: Mat4f times lane vector
    const Vec3<F> r3 = m3 * v3;
    const Vec3<F> p = transformPoint(m, v3);
    for (int i = 0; i < N; ++i) {
      const Vec4f s = m * Vec4f(in[0][i], in[1][i], in[2][i], in[3][i]);
      const Vec3f s3 = m3 * Vec3f(in[0][i], in[1][i], in[2][i]);
      const Vec3f sp = transformPoint(m, Vec3f(in[0][i], in[1][i], in[2][i]));
      for (int k = 0; k < 4; ++k) ASSERT_EQ(bitsOf(r[k][i]), bitsOf(s[k])) << "N=" << N << " lane " << i;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(bitsOf(r3[k][i]), bitsOf(s3[k])) << "N=" << N << " lane " << i;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(bitsOf(p[k][i]), bitsOf(sp[k])) << "N=" << N << " lane " << i;
    }
  }
}

TEST(MatTest, ScalarMatrixTimesLaneVectorIsBitIdentical) {
  std::mt19937 rng(6);
  checkLaneProductMatchesScalar<1>(rng);
  checkLaneProductMatchesScalar<4>(rng);
  checkLaneProductMatchesScalar<8>(rng);
  checkLaneProductMatchesScalar<16>(rng);
}

TEST(MatTest, LaneMatrixInverseIsBitIdenticalPerLane) {
  // The generic code also runs on lane element types (per-lane matrices); each lane must match float.
  using F = simd::Float<8>;
  std::mt19937 rng(7);
  Mat4f scalar[8];
  Mat4<F> lanes;
  for (int i = 0; i < 8; ++i) {
    scalar[i] = randomMat4<float>(rng);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) lanes(r, c).set(i, scalar[i](r, c));
  }
  const Mat4<F> inv = inverse(lanes);
  const F det = determinant(lanes);
  for (int i = 0; i < 8; ++i) {
    const Mat4f s = inverse(scalar[i]);
    EXPECT_EQ(bitsOf(det[i]), bitsOf(determinant(scalar[i])));
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(bitsOf(inv(r, c)[i]), bitsOf(s(r, c))) << i;
  }
}

}  // namespace
}  // namespace tessera
