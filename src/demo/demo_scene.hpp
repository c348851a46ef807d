// The built-in demo scene (`tessera render` with no scene file, docs/demo.png), built in code as a
// scene::Scene and drawn by the scene renderer (scene/render.hpp), the path `tessera render
// scene.gltf` takes.
//
// A camera (the scene's camera 0) looks low over a floor that recedes to the horizon: a 200 m plane
// whose base-colour texture, stone tiles built in code, repeats every 2 m with a full mip chain, sampled
// trilinearly with 16x anisotropy (RenderOptions::maxAnisotropy), so it stays smooth far away. On it
// stand opaque spheres, boxes and tori with glTF metallic-roughness materials, lit per pixel by a
// directional sun and a warm point light (KHR_lights_punctual lights on nodes) plus the renderer's
// hemisphere ambient; an emissive bulb marks the point light. A brick wall is light-mapped: its base
// colour texture (bricks on TEXCOORD_0) times a baked light map on TEXCOORD_1 (Material::lightMap*,
// factor 2: the fixed-function modulate 2x), which holds all its light. Three translucent objects are
// glTF BLEND materials, drawn after the opaque ones, back to front. Exponential range fog towards the
// background colour melts the far floor into the sky. The textures are built once, on first use.
// Everything is deterministic: the same target size gives the same bits every time.
#pragma once

#include <tessera/math/vec.hpp>
#include <tessera/pipeline/resources.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/scene/scene.hpp>

namespace tessera::demo {

// Which parts to build; tests leave some out to see what each one contributes.
struct DemoSceneParts {
  bool translucent = true;  // the blended objects
  bool mipmaps = true;   // the floor minified trilinearly from its mip chain; otherwise LINEAR from level 0
  bool lightMap = true;  // the wall's light map; otherwise the wall is lit by the lights like the rest
};

// The scene (valid: scene::validate passes) and the options it is meant to be rendered with: its
// camera 0, fog, background, ambient light and anisotropic filtering.
scene::Scene makeDemoScene(const DemoSceneParts& parts = {});
scene::RenderOptions demoRenderOptions();

// Renders makeDemoScene(parts) with demoRenderOptions() into `color` (RGBA8_UNorm) and `depth`, of
// the same size, any size the targets allow, with a Renderer of the default thread count
// (TESSERA_THREADS). Throws tessera::Error as SceneRenderer::render does (other formats, sizes that
// differ).
scene::SceneRenderStats renderDemoScene(ColorTarget& color, DepthStencilTarget& depth,
                                        const DemoSceneParts& parts = {});

// Pixels (image space: x right, y down from the top row) where known parts of the scene land at a
// width x height target, for tests to sample. Each is the projection of a point chosen in the scene,
// clear of edges by several pixels at 320x180 and above.
struct DemoProbes {
  Vec2i sky;              // open sky above everything
  Vec2i floor;            // the floor's lit top, in front of the objects
  Vec2i opaqueSphere;     // the red sphere, not behind anything translucent
  Vec2i occludedByNear;   // the red sphere where it hides the box behind it (drawn later)
  Vec2i glassOverOpaque;  // the glass sphere in front of the red sphere
  Vec2i glassOverFloor;   // the glass sphere in front of the floor only
  // Rectangles [min, max) of bare floor: far away (a few pixels high, near the horizon) and close by.
  Vec2i farFloorMin, farFloorMax;
  Vec2i nearFloorMin, nearFloorMax;
  Vec2i lightMapBright;  // the light-mapped wall in the bright spot of its light map
  Vec2i lightMapDark;    // the same wall in the light map's shadowed part
};
DemoProbes demoProbes(int width, int height);

}  // namespace tessera::demo
