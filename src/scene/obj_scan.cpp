#include "scene/obj_scan.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

#include <tessera/core/error.hpp>

#include "scene/load_util.hpp"

namespace tessera::scene::detail {
namespace {

constexpr double kMaxMagnitude = 1e38;  // below FLT_MAX with margin for tinyobjloader's own rounding
constexpr int kMaxExponentDigits = 4;

struct Line {
  const std::string& file;
  size_t number;
  [[noreturn]] void fail(const std::string& what) const {
    detail::fail(ErrorCode::Format, file + ":" + std::to_string(number), what);
  }
};

std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) {
      if (line[start] == '#' && !out.empty()) break;  // a trailing comment ("Ka 0.63 0.065 0.05 # Red")
      out.push_back(line.substr(start, i - start));
    }
  }
  return out;
}

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// The prefix of `t` that tinyobjloader's tryParseDouble reads as a number: [+-] digits [. digits]
// [e [+-] digits]; its length, or 0 when `t` does not start like a number.
size_t numberPrefix(std::string_view t, size_t* exponentDigits) {
  size_t i = 0;
  *exponentDigits = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  const size_t digitsStart = i;
  while (i < t.size() && isDigit(t[i])) ++i;
  bool any = i > digitsStart;
  if (i < t.size() && t[i] == '.') {
    ++i;
    const size_t f = i;
    while (i < t.size() && isDigit(t[i])) ++i;
    any = any || i > f;
  }
  if (!any) return 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    size_t j = i + 1;
    if (j < t.size() && (t[j] == '+' || t[j] == '-')) ++j;
    const size_t e = j;
    while (j < t.size() && isDigit(t[j])) ++j;
    if (j > e) {
      *exponentDigits = j - e;
      i = j;
    }
  }
  return i;
}

// The generic guard: any number-like token is within float range with a short exponent.
void guardToken(const Line& line, std::string_view t) {
  size_t exponentDigits = 0;
  const size_t n = numberPrefix(t, &exponentDigits);
  if (n == 0) return;
  const std::string prefix(t.substr(0, n));
  if (exponentDigits > size_t(kMaxExponentDigits))
    line.fail("number '" + std::string(t) + "' has an exponent of " + std::to_string(exponentDigits) +
              " digits");
  const double v = std::strtod(prefix.c_str(), nullptr);
  if (!(std::fabs(v) <= kMaxMagnitude)) line.fail("number '" + std::string(t) + "' is out of float range");
}

// A whole token that must be a finite number.
void requireNumber(const Line& line, std::string_view keyword, std::string_view t) {
  const std::string s(t);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || s.empty() || errno == ERANGE || !(std::fabs(v) <= kMaxMagnitude))
    line.fail(std::string(keyword) + ": '" + s + "' is not a number");
}

// One vertex reference of f / l / p; `counts` are the v / vt / vn defined so far.
void checkReference(const Line& line, std::string_view keyword, std::string_view ref, const size_t counts[3],
                    size_t maxPositive[3], size_t maxLine[3]) {
  static const char* kNames[3] = {"vertex", "texcoord", "normal"};
  size_t field = 0, start = 0;
  for (size_t i = 0; i <= ref.size(); ++i) {
    if (i < ref.size() && ref[i] != '/') continue;
    const std::string_view part = ref.substr(start, i - start);
    if (field > 2) line.fail(std::string(keyword) + ": '" + std::string(ref) + "' has more than 3 indices");
    if (part.empty()) {
      if (field == 0 || (field == 1 && i == ref.size()))
        line.fail(std::string(keyword) + ": '" + std::string(ref) + "' is not a vertex reference");
    } else {
      const std::string s(part);
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(s.c_str(), &end, 10);
      if (end != s.c_str() + s.size() || errno == ERANGE || v == 0 || v > INT32_MAX ||
          v < -int64_t(INT32_MAX))
        line.fail(std::string(keyword) + ": " + kNames[field] + " index '" + s +
                  "' is not a nonzero integer");
      if (v < 0 && size_t(-v) > counts[field])
        line.fail(std::string(keyword) + ": relative " + kNames[field] + " index " + s +
                  " reaches before the first (" + std::to_string(counts[field]) + " defined so far)");
      if (v > 0 && size_t(v) > maxPositive[field]) {
        maxPositive[field] = size_t(v);
        maxLine[field] = line.number;
      }
    }
    ++field;
    start = i + 1;
  }
}

