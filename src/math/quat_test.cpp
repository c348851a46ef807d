// Tests for Quat: agreement with the rotation matrices of transform.hpp, the documented composition
// order, inverse, slerp (endpoints, midpoints, constant speed, shortest path), and fromMat3 round trips.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <tessera/math/quat.hpp>
#include <tessera/math/transform.hpp>

namespace tessera {
namespace {

constexpr double kPi = std::numbers::pi;

void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
// q and -q are the same rotation: compare up to sign.
template <class T> double quatDistance(const Quat<T>& a, const Quat<T>& b) {
  const auto d = [](const Quat<T>& p, const Quat<T>& q) {
    return std::max({std::fabs(double(p.x - q.x)), std::fabs(double(p.y - q.y)), std::fabs(double(p.z - q.z)),
                     std::fabs(double(p.w - q.w))});
  };
  return std::min(d(a, b), d(a, -b));
}
double maxAbsDiff(const Mat3d& a, const Mat3d& b) {
  double worst = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) worst = std::max(worst, std::fabs(a(r, c) - b(r, c)));
  return worst;
}
// The rotation angle between two unit quaternions, in [0, pi].
double angleBetween(const Quatd& a, const Quatd& b) {
  return 2 * std::acos(std::min(1.0, std::fabs(dot(a, b))));
}

Quatd randomUnitQuat(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1, 1);
  return fromAxisAngle(Vec3d(d(rng), d(rng), d(rng) + 1e-3), 3 * kPi * d(rng));
}

TEST(QuatTest, IdentityAndDefault) {
  const Quatd q;
  EXPECT_EQ(q, Quatd::identity());
  EXPECT_EQ(rotate(q, Vec3d(1, 2, 3)), Vec3d(1, 2, 3));
  EXPECT_EQ(toMat3(q), Mat3d::identity());
  EXPECT_EQ(toMat4(Quatf()), Mat4f::identity());
}

TEST(QuatTest, FromAxisAngleMatchesRotateMatrix) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec3d axis(d(rng), d(rng), d(rng) + 1e-3);
    const double angle = 3 * kPi * d(rng);
    const Quatd q = fromAxisAngle(axis, angle);
    EXPECT_NEAR(length(q), 1.0, 1e-15);
    EXPECT_LT(maxAbsDiff(toMat3(q), upperLeft(rotate(angle, axis))), 1e-14);
    EXPECT_EQ(Mat3d(toMat4(q)), toMat3(q));
    const Vec3d v(d(rng), d(rng), d(rng));
    expectNear(rotate(q, v), toMat3(q) * v, 1e-14);
  }
  // Right-hand rule: a quarter turn about +Z takes +X to +Y.
  expectNear(rotate(fromAxisAngle(Vec3d(0, 0, 2), kPi / 2), Vec3d(1, 0, 0)), Vec3d(0, 1, 0), 1e-15);
}

TEST(QuatTest, ProductAppliesRightOperandFirst) {
  std::mt19937 rng(21);
  for (int i = 0; i < 200; ++i) {
    const Quatd a = randomUnitQuat(rng), b = randomUnitQuat(rng);
    const Vec3d v(0.3, -2.0, 1.1);
    expectNear(rotate(a * b, v), rotate(a, rotate(b, v)), 1e-13);
    EXPECT_LT(maxAbsDiff(toMat3(a * b), toMat3(a) * toMat3(b)), 1e-14);
  }
  // Hamilton's rules: i j = k, j i = -k, i i = -1.
  const Quatd qi(1, 0, 0, 0), qj(0, 1, 0, 0), qk(0, 0, 1, 0);
  EXPECT_EQ(qi * qj, qk);
  EXPECT_EQ(qj * qi, -qk);
  EXPECT_EQ(qi * qi, Quatd(0, 0, 0, -1));
  EXPECT_EQ(qj * qk, qi);
}

TEST(QuatTest, ConjugateInverseNormalize) {
  std::mt19937 rng(22);
  for (int i = 0; i < 100; ++i) {
    const Quatd u = randomUnitQuat(rng);
    const Quatd q = u * 2.5;  // non-unit
    EXPECT_LT(quatDistance(q * inverse(q), Quatd::identity()), 1e-15);
    EXPECT_LT(quatDistance(inverse(q) * q, Quatd::identity()), 1e-15);
    EXPECT_LT(quatDistance(conjugate(u), inverse(u)), 1e-15);
    EXPECT_NEAR(length(normalize(q)), 1.0, 1e-15);
    const Vec3d v(1, -1, 0.5);
    expectNear(rotate(conjugate(u), rotate(u, v)), v, 1e-14);
  }
  EXPECT_EQ(conjugate(Quatd(1, 2, 3, 4)), Quatd(-1, -2, -3, 4));
}

