// Fog: the three laws against their formulas in double, eye-z versus range distance, the interpolated
// fog table, and the blend. Tolerance 4e-6 relative for the exponentials (tessera::exp2 is <= 2 ulp; the
// product density * d * log2(e) adds a few more).
#include <cmath>

#include <gtest/gtest.h>

#include <tessera/shading/fog.hpp>

#include "error_test_util.hpp"
#include "shading/shading_test_util.hpp"

namespace tessera::shading {
namespace {

using test::expectClose;

Fog fogOf(FogMode mode, float start, float end, float density) {
  Fog f;
  f.mode = mode;
  f.start = start;
  f.end = end;
  f.density = density;
  return f;
}

TEST(Fog, LinearExpAndExp2MatchTheirFormulas) {
  const Fog linear = fogOf(FogMode::Linear, 2.0f, 50.0f, 0.0f);
  for (double d : {0.0, 2.0, 5.0, 26.0, 49.0, 50.0, 80.0}) {
    const double want = std::clamp((50.0 - d) / (50.0 - 2.0), 0.0, 1.0);
    expectClose(fogFactor(linear, float(d)), want, 1e-6, 1e-7, "linear d " + std::to_string(d));
  }
  for (double density : {0.01, 0.3, 2.0}) {
    const Fog exp = fogOf(FogMode::Exp, 0, 1, float(density)),
              exp2 = fogOf(FogMode::Exp2, 0, 1, float(density));
    for (double d : {0.0, 0.5, 1.0, 3.0, 10.0, 40.0}) {
      expectClose(fogFactor(exp, float(d)), std::exp(-density * d), 4e-6, 1e-30, "exp");
      expectClose(fogFactor(exp2, float(d)), std::exp(-(density * d) * (density * d)), 4e-6, 1e-30, "exp2");
    }
  }
  EXPECT_EQ(fogFactor(fogOf(FogMode::Exp, 0, 1, 0.5f), 0.0f), 1.0f);  // no distance, no fog
  EXPECT_EQ(fogFactor(fogOf(FogMode::Exp, 0, 1, 1.0f), 1e6f), 0.0f);  // far: fully fogged, not NaN
  EXPECT_EQ(fogFactor(linear, std::nanf("")), 0.0f);                  // NaN distance: full fog
  // end == start: a step at the start.
  EXPECT_EQ(fogFactor(fogOf(FogMode::Linear, 3.0f, 3.0f, 0.0f), 2.9f), 1.0f);
  EXPECT_EQ(fogFactor(fogOf(FogMode::Linear, 3.0f, 3.0f, 0.0f), 3.1f), 0.0f);
}

TEST(Fog, EyeZVersusRangeDistance) {
  const Vec3f eye{3.0f, 4.0f, -12.0f};
  EXPECT_EQ(fogDistance(eye, FogDistance::EyeZ), 12.0f);
  EXPECT_EQ(fogDistance(eye, FogDistance::Range), 13.0f);
  // Range-based fog does not change when the view turns (same distance, different z); eye-z fog does.
  Fog f = fogOf(FogMode::Linear, 0.0f, 20.0f, 0.0f);
  f.distance = FogDistance::Range;
  EXPECT_EQ(fogFactor(f, Vec3f(0.0f, 0.0f, -13.0f)), fogFactor(f, eye));
  f.distance = FogDistance::EyeZ;
  EXPECT_GT(fogFactor(f, eye), fogFactor(f, Vec3f(0.0f, 0.0f, -13.0f)));
  expectClose(fogFactor(f, eye), (20.0 - 12.0) / 20.0, 1e-6, 0.0, "eye z");
}

TEST(Fog, TableInterpolatesLinearlyBetweenEntries) {
  const Fog exp = fogOf(FogMode::Exp, 0, 1, 0.1f);
  const FogTable table = FogTable::fromFog(exp, 5, 0.0f, 40.0f);  // entries at d = 0, 10, 20, 30, 40
  for (int i = 0; i < 5; ++i)
    expectClose(table.entries[size_t(i)], std::exp(-0.1 * 10.0 * i), 4e-6, 0.0, "entry");
  // At an entry: the entry; between: the straight line between the two, not the exponential.
  EXPECT_EQ(fogFactor(table, 20.0f), table.entries[2]);
  const double e1 = table.entries[1], e2 = table.entries[2];
  expectClose(fogFactor(table, 12.5f), e1 + (e2 - e1) * 0.25, 1e-6, 0.0, "between");
  EXPECT_GT(fogFactor(table, 15.0f), fogFactor(exp, 15.0f));  // the chord lies above the convex curve
  // Clamped outside [start, end].
  EXPECT_EQ(fogFactor(table, -3.0f), table.entries[0]);
  EXPECT_EQ(fogFactor(table, 40.0f), table.entries[4]);
  EXPECT_EQ(fogFactor(table, 400.0f), table.entries[4]);
  // Lanes: each lane looks up its own entries.
  Float<4> d;
  for (int i = 0; i < 4; ++i) d.set(i, 5.0f + 11.0f * float(i));
  const Float<4> f4 = fogFactor(table, d);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f4[i], fogFactor(table, 5.0f + 11.0f * float(i)));
  // A table of a linear law is exact everywhere.
  const FogTable lin = FogTable::fromFog(fogOf(FogMode::Linear, 0.0f, 10.0f, 0.0f), 11, 0.0f, 10.0f);
  expectClose(fogFactor(lin, 3.7f), 0.63, 1e-6, 1e-7, "linear table");
  tessera::test::expectError([&] { FogTable::fromFog(exp, 1, 0.0f, 1.0f); }, ErrorCode::InvalidArgument,
                             "size 1");
  tessera::test::expectError([&] { FogTable::fromFog(exp, 4, 2.0f, 1.0f); }, ErrorCode::InvalidArgument,
                             "start");
}

TEST(Fog, ApplyFogMixesTowardsTheFogColour) {
  const Vec3f fogColour{0.5f, 0.6f, 0.7f};
  EXPECT_EQ(applyFog(Vec3f(0.1f, 0.2f, 0.3f), fogColour, 1.0f), Vec3f(0.1f, 0.2f, 0.3f));
  EXPECT_EQ(applyFog(Vec3f(0.1f, 0.2f, 0.3f), fogColour, 0.0f), fogColour);
  const Vec4f c = applyFog(Vec4f(0.0f, 1.0f, 0.0f, 0.25f), fogColour, 0.5f);
  EXPECT_FLOAT_EQ(c.x, 0.25f);
  EXPECT_FLOAT_EQ(c.y, 0.8f);
  EXPECT_EQ(c.w, 0.25f);  // alpha untouched
}

}  // namespace
}  // namespace tessera::shading
