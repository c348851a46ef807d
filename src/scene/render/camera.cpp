// The frame's camera: the file's, a look-at one, or one framing the scene's bounds.
#include <algorithm>
#include <cmath>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/math/transform.hpp>
#include <tessera/scene/render.hpp>

namespace tessera::scene {
namespace {

// The bounding sphere of the active scene: centre and radius (a unit sphere at the origin when the
// scene draws nothing, a small one around a single point).
struct Sphere {
  Vec3d centre{0.0, 0.0, 0.0};
  double radius = 1.0;
};

Sphere boundingSphere(const Scene& scene) {
  const Aabb box = sceneBounds(scene);
  Sphere s;
  if (box.empty()) return s;
  s.centre = Vec3d(box.center());
  s.radius = 0.5 * length(Vec3d(box.size()));
  if (!(s.radius > 1e-6)) s.radius = std::max(1e-3, 1e-3 * length(s.centre));
  return s;
}

// Near and far planes around a sphere seen from distance d of its centre: the whole sphere fits, and
// near is at most 1/1000 of far so 32-bit float depth keeps its resolution.
void clipPlanes(const Sphere& s, double d, double& znear, double& zfar) {
  zfar = d + s.radius * 1.05;
  znear = std::max(d - s.radius * 1.05, zfar * 1e-3);
}

ViewSetup makeView(const Mat4d& view, const Mat4d& projection, bool orthographic) {
  ViewSetup v;
  v.view = Mat4f(view);
  v.projection = Mat4f(projection);
  const Mat4d inv = inverse(view);
  v.eye = Vec3f(Vec3d(inv.col[3].x, inv.col[3].y, inv.col[3].z));
  v.forward = Vec3f(normalize(-Vec3d(inv.col[2].x, inv.col[2].y, inv.col[2].z)));
  v.orthographic = orthographic;
  return v;
}

ViewSetup fileCamera(const Scene& scene, int index, float aspect) {
  if (index < 0 || size_t(index) >= scene.cameras.size()) {
    throw Error(ErrorCode::InvalidArgument, "camera " + std::to_string(index) + ": the scene has " +
                                                std::to_string(scene.cameras.size()) + " camera(s)");
  }
  // The first node reachable from the roots that instances the camera, depth first.
  const std::vector<Mat4f> world = worldMatrices(scene);
  std::vector<int> stack(scene.roots.rbegin(), scene.roots.rend());
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    const Node& node = scene.nodes[size_t(n)];
    if (node.camera == index) {
      Camera cam = scene.cameras[size_t(index)];
      cam.aspectRatio.reset();  // the image's aspect: never stretch
      if (cam.type == CameraType::Orthographic) cam.xmag = cam.ymag * aspect;
      const Mat4d view = inverse(Mat4d(world[size_t(n)]));
      return makeView(view, Mat4d(cam.projection(aspect)), cam.type == CameraType::Orthographic);
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
  }
  throw Error(ErrorCode::InvalidArgument,
              "camera " + std::to_string(index) + ": no node of the active scene uses it");
}

ViewSetup lookAtCamera(const Scene& scene, const LookAtCamera& c, float aspect) {
  const Vec3d eye(c.eye), target(c.target), up(c.up);
  const Mat4d view = lookAt(eye, target, up);
  const Sphere s = boundingSphere(scene);
  double znear = c.znear, zfar = c.zfar;
  if (!(znear > 0.0) || !(zfar > znear)) {
    // Along the view direction: the sphere's extent in depth.
    const double d = dot(s.centre - eye, normalize(target - eye));
    double n = 0.0, f = 0.0;
    clipPlanes(s, std::max(d, s.radius * 1.1), n, f);
    if (!(znear > 0.0)) znear = c.orthographic ? 0.0 : std::max(n, (d + s.radius) * 1e-3);
    if (!(zfar > znear)) zfar = std::max(f, znear * 2.0 + 1e-3);
  }
  const double a = double(aspect);
  const Mat4d proj = c.orthographic
                         ? ortho(-c.orthoHalfHeight * a, c.orthoHalfHeight * a, -double(c.orthoHalfHeight),
                                 double(c.orthoHalfHeight), znear, zfar)
                         : perspective(double(c.yfov), a, znear, zfar);
  return makeView(view, proj, c.orthographic);
}

ViewSetup autoCamera(const Scene& scene, const RenderOptions& options, float aspect) {
  const Sphere s = boundingSphere(scene);
  const double halfFov = 0.5 * double(options.autoFov);
  // The narrower of the two half angles decides the distance that fits the sphere.
  const double tanHalfY = tessera::sin(halfFov) / tessera::cos(halfFov);
  const double tanHalf = std::min(tanHalfY, tanHalfY * double(aspect));
  const double sinHalf = tanHalf / std::sqrt(1.0 + tanHalf * tanHalf);
  const double d = s.radius / sinHalf;
  const Vec3d dir = normalize(Vec3d{0.3, 0.35, 1.0});
  const Vec3d eye = s.centre + dir * d;
  const Mat4d view = lookAt(eye, s.centre, Vec3d{0.0, 1.0, 0.0});
  double znear = 0.0, zfar = 0.0;
  clipPlanes(s, d, znear, zfar);
  if (options.orthographic) {
    const double h = s.radius * std::max(1.0, 1.0 / double(aspect));
    return makeView(view, ortho(-h * aspect, h * aspect, -h, h, znear, zfar), true);
  }
  return makeView(view, perspective(2.0 * halfFov, double(aspect), znear, zfar), false);
}

}  // namespace

ViewSetup resolveCamera(const Scene& scene, const RenderOptions& options, float aspect) {
  if (options.camera >= 0 || (options.camera < -1)) return fileCamera(scene, options.camera, aspect);
  if (options.lookAt) return lookAtCamera(scene, *options.lookAt, aspect);
  return autoCamera(scene, options, aspect);
}

}  // namespace tessera::scene