TEST(QuatTest, SlerpEndpointsAndMidpoint) {
  const Vec3d axis = normalize(Vec3d(1, 2, -1));
  for (double angle : {0.1, 0.5, 1.0, 2.0, 3.0}) {
    const Quatd a = Quatd::identity(), b = fromAxisAngle(axis, angle);
    EXPECT_LT(quatDistance(slerp(a, b, 0.0), a), 1e-15);
    EXPECT_LT(quatDistance(slerp(a, b, 1.0), b), 1e-15);
    EXPECT_LT(quatDistance(slerp(a, b, 0.5), fromAxisAngle(axis, angle / 2)), 1e-15) << angle;
    EXPECT_LT(quatDistance(slerp(a, b, 0.25), fromAxisAngle(axis, angle / 4)), 1e-15) << angle;
  }
  // Between two arbitrary rotations: the midpoint is equally far from both, half the total angle.
  std::mt19937 rng(23);
  for (int i = 0; i < 100; ++i) {
    const Quatd a = randomUnitQuat(rng), b = randomUnitQuat(rng);
    const Quatd m = slerp(a, b, 0.5);
    EXPECT_NEAR(angleBetween(a, m), angleBetween(m, b), 1e-7);
    EXPECT_NEAR(angleBetween(a, m) * 2, angleBetween(a, b), 1e-7);
    EXPECT_NEAR(length(m), 1.0, 1e-14);
  }
}

TEST(QuatTest, SlerpHasConstantAngularSpeed) {
  std::mt19937 rng(24);
  for (int i = 0; i < 50; ++i) {
    const Quatd a = randomUnitQuat(rng), b = randomUnitQuat(rng);
    const double total = angleBetween(a, b);
    if (total < 0.05) continue;
    for (double t : {0.1, 0.3, 0.7, 0.9}) EXPECT_NEAR(angleBetween(a, slerp(a, b, t)), t * total, 1e-7);
  }
}

TEST(QuatTest, SlerpTakesTheShortestPath) {
  const Vec3d axis(0, 1, 0);
  const Quatd a = fromAxisAngle(axis, 0.0), b = fromAxisAngle(axis, 0.5);
  // -b is the same rotation with a . (-b) < 0; slerp must still take the 0.5 rad path, not 2 pi - 0.5.
  const Quatd viaNeg = slerp(a, -b, 0.5);
  EXPECT_LT(quatDistance(viaNeg, fromAxisAngle(axis, 0.25)), 1e-15);
  // Rotations of 350 degrees and 10 degrees are 20 degrees apart.
  const Quatd c = fromAxisAngle(axis, 350 * kPi / 180), d = fromAxisAngle(axis, 10 * kPi / 180);
  EXPECT_LT(quatDistance(slerp(c, d, 0.5), Quatd::identity()), 1e-15);
}

TEST(QuatTest, SlerpOfNearlyEqualQuaternionsFallsBackToNlerp) {
  const Vec3d axis = normalize(Vec3d(1, 1, 0));
  const Quatd a = fromAxisAngle(axis, 1.0), b = fromAxisAngle(axis, 1.0 + 1e-4);
  for (double t : {0.0, 0.5, 1.0}) {
    const Quatd s = slerp(a, b, t);
    EXPECT_LT(quatDistance(s, fromAxisAngle(axis, 1.0 + t * 1e-4)), 1e-12) << t;
    EXPECT_NEAR(length(s), 1.0, 1e-15);
  }
  EXPECT_LT(quatDistance(slerp(a, a, 0.3), a), 1e-15);
  EXPECT_LT(quatDistance(nlerp(a, b, 0.5), slerp(a, b, 0.5)), 1e-12);
}

TEST(QuatTest, SlerpFloat) {
  const Quatf a = fromAxisAngle(Vec3f(0, 0, 1), 0.0f), b = fromAxisAngle(Vec3f(0, 0, 1), 2.0f);
  const Quatf m = slerp(a, b, 0.5f);
  const Quatf expected = fromAxisAngle(Vec3f(0, 0, 1), 1.0f);
  EXPECT_LT(quatDistance(m, expected), 1e-6);
}

TEST(QuatTest, FromMat3RoundTrips) {
  std::mt19937 rng(25);
  for (int i = 0; i < 500; ++i) {
    const Quatd q = randomUnitQuat(rng);
    const Quatd r = fromMat3(toMat3(q));
    EXPECT_LT(quatDistance(q, r), 1e-14) << i;
  }
  // Each branch of Shepperd's method: half turns about each axis (trace = -1) and the identity.
  for (const Vec3d axis : {Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, 0, 1), normalize(Vec3d(1, 1, 1))}) {
    const Quatd q = fromAxisAngle(axis, kPi);
    EXPECT_LT(quatDistance(fromMat3(toMat3(q)), q), 1e-15);
    EXPECT_LT(maxAbsDiff(toMat3(fromMat3(upperLeft(rotate(kPi, axis)))), upperLeft(rotate(kPi, axis))),
              1e-15);
  }
  EXPECT_LT(quatDistance(fromMat3(Mat3d::identity()), Quatd::identity()), 1e-15);
  // Float.
  const Quatf qf = fromAxisAngle(Vec3f(1, -2, 0.5f), 2.5f);
  EXPECT_LT(quatDistance(fromMat3(toMat3(qf)), qf), 1e-6);
}

TEST(QuatTest, ElementConversion) {
  const Quatd q(0.1, 0.2, 0.3, 0.9);
  const Quatf f(q);
  EXPECT_EQ(f.x, 0.1f);
  EXPECT_EQ(f.w, 0.9f);
}

}  // namespace
}  // namespace tessera
