#include "scene/render/draw_programs.hpp"

namespace tessera::scene::render {

void drawGouraud(Renderer& renderer, const Framebuffer& fb, const PipelineState& state,
                 const GpuPrimitive& gpu, const FrameUniforms& frame, const DrawUniforms& draw,
                 bool discard) {
  const GouraudVs vs{&frame, &draw};
  const VertexInputs inputs = gpu.inputs();
  if (discard) {
    const GouraudFs<true> fs{&frame, &draw};
    renderer.draw(fb, state, inputs, bindShaders(vs, fs), gpu.args());
  } else {
    const GouraudFs<false> fs{&frame, &draw};
    renderer.draw(fb, state, inputs, bindShaders(vs, fs), gpu.args());
  }
}

}  // namespace tessera::scene::render
