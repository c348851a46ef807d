#include "demo/meshes.hpp"

#include <cstddef>
#include <numbers>
#include <string>

#include <tessera/core/error.hpp>
#include <tessera/math/functions.hpp>

namespace tessera::demo {
namespace {

void requireAtLeast(int value, int minimum, const char* what) {
  if (value < minimum) {
    throw Error(ErrorCode::InvalidArgument, std::string(what) + " is " + std::to_string(value) +
                                                ", must be at least " + std::to_string(minimum));
  }
}

// Indices of a (rows + 1) x (cols + 1) vertex grid stored row by row, two triangles
// per cell. Counter-clockwise from outside when cross(d/drow, d/dcol) points
// outwards, which every generator here arranges. `skip` drops degenerate triangles
// (sphere poles): it receives the cell and which of its two triangles.
template <class Skip>
void appendGridIndices(std::vector<uint32_t>& indices, uint32_t base, int rows, int cols, Skip skip) {
  const uint32_t stride = uint32_t(cols) + 1;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const uint32_t v00 = base + uint32_t(i) * stride + uint32_t(j);
      const uint32_t v01 = v00 + 1;
      const uint32_t v10 = v00 + stride;
      const uint32_t v11 = v10 + 1;
      if (!skip(i, j, 0)) indices.insert(indices.end(), {v00, v10, v11});
      if (!skip(i, j, 1)) indices.insert(indices.end(), {v00, v11, v01});
    }
  }
}

Vec3f vec3(double x, double y, double z) { return {float(x), float(y), float(z)}; }

}  // namespace

Mesh makeUvSphere(float radius, int segments, int rings) {
  requireAtLeast(segments, 3, "sphere segments");
  requireAtLeast(rings, 2, "sphere rings");
  Mesh mesh;
  mesh.vertices.reserve(size_t(rings + 1) * size_t(segments + 1));
  // Rows go from the top pole down (phi), columns around y (theta). With
  // P = (sin phi cos theta, cos phi, -sin phi sin theta), cross(dP/dphi, dP/dtheta)
  // points outwards, as appendGridIndices needs.
  for (int i = 0; i <= rings; ++i) {
    const double phi = std::numbers::pi * double(i) / double(rings);
    for (int j = 0; j <= segments; ++j) {
      const double theta = 2.0 * std::numbers::pi * double(j) / double(segments);
      const Vec3f n = vec3(tessera::sin(phi) * tessera::cos(theta), tessera::cos(phi),
                           -tessera::sin(phi) * tessera::sin(theta));
      mesh.vertices.push_back({n * radius, n, {float(j) / float(segments), float(i) / float(rings)}});
    }
  }
  appendGridIndices(mesh.indices, 0, rings, segments, [rings](int i, int, int which) {
    return (i == 0 && which == 1) || (i == rings - 1 && which == 0);
  });
  return mesh;
}

Mesh makeBox(Vec3f h) {
  Mesh mesh;
  // Each face: outward normal n and an in-face axis u; v = n x u, so that
  // cross(u, v) = n and the corners -u-v, +u-v, +u+v, -u+v run counter-clockwise.
  struct Face {
    Vec3f n, u;
  };
  const Face faces[6] = {
      {{1, 0, 0}, {0, 0, -1}}, {{-1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {1, 0, 0}},
      {{0, -1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 0}},  {{0, 0, -1}, {-1, 0, 0}},
  };
  const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const Face& f : faces) {
    const Vec3f v = cross(f.n, f.u);
    const uint32_t base = uint32_t(mesh.vertices.size());
    for (const auto& c : corners) {
      const Vec3f p = (f.n + f.u * c[0] + v * c[1]) * h;
      mesh.vertices.push_back({p, f.n, {0.5f * (c[0] + 1.0f), 0.5f * (c[1] + 1.0f)}});
    }
    mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return mesh;
}

Mesh makePlane(float sizeX, float sizeZ, int divisionsX, int divisionsZ) {
  requireAtLeast(divisionsX, 1, "plane divisionsX");
  requireAtLeast(divisionsZ, 1, "plane divisionsZ");
  Mesh mesh;
  mesh.vertices.reserve(size_t(divisionsZ + 1) * size_t(divisionsX + 1));
  // Rows along +z, columns along +x: cross(+z, +x) = +y, the normal.
  for (int i = 0; i <= divisionsZ; ++i) {
    const float v = float(i) / float(divisionsZ);
    for (int j = 0; j <= divisionsX; ++j) {
      const float u = float(j) / float(divisionsX);
      mesh.vertices.push_back({{(u - 0.5f) * sizeX, 0.0f, (v - 0.5f) * sizeZ}, {0, 1, 0}, {u, v}});
    }
  }
  appendGridIndices(mesh.indices, 0, divisionsZ, divisionsX, [](int, int, int) { return false; });
  return mesh;
}

Mesh makeTorus(float majorRadius, float minorRadius, int majorSegments, int minorSegments) {
  requireAtLeast(majorSegments, 3, "torus majorSegments");
  requireAtLeast(minorSegments, 3, "torus minorSegments");
  Mesh mesh;
  mesh.vertices.reserve(size_t(majorSegments + 1) * size_t(minorSegments + 1));
  // Rows around y (theta), columns around the tube (phi). With
  // P = ((R + r cos phi) cos theta, r sin phi, -(R + r cos phi) sin theta),
  // cross(dP/dtheta, dP/dphi) points away from the tube centre.
  for (int i = 0; i <= majorSegments; ++i) {
    const double theta = 2.0 * std::numbers::pi * double(i) / double(majorSegments);
    for (int j = 0; j <= minorSegments; ++j) {
      const double phi = 2.0 * std::numbers::pi * double(j) / double(minorSegments);
      const double ring = double(majorRadius) + double(minorRadius) * tessera::cos(phi);
      const Vec3f p = vec3(ring * tessera::cos(theta), double(minorRadius) * tessera::sin(phi),
                           -ring * tessera::sin(theta));
      const Vec3f n = vec3(tessera::cos(phi) * tessera::cos(theta), tessera::sin(phi),
                           -tessera::cos(phi) * tessera::sin(theta));
      mesh.vertices.push_back({p, n, {float(i) / float(majorSegments), float(j) / float(minorSegments)}});
    }
  }
  appendGridIndices(mesh.indices, 0, majorSegments, minorSegments, [](int, int, int) { return false; });
  return mesh;
}

GpuMesh::GpuMesh(const Mesh& mesh)
    : vertexBuffer(Buffer::from(mesh.vertices)),
      indexBuffer(Buffer::from(mesh.indices)),
      indexCount(uint32_t(mesh.indices.size())) {}

VertexInputs GpuMesh::inputs() const {
  VertexInputs in;
  in.bindings = {VertexBinding{sizeof(MeshVertex), VertexRate::PerVertex, 1}};
  in.buffers = {&vertexBuffer};
  in.attributes = {
      {kPositionLocation, 0, VertexFormat::Float3, uint32_t(offsetof(MeshVertex, position))},
      {kNormalLocation, 0, VertexFormat::Float3, uint32_t(offsetof(MeshVertex, normal))},
      {kUvLocation, 0, VertexFormat::Float2, uint32_t(offsetof(MeshVertex, uv))},
  };
  in.indexBuffer = &indexBuffer;
  in.indexType = IndexType::UInt32;
  return in;
}

}  // namespace tessera::demo