template <class Fn> void forEachLine(const std::string& text, Fn&& fn) {
  size_t number = 0;
  for (size_t start = 0; start < text.size();) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++number;
    fn(std::string_view(text).substr(start, end - start), number);
    start = end + 1;
  }
}

}  // namespace

ObjScan scanObj(const std::string& file, const std::string& text) {
  if (text.find('\0') != std::string::npos)
    fail(ErrorCode::Format, file, "contains a NUL byte (not a text file)");
  ObjScan scan;
  size_t maxPositive[3] = {0, 0, 0}, maxLine[3] = {0, 0, 0};
  forEachLine(text, [&](std::string_view raw, size_t number) {
    const Line line{file, number};
    std::vector<std::string_view> t = tokens(raw);
    if (t.empty() || t[0][0] == '#') return;
    for (size_t i = 1; i < t.size(); ++i) guardToken(line, t[i]);
    const std::string_view k = t[0];
    const size_t args = t.size() - 1;
    auto numbers = [&](size_t lo, size_t hi) {
      if (args < lo || args > hi)
        line.fail(std::string(k) + ": " + std::to_string(args) + " values (expected " + std::to_string(lo) +
                  (lo == hi ? "" : ".." + std::to_string(hi)) + ")");
      for (size_t i = 1; i < t.size(); ++i) requireNumber(line, k, t[i]);
    };
    if (k == "v") {
      numbers(3, 7);
      if (args >= 6) scan.vertexColors = true;
      ++scan.positions;
    } else if (k == "vt") {
      numbers(1, 3);
      ++scan.texcoords;
    } else if (k == "vn") {
      numbers(3, 3);
      ++scan.normals;
    } else if (k == "f" || k == "l" || k == "p") {
      const size_t minimum = k == "f" ? 3 : (k == "l" ? 2 : 1);
      if (args < minimum)
        line.fail(std::string(k) + ": " + std::to_string(args) + " vertices (at least " +
                  std::to_string(minimum) + ")");
      const size_t counts[3] = {scan.positions, scan.texcoords, scan.normals};
      for (size_t i = 1; i < t.size(); ++i) checkReference(line, k, t[i], counts, maxPositive, maxLine);
      scan.faceCorners += args;
    } else if (k == "mtllib") {
      for (size_t i = 1; i < t.size(); ++i) scan.mtllibs.emplace_back(t[i]);
    }
  });
  const size_t totals[3] = {scan.positions, scan.texcoords, scan.normals};
  static const char* kNames[3] = {"vertex", "texcoord", "normal"};
  for (int f = 0; f < 3; ++f)
    if (maxPositive[f] > totals[f])
      fail(ErrorCode::Format, file + ":" + std::to_string(maxLine[f]),
           std::string(kNames[f]) + " index " + std::to_string(maxPositive[f]) + " is out of range (" +
               std::to_string(totals[f]) + " in the file)");
  return scan;
}

void scanMtl(const std::string& file, const std::string& text) {
  if (text.find('\0') != std::string::npos)
    fail(ErrorCode::Format, file, "contains a NUL byte (not a text file)");
  static const std::set<std::string_view> kNumeric = {"Ka", "Kd", "Ks", "Ke", "Tf",
                                                      "Ns", "Ni", "d",  "Tr", "illum"};
  forEachLine(text, [&](std::string_view raw, size_t number) {
    const Line line{file, number};
    const std::vector<std::string_view> t = tokens(raw);
    if (t.empty() || t[0][0] == '#') return;
    for (size_t i = 1; i < t.size(); ++i) guardToken(line, t[i]);
    if (!kNumeric.count(t[0])) return;
    if (t.size() < 2) line.fail(std::string(t[0]) + ": no value");
    // "Ka spectral file.rfl" and "Ka xyz x y z" are the statement's other forms.
    if (t[1] == "spectral" || t[1] == "xyz") return;
    for (size_t i = 1; i < t.size(); ++i) requireNumber(line, t[0], t[i]);
  });
}

}  // namespace tessera::scene::detail
