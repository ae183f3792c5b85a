// Primitive geometry <-> KHR_draco_mesh_compression payloads.
//
// Quantization (format/spec/README.md, "Geometry"): Draco's own. Each attribute but NORMAL is
// quantized on a uniform grid over [min, min + range] per component, range = the largest
// per-component extent, with 2^bits - 1 steps: per-component error <= range / (2 (2^bits - 1))
// (plus binary32 rounding). NORMAL uses Draco's octahedral quantization (normal_bits per
// octahedral coordinate) and decodes to unit length. quantize_geometry() runs Draco's transforms
// on the same values the encoder sees, so its result is bit for bit what a reader decodes (up to
// the vertex order); it is not idempotent (quantizing decoded values again may move them by an
// ulp), which is why a read primitive keeps its payload (Primitive::draco).
//
// Draco attribute ids in a payload written here: POSITION 0, NORMAL 1, then TEXCOORD_0 (when the
// primitive has uv0), the atlas coordinates, TANGENT (when present) and _FRAME_TANGENT, in that
// order. Edgebreaker coding may reorder vertices and rotate triangles (never flips them), so
// decoded arrays are a permutation of the snapped ones.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "format/container/archive.h"
#include "format/container/draco_api.h"

namespace trillium::format {

struct DracoSettings {
  int position_bits = 16;  // extent 1 m: error <= 7.6 um
  int normal_bits = 14;    // octahedral: angular error <= 0.02 degrees
  int uv0_bits = 14;       // the material's TEXCOORD_0
  int atlas_bits = 18;     // atlas coordinates in [0, 1]: error <= 1.9e-6 (1/128 texel at 4096)
  int tangent_bits = 14;   // TANGENT, _FRAME_TANGENT, components in [-1, 1]: error <= 6.1e-5
  int encoding_speed = 1;  // Draco's 0 (smallest) .. 10 (fastest)
  int decoding_speed = 1;
  bool operator==(const DracoSettings&) const = default;
};

// Glossary of glTF attribute semantics used by archives.
inline constexpr const char* kFrameTangentSemantic = "_FRAME_TANGENT";

// The primitive with every attribute quantized as its Draco payload stores it (the values a
// reader decodes), in the original vertex order, without the vertices no triangle uses (Draco
// drops them). Throws std::invalid_argument on an invalid primitive (see encode_draco).
TRILLIUM_FORMAT_DRACO_API Primitive quantize_geometry(const Primitive& p,
                                                      const DracoSettings& settings = {});

struct DracoPayload {
  std::vector<uint8_t> bytes;
  std::map<std::string, int> attributes;  // glTF semantic -> Draco attribute id
};

// Encodes a primitive. It needs positions, normals, atlas_uv and frame_tangent of one size
// (>= 1), uv0 and tangents empty or of that size, finite values, and indices: a multiple of 3,
// below the vertex count, no triangle repeating a vertex. `atlas_semantic` is "TEXCOORD_1", or
// "TEXCOORD_0" when the primitive has no uv0. Throws std::invalid_argument otherwise, or
// std::runtime_error when Draco fails.
TRILLIUM_FORMAT_DRACO_API DracoPayload encode_draco(const Primitive& p,
                                                    const DracoSettings& settings = {});
TRILLIUM_FORMAT_DRACO_API std::string atlas_semantic(const Primitive& p);

// Decodes a payload into the geometry arrays of `out` (name, material, visibility and draco are
// left alone). `attributes` maps semantics to Draco ids; POSITION, NORMAL, the atlas semantic and
// _FRAME_TANGENT are required. Returns false with a reason when the payload does not decode to
// a triangle mesh with those attributes (float, with the right component counts, finite) and at
// most max_vertices vertices and max_triangles triangles.
TRILLIUM_FORMAT_DRACO_API bool decode_draco(std::span<const uint8_t> payload,
                                            const std::map<std::string, int>& attributes,
                                            const std::string& atlas_semantic, Primitive* out,
                                            std::string* reason, uint64_t max_vertices,
                                            uint64_t max_triangles);

}  // namespace trillium::format
