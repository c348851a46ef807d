#include <tessera/pipeline/stats.hpp>

namespace tessera {

namespace {
// One table so that += and toString can never disagree about the fields.
struct Field {
  const char* name;
  uint64_t PipelineStats::*member;
};
constexpr Field kFields[] = {
    {"vertices_shaded", &PipelineStats::verticesShaded},
    {"vertices_referenced", &PipelineStats::verticesReferenced},
    {"primitives_assembled", &PipelineStats::primitivesAssembled},
    {"primitives_rejected", &PipelineStats::primitivesRejected},
    {"primitives_clipped", &PipelineStats::primitivesClipped},
    {"primitives_invalid", &PipelineStats::primitivesInvalid},
    {"primitives_culled_face", &PipelineStats::primitivesCulledFace},
    {"primitives_culled_area", &PipelineStats::primitivesCulledArea},
    {"primitives_rasterized", &PipelineStats::primitivesRasterized},
    {"tiles_touched", &PipelineStats::tilesTouched},
    {"tiles_in_tile_memory", &PipelineStats::tilesInTileMemory},
    {"blocks_rasterized", &PipelineStats::blocksRasterized},
    {"blocks_rejected_hiz", &PipelineStats::blocksRejectedHiZ},
    {"quads_shaded", &PipelineStats::quadsShaded},
    {"fragments_shaded", &PipelineStats::fragmentsShaded},
    {"fragments_discarded", &PipelineStats::fragmentsDiscarded},
    {"stencil_failed", &PipelineStats::stencilFailed},
    {"depth_failed", &PipelineStats::depthFailed},
    {"fragments_passed", &PipelineStats::fragmentsPassed},
};
}  // namespace

PipelineStats& PipelineStats::operator+=(const PipelineStats& o) {
  for (const Field& f : kFields) this->*f.member += o.*f.member;
  return *this;
}

std::string PipelineStats::toString() const {
  std::string s;
  for (const Field& f : kFields) s += std::string(f.name) + " " + std::to_string(this->*f.member) + "\n";
  return s;
}

}  // namespace tessera
