// The shading library in one include: lights, the classic reflection terms and fixed-function
// material model, shading-frequency helpers, the glTF 2.0 metallic-roughness BRDF, normal mapping,
// tone mapping and sRGB encoding, and fog. Header-only and lane-generic (F = float or simd::Float<N>);
// start with lights.hpp, then materials.hpp or pbr.hpp. tests/shading_render_test.cpp shows each in a
// shader.
#pragma once

#include <tessera/shading/fog.hpp>
#include <tessera/shading/frequency.hpp>
#include <tessera/shading/lights.hpp>
#include <tessera/shading/materials.hpp>
#include <tessera/shading/normal_mapping.hpp>
#include <tessera/shading/pbr.hpp>
#include <tessera/shading/reflection.hpp>
#include <tessera/shading/tonemap.hpp>
