// PLY (Greg Turk's polygon file format, http://paulbourke.net/dataformats/ply/) into a Scene: a small
// strict reader of our own (docs/adr/0007). The header is parsed into a table of elements and typed
// properties; the body is read element by element through one cursor per encoding (ascii, binary
// little- or big-endian), every value checked as it is read, every unknown property skipped by its
// type. See load.hpp for what is kept.
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>

#include <tessera/core/error.hpp>
#include <tessera/scene/load.hpp>

#include "scene/load_util.hpp"

namespace tessera::scene {
namespace {

using detail::fail;

constexpr size_t kMaxHeaderBytes = 1 << 16;
constexpr int64_t kMaxListCount = 1 << 16;  // vertices of one polygon

enum class Type : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class Encoding : uint8_t { Ascii, BinaryLittle, BinaryBig };

std::optional<Type> parseType(std::string_view s) {
  if (s == "char" || s == "int8") return Type::Int8;
  if (s == "uchar" || s == "uint8") return Type::UInt8;
  if (s == "short" || s == "int16") return Type::Int16;
  if (s == "ushort" || s == "uint16") return Type::UInt16;
  if (s == "int" || s == "int32") return Type::Int32;
  if (s == "uint" || s == "uint32") return Type::UInt32;
  if (s == "float" || s == "float32") return Type::Float32;
  if (s == "double" || s == "float64") return Type::Float64;
  return std::nullopt;
}

size_t sizeOf(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16:
    case Type::UInt16: return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type countType = Type::UInt8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  size_t bodyOffset = 0;
  std::vector<std::string> warnings;
};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t s = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > s) out.push_back(line.substr(s, i - s));
  }
  return out;
}

