// Absolute caps a reader applies before it allocates anything a file asks for.
//
// Every count in an archive is checked twice before memory is reserved for it: against the bytes
// that can actually hold it (a bufferView's byteLength, the BIN chunk, the file) and against the
// caps below. So a 40-byte file cannot make a reader ask for 40 GB, and a well-formed archive is
// limited to sizes a workstation can hold. The caps are part of the format (format/spec/README.md,
// "Limits"): a writer refuses to produce an archive beyond them.
#pragma once

#include <cstdint>

namespace trillium::format::limits {

// GLB: the header's length is a uint32, so an archive is below 4 GiB by construction.
inline constexpr uint64_t kMaxFileBytes = 0xffffffffull;
// The JSON chunk, and the deepest nesting of arrays and objects in it (checked by a scan before
// the JSON parser, which recurses, sees the text).
inline constexpr uint64_t kMaxJsonBytes = 64ull << 20;
inline constexpr int kMaxJsonDepth = 64;

// glTF arrays.
inline constexpr uint64_t kMaxBufferViews = 1u << 20;
inline constexpr uint64_t kMaxAccessors = 1u << 20;
inline constexpr uint64_t kMaxMeshes = 1u << 16;
inline constexpr uint64_t kMaxPrimitivesPerMesh = 1u << 10;
inline constexpr uint64_t kMaxMaterials = 1u << 16;
inline constexpr uint64_t kMaxNodes = 1u << 20;

// Geometry: vertices and triangles of one primitive.
inline constexpr uint64_t kMaxVertices = 1u << 26;
inline constexpr uint64_t kMaxTriangles = 1u << 26;

// Extension arrays.
inline constexpr uint64_t kMaxCoefficientSets = 1u << 16;
inline constexpr uint64_t kMaxLobes = 1u << 12;
inline constexpr uint64_t kMaxLobesPerMaterial = 64;

// Textures: the side of a visibility, weight or environment texture.
inline constexpr uint32_t kMaxTextureSide = 16384;
// Items of one coefficient set (texels, slices, rotated channels).
inline constexpr uint64_t kMaxItems = 1ull << 28;
// Entries of one band: the offsets are uint32.
inline constexpr uint64_t kMaxBandEntries = 0xffffffffull;
// View grid resolution of a BRDF lobe (resolution^2 slices).
inline constexpr uint32_t kMaxViewResolution = 256;
// Rotation samples of a rotation table.
inline constexpr uint64_t kMaxRotationSamples = 1u << 22;
// Mip levels of a prefiltered environment.
inline constexpr uint32_t kMaxMipCount = 15;

// Lossless stage: a compressed bufferView decodes to at most this many times its stored bytes
// (plus kCompressionSlack). A writer stores a view uncompressed rather than exceed it.
inline constexpr uint64_t kMaxCompressionRatio = 4096;
inline constexpr uint64_t kCompressionSlack = 64ull << 10;

}  // namespace trillium::format::limits
