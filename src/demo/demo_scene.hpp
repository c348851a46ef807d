// The built-in demo scene (`tessera render` with no scene file, docs/demo.png).
//
// A low camera looks over a large tiled slab that reaches past the camera, so
// the near plane cuts through it: the band at the bottom of the image is the
// slab's inside (its back faces, drawn as a hatched cross-section), which only
// shows where clipping opened the slab. The slab's top is a mip-mapped 2D
// texture of stone tiles built in code, sampled trilinearly with 16x anisotropy
// (the LOD from the fragment quad's derivatives), so it stays smooth out to the
// horizon. On the slab stand opaque spheres, boxes and a torus, lit per pixel
// (Blinn-Phong, a directional sun and a warm point light, hemisphere ambient,
// soft sphere shadows and contact occlusion), and a brick wall whose diffuse
// light is a baked light map (a soft warm spot, a shadow gradient) combined
// with its brick texture by combine::modulate2x. Three translucent objects are
// drawn after them, back to front, blended with depth test on and depth writes
// off. The sky is a gradient drawn as a full-screen triangle. The textures are
// built once, on first use. Everything is deterministic: the same target size
// gives the same bits every time.
#pragma once

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/pipeline/stats.hpp>

namespace tessera::demo {

// Which parts to draw; tests leave some out to see what each one contributes.
struct DemoSceneParts {
  bool sky = true;          // the gradient; otherwise the targets keep a flat clear colour
  bool opaque = true;       // the slab and the opaque objects
  bool translucent = true;  // the blended objects
  bool mipmaps = true;      // trilinear + anisotropic texture filtering; otherwise bilinear from level 0 only
};

// Clears `color` and `depth` (same size, any size the targets allow) and renders
// the demo scene into them, the camera's aspect ratio following the target.
// `color` should be RGBA8_UNorm or RGBA32_Float (the shaders write display values
// in [0, 1], alpha 1 wherever something opaque or the sky is). When `stats` is
// given it receives the frame's pipeline counts. Throws tessera::Error when the
// targets' sizes differ.
void renderDemoScene(ColorTarget& color, DepthStencilTarget& depth, PipelineStats* stats = nullptr);
void renderDemoScene(ColorTarget& color, DepthStencilTarget& depth, const DemoSceneParts& parts,
                     PipelineStats* stats = nullptr);

// Pixels (image space: x right, y down from the top row) where known parts of the
// scene land at a width x height target, for tests to sample. Each is the
// projection of a point chosen in the scene, clear of edges by several pixels at
// 320x180 and above.
struct DemoProbes {
  Vec2i sky;              // open sky above everything
  Vec2i floor;            // the slab's lit top, in front of the objects
  Vec2i nearCut;          // the cross-section band below the near-plane cut
  Vec2i opaqueSphere;     // the red sphere, not behind anything translucent
  Vec2i occludedByNear;   // the red sphere where it hides the box behind it (drawn later)
  Vec2i glassOverOpaque;  // the glass sphere in front of the red sphere
  Vec2i glassOverFloor;   // the glass sphere in front of the slab only
  // Rectangles [min, max) of bare floor: far away (a few pixels high, near the horizon) and close by.
  Vec2i farFloorMin, farFloorMax;
  Vec2i nearFloorMin, nearFloorMax;
  Vec2i lightMapBright;  // the light-mapped wall in the bright spot of its light map
  Vec2i lightMapDark;    // the same wall in the light map's shadowed part
};
DemoProbes demoProbes(int width, int height);

}  // namespace tessera::demo
