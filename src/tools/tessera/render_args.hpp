// Parsing the value strings of `tessera render`'s options. Each parser returns false for anything but
// the documented syntax (no partial numbers, no trailing characters), so the caller can print the
// option, the value and the expected form.
#pragma once

#include <optional>
#include <string>

#include <tessera/math/vec.hpp>
#include <tessera/scene/render.hpp>
#include <tessera/shading/fog.hpp>

namespace tessera::cli {

// "WxH", each side decimal digits in 1..kMaxTargetSize.
bool parseSize(const std::string& text, int& width, int& height);
// "R,G,B" with each channel a decimal number in [0, 1], or "#RRGGBB" / "RRGGBB" hexadecimal.
bool parseColour(const std::string& text, Vec3f& colour);
// "X,Y,Z", three finite decimal numbers.
bool parseVec3(const std::string& text, Vec3f& v);
// "linear:START:END" (0 <= START < END), "exp:DENSITY" or "exp2:DENSITY" (DENSITY > 0), or
// "table:START:END:F0,F1,..." (0 <= START < END, 2 to kMaxFogTableSize factors in [0, 1]: table fog,
// `table` set and fog's law unused), each optionally followed by ":range" for radial instead of eye-z
// distance. Leaves fog.color alone; `table` is reset unless the text is a table.
bool parseFog(const std::string& text, shading::Fog& fog, std::optional<shading::FogTable>& table);
// "pixel" or "vertex".
bool parseFogFrequency(const std::string& text, scene::FogFrequency& frequency);
// "flat", "gouraud", "phong", "pbr" or "auto".
bool parseShading(const std::string& text, scene::ShadingMode& mode);

}  // namespace tessera::cli
