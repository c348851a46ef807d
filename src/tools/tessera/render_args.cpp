#include "tools/tessera/render_args.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include <tessera/core/limits.hpp>

namespace tessera::cli {
namespace {

// A whole decimal number, nothing else (std::from_chars also refuses leading spaces and '+').
bool parseFloat(const std::string& text, float& value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && std::isfinite(value);
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (char c : text) {
    if (c == separator)
      parts.emplace_back();
    else
      parts.back() += c;
  }
  return parts;
}

// One side of --size: decimal digits only (no sign, spaces or suffix), 1..kMaxTargetSize.
bool parseSide(const std::string& text, int& side) {
  if (text.empty() || text.size() > 6) return false;
  int value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  if (value < 1 || value > kMaxTargetSize) return false;
  side = value;
  return true;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool parseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  return parseSide(text.substr(0, x), width) && parseSide(text.substr(x + 1), height);
}

bool parseColour(const std::string& text, Vec3f& colour) {
  const std::string hex = !text.empty() && text[0] == '#' ? text.substr(1) : text;
  if (hex.size() == 6 && text.find(',') == std::string::npos) {
    float c[3];
    for (int i = 0; i < 3; ++i) {
      const int hi = hexDigit(hex[size_t(2 * i)]), lo = hexDigit(hex[size_t(2 * i + 1)]);
      if (hi < 0 || lo < 0) return false;
      c[i] = float(hi * 16 + lo) / 255.0f;
    }
    colour = {c[0], c[1], c[2]};
    return true;
  }
  Vec3f v;
  if (!parseVec3(text, v)) return false;
  for (int i = 0; i < 3; ++i)
    if (!(v[i] >= 0.0f && v[i] <= 1.0f)) return false;
  colour = v;
  return true;
}

bool parseVec3(const std::string& text, Vec3f& v) {
  const std::vector<std::string> parts = split(text, ',');
  if (parts.size() != 3) return false;
  for (int i = 0; i < 3; ++i)
    if (!parseFloat(parts[size_t(i)], v[i])) return false;
  return true;
}

bool parseFog(const std::string& text, shading::Fog& fog, std::optional<shading::FogTable>& table) {
  std::vector<std::string> parts = split(text, ':');
  shading::Fog f = fog;
  f.distance = shading::FogDistance::EyeZ;
  if (parts.size() >= 2 && parts.back() == "range") {
    f.distance = shading::FogDistance::Range;
    parts.pop_back();
  }
  std::optional<shading::FogTable> t;
  if ((parts[0] == "linear" && parts.size() == 3) || (parts[0] == "table" && parts.size() == 4)) {
    f.mode = shading::FogMode::Linear;
    if (!parseFloat(parts[1], f.start) || !parseFloat(parts[2], f.end)) return false;
    if (!(f.start >= 0.0f && f.start < f.end)) return false;
  } else if ((parts[0] == "exp" || parts[0] == "exp2") && parts.size() == 2) {
    f.mode = parts[0] == "exp" ? shading::FogMode::Exp : shading::FogMode::Exp2;
    if (!parseFloat(parts[1], f.density) || !(f.density > 0.0f)) return false;
  } else {
    return false;
  }
  if (parts[0] == "table") {
    const std::vector<std::string> entries = split(parts[3], ',');
    if (entries.size() < 2 || entries.size() > size_t(shading::kMaxFogTableSize)) return false;
    std::vector<float> factors(entries.size());
    for (size_t i = 0; i < entries.size(); ++i) {
      if (!parseFloat(entries[i], factors[i]) || !(factors[i] >= 0.0f && factors[i] <= 1.0f)) return false;
    }
    t = shading::FogTable::fromEntries(factors, f.start, f.end);
  }
  fog = f;
  table = t;
  return true;
}

bool parseFogFrequency(const std::string& text, scene::FogFrequency& frequency) {
  for (scene::FogFrequency f : {scene::FogFrequency::PerPixel, scene::FogFrequency::PerVertex}) {
    if (text == scene::toString(f)) {
      frequency = f;
      return true;
    }
  }
  return false;
}

bool parseShading(const std::string& text, scene::ShadingMode& mode) {
  using scene::ShadingMode;
  for (ShadingMode m :
       {ShadingMode::Auto, ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong, ShadingMode::Pbr}) {
    if (text == scene::toString(m)) {
      mode = m;
      return true;
    }
  }
  return false;
}

}  // namespace tessera::cli
