#include <algorithm>
#include <numbers>

#include "scene/render/frame_setup.hpp"

namespace tessera::scene::render {
namespace {

// The default key light's intensity in the classic model; PBR gets pi times it (render.hpp).
constexpr float kKeyLightIntensity = 0.8f;

shading::Light toShading(const scene::Light& l, const Mat4f& world) {
  const Vec3f position = (world * Vec4f(0.0f, 0.0f, 0.0f, 1.0f)).xyz();
  Vec3f direction = (world * Vec4f(0.0f, 0.0f, -1.0f, 0.0f)).xyz();
  if (!(dot(direction, direction) > 0.0f)) direction = {0.0f, 0.0f, -1.0f};  // a zero-scaled node
  const float range = l.range.value_or(0.0f);
  switch (l.type) {
    case scene::LightType::Directional:
      return shading::Light::makeDirectional(direction, l.color, l.intensity);
    case scene::LightType::Point: return shading::Light::makePoint(position, l.color, l.intensity, range);
    case scene::LightType::Spot: {
      const float outer = std::clamp(l.outerConeAngle, 1e-4f, float(std::numbers::pi / 2.0));
      // KHR requires inner < outer; a file with inner == outer gets the narrowest ramp instead.
      const float inner = std::clamp(l.innerConeAngle, 0.0f, outer * 0.9999f);
      return shading::Light::makeSpot(position, direction, inner, outer, l.color, l.intensity, range);
    }
  }
  return shading::Light::makePoint(position, l.color, l.intensity, range);
}

}  // namespace

void setLights(FrameUniforms& frame, const Scene& scene, const std::vector<Mat4f>& world,
               const RenderOptions& options, const ViewSetup& view, bool pbr, SceneRenderStats& stats) {
  frame.punctual.clear();
  frame.classic.clear();
  // One slot stays free for the hemisphere light of the classic list.
  const int capacity = shading::kMaxLights - 1;
  if (options.sceneLights) {
    std::vector<int> stack(scene.roots.rbegin(), scene.roots.rend());
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      const Node& node = scene.nodes[size_t(n)];
      if (node.light >= 0) {
        if (frame.punctual.size() < capacity) {
          frame.punctual.add(toShading(scene.lights[size_t(node.light)], world[size_t(n)]));
        } else {
          ++stats.lightsIgnored;
        }
      }
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    }
  }
  if (frame.punctual.empty()) {
    // From above, behind the camera's right shoulder: the view matrix's rows are the camera's axes.
    const Vec3f right = view.view.row(0).xyz(), up = view.view.row(1).xyz();
    const Vec3f direction = view.forward - right * 0.45f - up * 0.65f;
    const float intensity =
        kKeyLightIntensity * options.lightIntensity * (pbr ? std::numbers::pi_v<float> : 1.0f);
    frame.punctual.add(shading::Light::makeDirectional(direction, {1.0f, 0.98f, 0.95f}, intensity));
  }
  frame.hemisphere =
      shading::Light::makeHemisphere({0.0f, 1.0f, 0.0f}, options.ambientSky, options.ambientGround);
  for (const shading::Light& l : frame.punctual) frame.classic.add(l);
  frame.classic.add(frame.hemisphere);
}

}  // namespace tessera::scene::render
