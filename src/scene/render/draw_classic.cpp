#include "scene/render/draw_programs.hpp"

namespace tessera::scene::render {

void drawClassic(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                 const GpuPrimitive& gpu, const FrameUniforms& frame, const DrawUniforms& draw,
                 bool discard) {
  const SceneVs vs{&frame, &draw};
  const VertexInputs inputs = gpu.inputs();
  if (discard) {
    const ClassicFs<true> fs{&frame, &draw};
    renderer.draw(fb, state, inputs, bindShaders(vs, fs), gpu.args());
  } else {
    const ClassicFs<false> fs{&frame, &draw};
    renderer.draw(fb, state, inputs, bindShaders(vs, fs), gpu.args());
  }
}

}  // namespace tessera::scene::render