Header parseHeader(const std::string& file, std::string_view bytes) {
  auto bad = [&](size_t line, const std::string& what) -> void {
    fail(ErrorCode::Format, file, "header line " + std::to_string(line) + ": " + what);
  };
  if (bytes.substr(0, 4) != "ply\n" && bytes.substr(0, 5) != "ply\r\n")
    fail(ErrorCode::Format, file, "not a PLY file (no 'ply' magic line)");
  Header h;
  bool format = false;
  size_t pos = 0, lineNumber = 0;
  while (true) {
    const size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end > kMaxHeaderBytes)
      fail(ErrorCode::Format, file,
           "header has no end_header line" +
               std::string(end == std::string_view::npos ? "" : " in its first 64 KiB"));
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    ++lineNumber;
    const std::vector<std::string_view> w = words(line);
    if (lineNumber == 1) continue;  // "ply"
    if (w.empty()) continue;
    if (w[0] == "end_header") break;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (format) bad(lineNumber, "second format line");
      if (w.size() != 3 || w[2] != "1.0") bad(lineNumber, "format line is not 'format <encoding> 1.0'");
      if (w[1] == "ascii")
        h.encoding = Encoding::Ascii;
      else if (w[1] == "binary_little_endian")
        h.encoding = Encoding::BinaryLittle;
      else if (w[1] == "binary_big_endian")
        h.encoding = Encoding::BinaryBig;
      else
        bad(lineNumber,
            "format '" + std::string(w[1]) + "' is not ascii, binary_little_endian or binary_big_endian");
      format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) bad(lineNumber, "element line is not 'element <name> <count>'");
      const std::string count(w[2]);
      char* e = nullptr;
      errno = 0;
      const unsigned long long n = std::strtoull(count.c_str(), &e, 10);
      if (count[0] == '-' || e != count.c_str() + count.size() || errno == ERANGE)
        bad(lineNumber,
            "element " + std::string(w[1]) + " count '" + count + "' is not a non-negative integer");
      if (n > uint64_t(kMaxSceneElements))
        throw Error(ErrorCode::LimitExceeded, file + ": element " + std::string(w[1]) + " count " + count +
                                                  " is above the limit of " +
                                                  std::to_string(kMaxSceneElements));
      h.elements.push_back({std::string(w[1]), size_t(n), {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) bad(lineNumber, "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = parseType(w[2]), it = parseType(w[3]);
        if (!ct || !it) bad(lineNumber, "list property '" + std::string(w[4]) + "' has an unknown type");
        if (!isInteger(*ct))
          bad(lineNumber, "list property '" + std::string(w[4]) + "' count type is not an integer type");
        p = {std::string(w[4]), *it, true, *ct};
      } else if (w.size() == 3) {
        const auto t = parseType(w[1]);
        if (!t)
          bad(lineNumber, "property '" + std::string(w[2]) + "' type '" + std::string(w[1]) + "' is unknown");
        p = {std::string(w[2]), *t, false, Type::UInt8};
      } else {
        bad(lineNumber,
            "property line is not 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      h.elements.back().properties.push_back(p);
    } else {
      // Some exporters (Blender 2.47) write a bare text line; it carries no structure, so it is kept as
      // a warning rather than refused.
      h.warnings.push_back("header line " + std::to_string(lineNumber) + ": unknown keyword '" +
                           std::string(w[0]) + "' ignored");
    }
  }
  if (!format) fail(ErrorCode::Format, file, "header has no format line");
  h.bodyOffset = pos;
  return h;
}

// Reads values of the body in order; every read is bounds-checked and names the element and row.
class Cursor {
 public:
  Cursor(const std::string& file, std::string_view body, Encoding encoding)
      : file_(file), body_(body), encoding_(encoding) {}

  void setContext(const std::string* element, size_t row) {
    element_ = element;
    row_ = row;
  }

  double read(Type t, const std::string& property) {
    if (encoding_ == Encoding::Ascii) return readAscii(t, property);
    const size_t n = sizeOf(t);
    if (body_.size() - pos_ < n)
      bad("truncated: " + property + " needs " + std::to_string(n) + " bytes at body offset " +
          std::to_string(pos_));
    uint8_t b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    if (encoding_ == Encoding::BinaryBig)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::Int8: return double(int8_t(b[0]));
      case Type::UInt8: return double(b[0]);
      case Type::Int16: {
        int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::UInt16: {
        uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::Int32: {
        int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::UInt32: {
        uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }

  // After the last element: nothing but whitespace may follow (ascii), nothing at all (binary).
  void finish() {
    if (encoding_ == Encoding::Ascii) {
      while (pos_ < body_.size() && std::strchr(" \t\r\n", body_[pos_]) && body_[pos_] != '\0') ++pos_;
    }
    if (pos_ != body_.size())
      fail(ErrorCode::Format, file_,
           std::to_string(body_.size() - pos_) + " bytes after the last element (counts too small?)");
  }

  size_t remaining() const { return body_.size() - pos_; }

  [[noreturn]] void bad(const std::string& what) const {
    fail(ErrorCode::Format, file_,
         (element_ ? "element " + *element_ + " row " + std::to_string(row_) + ": " : "") + what);
  }

 private:
  double readAscii(Type t, const std::string& property) {
    while (pos_ < body_.size() &&
           (body_[pos_] == ' ' || body_[pos_] == '\t' || body_[pos_] == '\r' || body_[pos_] == '\n'))
      ++pos_;
    const size_t start = pos_;
    while (pos_ < body_.size() && !std::strchr(" \t\r\n", body_[pos_])) ++pos_;
    if (pos_ == start) bad("truncated: no value for " + property);
    if (pos_ - start > 64) bad(property + ": a 64-character token is not a number");
    const std::string token(body_.substr(start, pos_ - start));
    char* end = nullptr;
    errno = 0;
    if (isInteger(t)) {
      const long long v = std::strtoll(token.c_str(), &end, 10);
      const bool fits = t == Type::Int8     ? (v >= INT8_MIN && v <= INT8_MAX)
                        : t == Type::UInt8  ? (v >= 0 && v <= UINT8_MAX)
                        : t == Type::Int16  ? (v >= INT16_MIN && v <= INT16_MAX)
                        : t == Type::UInt16 ? (v >= 0 && v <= UINT16_MAX)
                        : t == Type::Int32  ? (v >= INT32_MIN && v <= INT32_MAX)
                                            : (v >= 0 && v <= int64_t(UINT32_MAX));
      if (end != token.c_str() + token.size() || errno == ERANGE || !fits)
        bad(property + ": '" + token + "' is not a value of its integer type");
      return double(v);
    }
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
      bad(property + ": '" + token + "' is not a finite number");
    return v;
  }

  const std::string& file_;
  std::string_view body_;
  Encoding encoding_;
  size_t pos_ = 0;
  const std::string* element_ = nullptr;
  size_t row_ = 0;
};

// Smallest body size `e` can take: binary, every scalar plus the count of every list; ascii, two
// characters (a digit and a separator) per such value. Checked before a row is allocated.
uint64_t minimumBytes(const Element& e, Encoding encoding) {
  uint64_t row = 0;
  for (const Property& p : e.properties)
    row += encoding == Encoding::Ascii ? 2 : sizeOf(p.list ? p.countType : p.type);
  return row * e.count;
}

int indexOf(const Element& e, std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (size_t i = 0; i < e.properties.size(); ++i)
      if (e.properties[i].name == name && !e.properties[i].list) return int(i);
  return -1;
}

float asFloat(Cursor& c, double v, const std::string& property) {
  if (!std::isfinite(v) || std::fabs(v) > double(FLT_MAX))
    c.bad(property + " " + std::to_string(v) + " is not a finite float");
  return float(v);
}

// A colour channel: integers are scaled by their type's maximum (uchar /255), floats kept.
float colorChannel(Cursor& c, const Property& p, double v) {
  switch (p.type) {
    case Type::UInt8: return float(v / 255.0);
    case Type::UInt16: return float(v / 65535.0);
    case Type::Float32:
    case Type::Float64: return asFloat(c, v, p.name);
    default: c.bad(p.name + ": colour type must be uchar, ushort, float or double");
  }
}

}  // namespace

Scene loadPly(const std::string& path) {
  const std::vector<uint8_t> bytes = detail::readFileBytes(path, kMaxSceneFileBytes);
  const std::string_view all(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const Header header = parseHeader(path, all);
  const std::string_view body = all.substr(header.bodyOffset);

  uint64_t minimum = 0;
  for (const Element& e : header.elements) {
    minimum += minimumBytes(e, header.encoding);
    if (minimum > body.size())
      fail(ErrorCode::Format, path,
           "element " + e.name + " count " + std::to_string(e.count) + " needs at least " +
               std::to_string(minimum) + " bytes, the body has " + std::to_string(body.size()) +
               " (truncated file or wrong count)");
  }

  const Element* vertexElement = nullptr;
  for (const Element& e : header.elements)
    if (e.name == "vertex") vertexElement = &e;
  if (!vertexElement) fail(ErrorCode::Format, path, "no vertex element");
  const Element& ve = *vertexElement;
  const int px = indexOf(ve, {"x"}), py = indexOf(ve, {"y"}), pz = indexOf(ve, {"z"});
  if (px < 0 || py < 0 || pz < 0)
    fail(ErrorCode::Format, path, "element vertex lacks scalar property x, y or z");
  const int nx = indexOf(ve, {"nx"}), ny = indexOf(ve, {"ny"}), nz = indexOf(ve, {"nz"});
  const int tu = indexOf(ve, {"s", "u", "texture_u"}), tv = indexOf(ve, {"t", "v", "texture_v"});
  const int cr = indexOf(ve, {"red", "r"}), cg = indexOf(ve, {"green", "g"}), cb = indexOf(ve, {"blue", "b"});
  const int ca = indexOf(ve, {"alpha", "a"});
  const bool hasNormals = nx >= 0 && ny >= 0 && nz >= 0;
  const bool hasUv = tu >= 0 && tv >= 0;
  const bool hasColor = cr >= 0 && cg >= 0 && cb >= 0;

  Primitive prim;
  prim.positions.reserve(ve.count);
  Cursor cursor(path, body, header.encoding);
  std::vector<double> row;
  bool sawFaces = false;
  for (const Element& e : header.elements) {
    const bool isVertex = &e == vertexElement;
    const bool isFace = e.name == "face";
    int faceList = -1;
    if (isFace) {
      for (size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].list &&
            (e.properties[i].name == "vertex_indices" || e.properties[i].name == "vertex_index"))
          faceList = int(i);
      if (faceList < 0)
        fail(ErrorCode::Format, path, "element face has no list property vertex_indices or vertex_index");
      if (!isInteger(e.properties[size_t(faceList)].type))
        fail(ErrorCode::Format, path,
             "face " + e.properties[size_t(faceList)].name + " item type is not an integer type");
      if (sawFaces) fail(ErrorCode::Format, path, "second face element");
      sawFaces = true;
      if (&e < vertexElement) fail(ErrorCode::Format, path, "element face comes before element vertex");
    }
    row.assign(e.properties.size(), 0.0);
    for (size_t r = 0; r < e.count; ++r) {
      cursor.setContext(&e.name, r);
      std::vector<uint32_t> polygon;
      for (size_t pi = 0; pi < e.properties.size(); ++pi) {
        const Property& p = e.properties[pi];
        if (!p.list) {
          row[pi] = cursor.read(p.type, p.name);
          continue;
        }
        const double count = cursor.read(p.countType, p.name + " count");
        if (count < 0 || count > double(kMaxListCount))
          cursor.bad(p.name + " list count " + std::to_string(int64_t(count)) + " is not in [0, " +
                     std::to_string(kMaxListCount) + "]");
        const size_t n = size_t(count);
        // Minimum bytes of the items, before they are read (a huge count in a short file fails here).
        if (uint64_t(n) * (header.encoding == Encoding::Ascii ? 2 : sizeOf(p.type)) > cursor.remaining() + 1)
          cursor.bad(p.name + " list of " + std::to_string(n) + " items runs past the end of the file");
        for (size_t k = 0; k < n; ++k) {
          const double v = cursor.read(p.type, p.name);
          if (isFace && int(pi) == faceList) {
            if (v < 0 || v >= double(ve.count))
              cursor.bad(p.name + "[" + std::to_string(k) + "] " + std::to_string(int64_t(v)) +
                         " is out of range (" + std::to_string(ve.count) + " vertices)");
            polygon.push_back(uint32_t(v));
          }
        }
      }
      if (isVertex) {
        prim.positions.push_back({asFloat(cursor, row[size_t(px)], "x"),
                                  asFloat(cursor, row[size_t(py)], "y"),
                                  asFloat(cursor, row[size_t(pz)], "z")});
        if (hasNormals)
          prim.normals.push_back({asFloat(cursor, row[size_t(nx)], "nx"),
                                  asFloat(cursor, row[size_t(ny)], "ny"),
                                  asFloat(cursor, row[size_t(nz)], "nz")});
        if (hasUv)  // v up in the file -> t down (scene.hpp)
          prim.texcoords[0].push_back(
              {asFloat(cursor, row[size_t(tu)], "u"), 1.0f - asFloat(cursor, row[size_t(tv)], "v")});
        if (hasColor) {
          const auto& props = ve.properties;
          prim.colors.push_back({colorChannel(cursor, props[size_t(cr)], row[size_t(cr)]),
                                 colorChannel(cursor, props[size_t(cg)], row[size_t(cg)]),
                                 colorChannel(cursor, props[size_t(cb)], row[size_t(cb)]),
                                 ca >= 0 ? colorChannel(cursor, props[size_t(ca)], row[size_t(ca)]) : 1.0f});
        }
      }
      if (isFace) {
        if (polygon.size() < 3)
          cursor.bad("face has " + std::to_string(polygon.size()) + " vertices (at least 3)");
        for (size_t k = 1; k + 1 < polygon.size(); ++k)  // the fan (0, k, k + 1)
          prim.indices.insert(prim.indices.end(), {polygon[0], polygon[k], polygon[k + 1]});
        if (prim.indices.size() > size_t(kMaxSceneElements))
          throw Error(ErrorCode::LimitExceeded,
                      path + ": more than " + std::to_string(kMaxSceneElements) + " indices");
      }
    }
  }
  cursor.setContext(nullptr, 0);
  cursor.finish();

  prim.topology = sawFaces ? Topology::Triangles : Topology::Points;
  if (!hasNormals && sawFaces) detail::computeSmoothNormals(prim);
  prim.computeBounds();

  Scene scene;
  scene.sourcePath = path;
  scene.warnings = header.warnings;
  Material m;
  m.name = "default";
  m.classic.specular = {0.0f, 0.0f, 0.0f};
  derivePbrFromClassic(m);
  scene.materials.push_back(m);
  prim.material = 0;
  Mesh mesh;
  mesh.name = detail::directoryOf(path).empty() ? path : path.substr(detail::directoryOf(path).size());
  mesh.primitives.push_back(std::move(prim));
  scene.meshes.push_back(std::move(mesh));
  Node node;
  node.name = scene.meshes[0].name;
  node.mesh = 0;
  scene.addNode(std::move(node));
  validate(scene);
  return scene;
}

}  // namespace tessera::scene
