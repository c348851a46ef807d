// A strict first pass over OBJ and MTL text, before tinyobjloader (rc10) parses it. tinyobjloader
// reads a bad number as 0 and a bad index as "skip", and two of its number paths are undefined
// behaviour on crafted input: an exponent of 10 digits overflows its int accumulator, and a value
// beyond float range is converted to float. This pass refuses all of those with the file and line:
//   - every token that starts like a number (tinyobjloader's grammar) must be within float range
//     (|x| <= 1e38) and have an exponent of at most 4 digits;
//   - v / vt / vn take 3..7 / 1..3 / 3 finite numbers; MTL colour and scalar statements
//     (Ka Kd Ks Ke Tf Ns Ni d Tr illum) take numbers;
//   - f / l / p vertex references are v, v/t, v//n or v/t/n with nonzero integers; a negative one
//     must reach back no further than the elements defined so far, a positive one no further than
//     the file's total.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tessera::scene::detail {

struct ObjScan {
  size_t positions = 0, texcoords = 0, normals = 0;  // v, vt, vn lines
  size_t faceCorners = 0;                            // f vertex references, for the size limits
  bool vertexColors = false;                         // some v line has r g b
  std::vector<std::string> mtllibs;                  // file names of mtllib lines, in order
};

// Throws Error(Format) "<file>:<line>: <what>"; `text` is the whole file.
ObjScan scanObj(const std::string& file, const std::string& text);
void scanMtl(const std::string& file, const std::string& text);

}  // namespace tessera::scene::detail
