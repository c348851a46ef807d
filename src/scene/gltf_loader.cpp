// glTF 2.0 (.gltf, .glb) into a Scene: tinygltf parses the JSON and fetches the buffers; everything it
// does not check (ranges, indices, enums, array lengths, number ranges) is checked here while the
// model is converted. See load.hpp for what is supported and docs/adr/0007 for why tinygltf.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include <tessera/core/error.hpp>
#include <tessera/image/jpeg.hpp>
#include <tessera/scene/load.hpp>

#include "scene/gltf_accessors.hpp"
#include "scene/gltf_precheck.hpp"
#include "scene/load_util.hpp"

namespace tessera::scene {
namespace {

using detail::fail;

std::string at(const std::string& array, size_t i) { return array + "[" + std::to_string(i) + "]"; }

// Encoded image bytes that tinygltf found in data URIs, kept by image index for decoding later (with
// tessera's decoders and the file's name in errors). Images in buffer views are read by the converter
// after the view is range-checked, so the callback ignores the bytes tinygltf offers for them.
struct ImageStash {
  std::map<int, std::vector<uint8_t>> encoded;
};

bool stashImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                const unsigned char* bytes, int size, void* user) {
  if (image->bufferView >= 0) return true;
  auto* stash = static_cast<ImageStash*>(user);
  stash->encoded[index].assign(bytes, bytes + std::max(size, 0));
  return true;
}

// tinygltf's ReadWholeFile with the loader's size limit (and no whole-file read of a device).
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    *out = detail::readFileBytes(path, kMaxSceneFileBytes);
    return true;
  } catch (const Error& e) {
    if (err) *err = e.what();
    return false;
  }
}

