// The whole public API of tessera.
#pragma once

#include <tessera/core/error.hpp>
#include <tessera/core/limits.hpp>
#include <tessera/image/diff.hpp>
#include <tessera/image/image.hpp>
#include <tessera/image/png.hpp>
#include <tessera/math/functions.hpp>
#include <tessera/math/mat.hpp>
#include <tessera/math/quat.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/math/vec.hpp>
#include <tessera/pipeline/formats.hpp>
#include <tessera/pipeline/multisample.hpp>
#include <tessera/pipeline/renderer.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/shader.hpp>
#include <tessera/pipeline/state.hpp>
#include <tessera/pipeline/stats.hpp>
#include <tessera/shading/shading.hpp>
#include <tessera/simd/lanes.hpp>
