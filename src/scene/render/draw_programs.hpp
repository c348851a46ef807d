// One draw of an object with the shader pair of its shading program. Each program is instantiated
// twice (with and without discard: a shader that may discard moves the depth test after shading, so
// only MASK materials pay for it) in its own file, to spread the template instantiations over
// translation units.
#pragma once

#include <cstdint>

#include <tessera/pipeline/renderer.hpp>

#include "scene/render/gpu_primitive.hpp"
#include "scene/render/shaders.hpp"

namespace tessera::scene::render {

enum class Program : uint8_t {
  Pbr,      // SceneVs + PbrFs
  Classic,  // SceneVs + ClassicFs (Phong shading, flat, or unlit)
  Gouraud,  // GouraudVs + GouraudFs
};

void drawPbr(Renderer& renderer, const Framebuffer& fb, const PipelineState& state, const GpuPrimitive& gpu,
             const FrameUniforms& frame, const DrawUniforms& draw, bool discard);
void drawClassic(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                 const GpuPrimitive& gpu, const FrameUniforms& frame, const DrawUniforms& draw, bool discard);
void drawGouraud(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                 const GpuPrimitive& gpu, const FrameUniforms& frame, const DrawUniforms& draw, bool discard);

inline void drawObject(Program program, Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                       const GpuPrimitive& gpu, const FrameUniforms& frame, const DrawUniforms& draw,
                       bool discard) {
  switch (program) {
    case Program::Pbr: drawPbr(renderer, fb, state, gpu, frame, draw, discard); return;
    case Program::Classic: drawClassic(renderer, fb, state, gpu, frame, draw, discard); return;
    case Program::Gouraud: drawGouraud(renderer, fb, state, gpu, frame, draw, discard); return;
  }
}

}  // namespace tessera::scene::render