// tinygltf's messages, one line, without the multi-kilobyte data URIs some of them quote.
std::string tidy(std::string message) {
  for (size_t p = message.find("data:"); p != std::string::npos; p = message.find("data:", p + 1)) {
    const size_t end = message.find_first_of(" \n\"'", p);
    const size_t len = (end == std::string::npos ? message.size() : end) - p;
    if (len > 48) message.replace(p + 40, len - 40, "...");
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  for (char& c : message)
    if (c == '\n') c = ';';
  return message;
}

// URIs are percent-encoded (RFC 3986): "%20" is a space in the file name.
std::string percentDecode(const std::string& uri) {
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += char(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// Consecutive groups of floats as vectors (Vec2f / Vec3f / Vec4f).
template <class V, int N> std::vector<V> group(const std::vector<float>& f) {
  std::vector<V> out(f.size() / N);
  for (size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < N; ++c) out[i][c] = f[i * N + size_t(c)];
  return out;
}

// A double from the file as a float, refusing values a float cannot hold (converting them is UB).
float toFloat(const std::string& file, double v, const std::string& field) {
  if (!std::isfinite(v) || std::fabs(v) > double(FLT_MAX)) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    fail(ErrorCode::Format, file, field + " " + text + " is not a finite float");
  }
  return float(v);
}

class Converter {
 public:
  Converter(const std::string& file, const tinygltf::Model& model, ImageStash& stash)
      : file_(file), dir_(detail::directoryOf(file)), model_(model), stash_(stash), accessors_(file, model) {}

  Scene convert() {
    scene_.sourcePath = file_;
    checkExtensions();
    images();
    textures();
    materials();
    meshes();
    cameras();
    lights();
    nodes();
    scenes();
    warnIgnored();
    validate(scene_);  // the invariants of scene.hpp, as a last line of defence
    return std::move(scene_);
  }

 private:
  [[noreturn]] void bad(const std::string& message) const { fail(ErrorCode::Format, file_, message); }

  float number(double v, const std::string& field) const { return toFloat(file_, v, field); }

  std::vector<float> numbers(const std::vector<double>& v, size_t expected, const std::string& field) const {
    if (v.size() != expected)
      bad(field + " has " + std::to_string(v.size()) + " values, expected " + std::to_string(expected));
    std::vector<float> out;
    for (size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], at(field, i)));
    return out;
  }

  void checkIndex(int index, size_t count, const std::string& field, const char* what) const {
    if (index < 0 || size_t(index) >= count)
      bad(field + " " + std::to_string(index) + " is out of range (" + std::to_string(count) + " " + what +
          ")");
  }

  void checkExtensions() {
    static const std::set<std::string> kSupported = {"KHR_texture_transform", "KHR_lights_punctual",
                                                     "KHR_materials_emissive_strength",
                                                     "KHR_mesh_quantization"};
    for (const std::string& e : model_.extensionsRequired)
      if (!kSupported.count(e))
        throw Error(ErrorCode::Unsupported, file_ + ": extensionsRequired '" + e + "' is not supported");
  }

  void images() {
    detail::ImageCache cache;
    for (size_t i = 0; i < model_.images.size(); ++i) {
      const tinygltf::Image& src = model_.images[i];
      const std::string field = at("images", i);
      SceneImage image;
      image.name = src.name;
      if (src.bufferView >= 0) {
        const std::span<const uint8_t> bytes = accessors_.viewBytes(src.bufferView, field + ".bufferView");
        image.pixels = decodeImage(bytes.data(), bytes.size(), file_ + " " + field);
      } else if (auto it = stash_.encoded.find(int(i)); it != stash_.encoded.end()) {
        image.pixels = decodeImage(it->second.data(), it->second.size(), file_ + " " + field);
      } else if (!src.uri.empty()) {
        // External file: tinygltf (built with TINYGLTF_NO_EXTERNAL_IMAGE) left the URI to us.
        image.uri = detail::resolveRelativePath(dir_, percentDecode(src.uri));
        const std::vector<uint8_t> bytes =
            detail::readFileBytes(image.uri, kMaxSceneFileBytes, file_ + ": " + field + ".uri");
        image.pixels = decodeImage(bytes.data(), bytes.size(), image.uri);
      } else {
        bad(field + " has neither a uri nor a bufferView");
      }
      scene_.images.push_back(std::move(image));
    }
  }

  Filter filter(int gl, const std::string& field) const {
    if (gl == TINYGLTF_TEXTURE_FILTER_NEAREST) return Filter::Nearest;
    if (gl == TINYGLTF_TEXTURE_FILTER_LINEAR || gl == -1) return Filter::Linear;
    bad(field + " " + std::to_string(gl) + " is not NEAREST or LINEAR");
  }

  AddressMode wrap(int gl, const std::string& field) const {
    switch (gl) {
      case TINYGLTF_TEXTURE_WRAP_REPEAT: return AddressMode::Repeat;
      case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return AddressMode::ClampToEdge;
      case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return AddressMode::MirroredRepeat;
      default: bad(field + " " + std::to_string(gl) + " is not REPEAT, CLAMP_TO_EDGE or MIRRORED_REPEAT");
    }
  }

  SceneSampler sampler(size_t i) const {
    const tinygltf::Sampler& s = model_.samplers[i];
    const std::string field = at("samplers", i);
    SceneSampler out;
    out.magFilter = filter(s.magFilter, field + ".magFilter");
    switch (s.minFilter) {
      case -1: break;  // undefined: LINEAR_MIPMAP_LINEAR (scene.hpp)
      case TINYGLTF_TEXTURE_FILTER_NEAREST: out = {out.magFilter, Filter::Nearest, MipFilter::None}; break;
      case TINYGLTF_TEXTURE_FILTER_LINEAR: out = {out.magFilter, Filter::Linear, MipFilter::None}; break;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
        out = {out.magFilter, Filter::Nearest, MipFilter::Nearest};
        break;
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
        out = {out.magFilter, Filter::Linear, MipFilter::Nearest};
        break;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
        out = {out.magFilter, Filter::Nearest, MipFilter::Linear};
        break;
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
        out = {out.magFilter, Filter::Linear, MipFilter::Linear};
        break;
      default:
        bad(field + ".minFilter " + std::to_string(s.minFilter) + " is not a glTF minification filter");
    }
    out.wrapS = wrap(s.wrapS, field + ".wrapS");
    out.wrapT = wrap(s.wrapT, field + ".wrapT");
    return out;
  }

  void textures() {
    for (size_t i = 0; i < model_.textures.size(); ++i) {
      const tinygltf::Texture& t = model_.textures[i];
      const std::string field = at("textures", i);
      SceneTexture texture;
      texture.name = t.name;
      if (t.source == -1)
        throw Error(ErrorCode::Unsupported,
                    file_ + ": " + field + " has no source image (only extension images)");
      checkIndex(t.source, scene_.images.size(), field + ".source", "images");
      texture.image = t.source;
      if (t.sampler != -1) {
        checkIndex(t.sampler, model_.samplers.size(), field + ".sampler", "samplers");
        texture.sampler = sampler(size_t(t.sampler));
      }
      scene_.textures.push_back(texture);
    }
  }

  // KHR_texture_transform on a textureInfo; a texCoord override replaces ref.texCoord.
  void textureTransform(const tinygltf::ExtensionMap& extensions, TextureRef& ref,
                        const std::string& field) const {
    const auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) return;
    const tinygltf::Value& v = it->second;
    const std::string ext = field + ".extensions.KHR_texture_transform";
    if (!v.IsObject()) bad(ext + " is not an object");
    TextureTransform t;
    auto vec2 = [&](const char* key, Vec2f& out) {
      if (!v.Has(key)) return;
      const tinygltf::Value& a = v.Get(key);
      if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
        bad(ext + "." + key + " is not an array of 2 numbers");
      out = {number(a.Get(0).GetNumberAsDouble(), ext + "." + key + "[0]"),
             number(a.Get(1).GetNumberAsDouble(), ext + "." + key + "[1]")};
    };
    vec2("offset", t.offset);
    vec2("scale", t.scale);
    if (v.Has("rotation")) {
      if (!v.Get("rotation").IsNumber()) bad(ext + ".rotation is not a number");
      t.rotation = number(v.Get("rotation").GetNumberAsDouble(), ext + ".rotation");
    }
    if (v.Has("texCoord")) {
      const tinygltf::Value& tc = v.Get("texCoord");
      if (!tc.IsInt()) bad(ext + ".texCoord is not an integer");
      ref.texCoord = tc.Get<int>();
    }
    ref.transform = t;
  }

  TextureRef textureRef(int index, int texCoord, const tinygltf::ExtensionMap& extensions,
                        const std::string& field) const {
    TextureRef ref;
    if (index == -1) return ref;
    checkIndex(index, scene_.textures.size(), field + ".index", "textures");
    ref.texture = index;
    ref.texCoord = texCoord;
    textureTransform(extensions, ref, field);
    if (ref.texCoord < 0 || ref.texCoord > 1)
      throw Error(ErrorCode::Unsupported, file_ + ": " + field + ".texCoord " + std::to_string(ref.texCoord) +
                                              " is not supported (TEXCOORD_0 and TEXCOORD_1 only)");
    return ref;
  }

  void materials() {
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const tinygltf::Material& src = model_.materials[i];
      const std::string field = at("materials", i);
      const std::string pbrField = field + ".pbrMetallicRoughness";
      const tinygltf::PbrMetallicRoughness& pbr = src.pbrMetallicRoughness;
      Material m;
      m.name = src.name;
      const std::vector<float> base = numbers(pbr.baseColorFactor, 4, pbrField + ".baseColorFactor");
      m.baseColorFactor = {base[0], base[1], base[2], base[3]};
      m.baseColorTexture = textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                      pbr.baseColorTexture.extensions, pbrField + ".baseColorTexture");
      m.metallicFactor = number(pbr.metallicFactor, pbrField + ".metallicFactor");
      m.roughnessFactor = number(pbr.roughnessFactor, pbrField + ".roughnessFactor");
      m.metallicRoughnessTexture =
          textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                     pbr.metallicRoughnessTexture.extensions, pbrField + ".metallicRoughnessTexture");
      m.normalTexture = textureRef(src.normalTexture.index, src.normalTexture.texCoord,
                                   src.normalTexture.extensions, field + ".normalTexture");
      m.normalScale = number(src.normalTexture.scale, field + ".normalTexture.scale");
      m.occlusionTexture = textureRef(src.occlusionTexture.index, src.occlusionTexture.texCoord,
                                      src.occlusionTexture.extensions, field + ".occlusionTexture");
      m.occlusionStrength = number(src.occlusionTexture.strength, field + ".occlusionTexture.strength");
      m.emissiveTexture = textureRef(src.emissiveTexture.index, src.emissiveTexture.texCoord,
                                     src.emissiveTexture.extensions, field + ".emissiveTexture");
      const std::vector<float> e = numbers(src.emissiveFactor, 3, field + ".emissiveFactor");
      m.emissiveFactor = {e[0], e[1], e[2]};
      if (const auto it = src.extensions.find("KHR_materials_emissive_strength");
          it != src.extensions.end()) {
        const tinygltf::Value& s =
            it->second.IsObject() ? it->second.Get("emissiveStrength") : tinygltf::Value();
        if (s.IsNumber())
          m.emissiveFactor *=
              number(s.GetNumberAsDouble(), field + ".extensions.KHR_materials_emissive_strength");
      }
      if (src.alphaMode == "OPAQUE")
        m.alphaMode = AlphaMode::Opaque;
      else if (src.alphaMode == "MASK")
        m.alphaMode = AlphaMode::Mask;
      else if (src.alphaMode == "BLEND")
        m.alphaMode = AlphaMode::Blend;
      else
        bad(field + ".alphaMode '" + src.alphaMode + "' is not OPAQUE, MASK or BLEND");
      m.alphaCutoff = number(src.alphaCutoff, field + ".alphaCutoff");
      if (m.alphaCutoff < 0.0f) bad(field + ".alphaCutoff " + std::to_string(m.alphaCutoff) + " is negative");
      m.doubleSided = src.doubleSided;
      deriveClassicFromPbr(m);
      scene_.materials.push_back(std::move(m));
    }
  }

  // Attribute `name` of a primitive as floats, checked to have `vertices` elements.
  std::vector<float> attribute(const tinygltf::Primitive& p, const char* name,
                               std::initializer_list<int> components, size_t vertices,
                               const std::string& field, int* componentsOut = nullptr) const {
    const auto it = p.attributes.find(name);
    if (it == p.attributes.end()) return {};
    const std::string use = field + ".attributes." + name;
    if (accessors_.count(it->second, use) != vertices)
      bad(use + ": accessors[" + std::to_string(it->second) + "].count " +
          std::to_string(accessors_.count(it->second, use)) + " differs from the POSITION count " +
          std::to_string(vertices));
    return accessors_.readFloats(it->second, components, use, componentsOut);
  }

  void meshes() {
    for (size_t mi = 0; mi < model_.meshes.size(); ++mi) {
      const tinygltf::Mesh& src = model_.meshes[mi];
      Mesh mesh;
      mesh.name = src.name;
      for (size_t pi = 0; pi < src.primitives.size(); ++pi) {
        const tinygltf::Primitive& sp = src.primitives[pi];
        const std::string field = at(at("meshes", mi) + ".primitives", pi);
        const auto pos = sp.attributes.find("POSITION");
        if (pos == sp.attributes.end()) {
          scene_.warnings.push_back(field + " has no POSITION attribute: skipped");
          continue;
        }
        if (!sp.targets.empty()) ++ignoredMorphTargets_;
        Primitive p;
        if (sp.mode < 0 || sp.mode > 6)
          bad(field + ".mode " + std::to_string(sp.mode) + " is not a glTF primitive mode");
        p.topology = Topology(sp.mode);
        const std::vector<float> positions =
            accessors_.readFloats(pos->second, {3}, field + ".attributes.POSITION");
        const size_t n = positions.size() / 3;
        p.positions = group<Vec3f, 3>(positions);
        p.normals = group<Vec3f, 3>(attribute(sp, "NORMAL", {3}, n, field));
        p.tangents = group<Vec4f, 4>(attribute(sp, "TANGENT", {4}, n, field));
        for (int set = 0; set < 2; ++set) {
          const std::string name = "TEXCOORD_" + std::to_string(set);
          p.texcoords[size_t(set)] = group<Vec2f, 2>(attribute(sp, name.c_str(), {2}, n, field));
        }
        int colorComponents = 4;
        const std::vector<float> colors = attribute(sp, "COLOR_0", {3, 4}, n, field, &colorComponents);
        for (size_t v = 0; v < colors.size() / size_t(colorComponents); ++v) {
          const float* c = colors.data() + v * size_t(colorComponents);
          p.colors.push_back({c[0], c[1], c[2], colorComponents == 4 ? c[3] : 1.0f});
        }
        for (const auto& [name, accessor] : sp.attributes)
          if (name.rfind("TEXCOORD_", 0) == 0 && name != "TEXCOORD_0" && name != "TEXCOORD_1")
            scene_.warnings.push_back(field + ".attributes." + name + " ignored (2 texcoord sets are kept)");
        if (sp.indices >= 0) p.indices = accessors_.readIndices(sp.indices, n, field + ".indices");
        if (sp.material != -1)
          checkIndex(sp.material, scene_.materials.size(), field + ".material", "materials");
        p.material = sp.material;
        p.computeBounds();
        mesh.primitives.push_back(std::move(p));
      }
      scene_.meshes.push_back(std::move(mesh));
    }
  }

  void cameras() {
    for (size_t i = 0; i < model_.cameras.size(); ++i) {
      const tinygltf::Camera& src = model_.cameras[i];
      const std::string field = at("cameras", i);
      Camera c;
      c.name = src.name;
      if (src.type == "perspective") {
        const std::string f = field + ".perspective";
        c.type = CameraType::Perspective;
        c.yfov = number(src.perspective.yfov, f + ".yfov");
        c.znear = number(src.perspective.znear, f + ".znear");
        if (!(c.yfov > 0.0f) || !(c.yfov < 3.14159265f))
          bad(f + ".yfov " + std::to_string(c.yfov) + " is not in (0, pi)");
        if (!(c.znear > 0.0f)) bad(f + ".znear " + std::to_string(c.znear) + " is not positive");
        if (src.perspective.aspectRatio != 0.0) {
          c.aspectRatio = number(src.perspective.aspectRatio, f + ".aspectRatio");
          if (!(*c.aspectRatio > 0.0f))
            bad(f + ".aspectRatio " + std::to_string(*c.aspectRatio) + " is not positive");
        }
        if (src.perspective.zfar != 0.0) {  // tinygltf's 0 = absent = infinite
          c.zfar = number(src.perspective.zfar, f + ".zfar");
          if (!(*c.zfar > c.znear)) bad(f + ".zfar " + std::to_string(*c.zfar) + " is not above znear");
        }
      } else if (src.type == "orthographic") {
        const std::string f = field + ".orthographic";
        c.type = CameraType::Orthographic;
        c.xmag = number(src.orthographic.xmag, f + ".xmag");
        c.ymag = number(src.orthographic.ymag, f + ".ymag");
        c.znear = number(src.orthographic.znear, f + ".znear");
        c.zfar = number(src.orthographic.zfar, f + ".zfar");
        if (c.xmag == 0.0f || c.ymag == 0.0f) bad(f + ".xmag / ymag must not be zero");
        if (!(c.znear >= 0.0f) || !(*c.zfar > c.znear))
          bad(f + ": znear " + std::to_string(c.znear) + " and zfar " + std::to_string(*c.zfar) +
              " do not satisfy zfar > znear >= 0");
      } else {
        bad(field + ".type '" + src.type + "' is not perspective or orthographic");
      }
      scene_.cameras.push_back(c);
    }
  }

  void lights() {
    for (size_t i = 0; i < model_.lights.size(); ++i) {
      const tinygltf::Light& src = model_.lights[i];
      const std::string field = "extensions.KHR_lights_punctual." + at("lights", i);
      Light l;
      l.name = src.name;
      if (src.type == "directional")
        l.type = LightType::Directional;
      else if (src.type == "point")
        l.type = LightType::Point;
      else if (src.type == "spot")
        l.type = LightType::Spot;
      else
        bad(field + ".type '" + src.type + "' is not directional, point or spot");
      if (!src.color.empty()) {
        const std::vector<float> c = numbers(src.color, 3, field + ".color");
        l.color = {c[0], c[1], c[2]};
      }
      l.intensity = number(src.intensity, field + ".intensity");
      if (src.range != 0.0) {
        l.range = number(src.range, field + ".range");
        if (!(*l.range > 0.0f)) bad(field + ".range " + std::to_string(*l.range) + " is not positive");
      }
      if (l.type == LightType::Spot) {
        l.innerConeAngle = number(src.spot.innerConeAngle, field + ".spot.innerConeAngle");
        l.outerConeAngle = number(src.spot.outerConeAngle, field + ".spot.outerConeAngle");
        if (!(l.innerConeAngle >= 0.0f && l.innerConeAngle < l.outerConeAngle &&
              l.outerConeAngle <= 1.5707964f))
          bad(field + ".spot: innerConeAngle " + std::to_string(l.innerConeAngle) + " and outerConeAngle " +
              std::to_string(l.outerConeAngle) + " do not satisfy 0 <= inner < outer <= pi/2");
      }
      scene_.lights.push_back(l);
    }
  }

  void nodes() {
    const size_t count = model_.nodes.size();
    scene_.nodes.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const tinygltf::Node& src = model_.nodes[i];
      const std::string field = at("nodes", i);
      Node& n = scene_.nodes[i];
      n.name = src.name;
      if (!src.matrix.empty()) {
        const std::vector<float> m = numbers(src.matrix, 16, field + ".matrix");
        Mat4f mat;
        for (int c = 0; c < 4; ++c)
          mat.col[c] = {m[size_t(4 * c)], m[size_t(4 * c + 1)], m[size_t(4 * c + 2)], m[size_t(4 * c + 3)]};
        n.matrix = mat;
      }
      if (!src.translation.empty()) {
        const std::vector<float> t = numbers(src.translation, 3, field + ".translation");
        n.translation = {t[0], t[1], t[2]};
      }
      if (!src.rotation.empty()) {
        const std::vector<float> r = numbers(src.rotation, 4, field + ".rotation");
        const Quatf q{r[0], r[1], r[2], r[3]};
        const float len = length(q);
        if (!(len > 0.5f && len < 1.5f))
          bad(field + ".rotation is not a unit quaternion (length " + std::to_string(len) + ")");
        n.rotation = normalize(q);
      }
      if (!src.scale.empty()) {
        const std::vector<float> s = numbers(src.scale, 3, field + ".scale");
        n.scale = {s[0], s[1], s[2]};
      }
      if (src.mesh != -1) checkIndex(src.mesh, scene_.meshes.size(), field + ".mesh", "meshes");
      if (src.camera != -1) checkIndex(src.camera, scene_.cameras.size(), field + ".camera", "cameras");
      n.mesh = src.mesh;
      n.camera = src.camera;
      if (src.skin != -1) ++skinnedNodes_;
      if (const auto it = src.extensions.find("KHR_lights_punctual"); it != src.extensions.end()) {
        const tinygltf::Value& light = it->second.IsObject() ? it->second.Get("light") : tinygltf::Value();
        if (!light.IsInt()) bad(field + ".extensions.KHR_lights_punctual.light is not an integer");
        checkIndex(light.Get<int>(), scene_.lights.size(), field + ".extensions.KHR_lights_punctual.light",
                   "lights");
        n.light = light.Get<int>();
      }
      for (size_t c = 0; c < src.children.size(); ++c) {
        const int child = src.children[c];
        checkIndex(child, count, at(field + ".children", c), "nodes");
        Node& cn = scene_.nodes[size_t(child)];
        if (cn.parent != -1)
          bad(at("nodes", size_t(child)) + " has two parents: nodes[" + std::to_string(cn.parent) + "] and " +
              field);
        if (size_t(child) == i) bad(field + " is its own child");
        cn.parent = int(i);
        n.children.push_back(child);
      }
    }
    try {
      (void)worldMatrices(scene_);  // proves there is no cycle
    } catch (const Error& e) {
      bad(std::string("node hierarchy: ") + e.what());
    }
  }

  void scenes() {
    for (size_t s = 0; s < model_.scenes.size(); ++s) {
      SceneRoots roots;
      roots.name = model_.scenes[s].name;
      for (size_t k = 0; k < model_.scenes[s].nodes.size(); ++k) {
        const int node = model_.scenes[s].nodes[k];
        const std::string field = at(at("scenes", s) + ".nodes", k);
        checkIndex(node, scene_.nodes.size(), field, "nodes");
        if (scene_.nodes[size_t(node)].parent != -1)
          bad(field + " (node " + std::to_string(node) + ") is not a root node");
        roots.roots.push_back(node);
      }
      scene_.scenes.push_back(std::move(roots));
    }
    if (model_.defaultScene != -1 || !scene_.scenes.empty()) {
      const int active = model_.defaultScene == -1 ? 0 : model_.defaultScene;
      checkIndex(active, scene_.scenes.size(), "scene", "scenes");
      scene_.activeScene = active;
      scene_.roots = scene_.scenes[size_t(active)].roots;
      scene_.name = scene_.scenes[size_t(active)].name;
    } else {
      // No scene at all: glTF leaves it to the application; show every root node.
      for (size_t i = 0; i < scene_.nodes.size(); ++i)
        if (scene_.nodes[i].parent == -1) scene_.roots.push_back(int(i));
      scene_.warnings.push_back("no scenes: every root node is drawn");
    }
  }

  void warnIgnored() {
    if (!model_.animations.empty())
      scene_.warnings.push_back("animations ignored: " + std::to_string(model_.animations.size()) +
                                " (static pose loaded)");
    if (!model_.skins.empty())
      scene_.warnings.push_back("skins ignored: " + std::to_string(model_.skins.size()) + " on " +
                                std::to_string(skinnedNodes_) + " nodes (bind pose loaded)");
    if (ignoredMorphTargets_)
      scene_.warnings.push_back("morph targets ignored on " + std::to_string(ignoredMorphTargets_) +
                                " primitives");
  }

  std::string file_, dir_;
  const tinygltf::Model& model_;
  ImageStash& stash_;
  detail::GltfAccessors accessors_;
  Scene scene_;
  int skinnedNodes_ = 0;
  int ignoredMorphTargets_ = 0;
};

}  // namespace

Scene loadGltf(const std::string& path) {
  const std::vector<uint8_t> bytes = detail::readFileBytes(path, kMaxSceneFileBytes);
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  const std::span<const uint8_t> json = binary ? detail::checkGlbContainer(path, bytes) : std::span(bytes);
  detail::precheckGltfJson(path, json);

  ImageStash stash;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&stashImage, &stash);
  tinygltf::FsCallbacks fs{&tinygltf::FileExists, &tinygltf::ExpandFilePath, &readWholeFile,
                           &tinygltf::WriteWholeFile, nullptr};
  loader.SetFsCallbacks(fs);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = detail::directoryOf(path);
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base)
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                             unsigned(bytes.size()), base);
  } catch (const std::exception& e) {  // tinygltf uses vector::at() in places
    err = e.what();
  }
  if (!ok) {
    // A missing buffer file is an Io error; anything else tinygltf refuses is malformed content.
    const bool io =
        err.find("File not found") != std::string::npos || err.find("cannot open") != std::string::npos;
    fail(io ? ErrorCode::Io : ErrorCode::Format, path, "glTF: " + tidy(err.empty() ? "load failed" : err));
  }
  return Converter(path, model, stash).convert();
}

}  // namespace tessera::scene
