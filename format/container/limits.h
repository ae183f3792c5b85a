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

// Ids: an index into an array of the extension or of the glTF (the largest array above has 2^20
// elements). The schema's glTFid states the same maximum.
inline constexpr int64_t kMaxId = (int64_t{1} << 20) - 1;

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
// Rotation grids the runtime builds (format/conventions/rotation_grid.h): hopf-icosa axes of
// geodesic depth 0..kMaxHopfDepth; euler-zyz with at least 2 beta nodes (they span [0, pi]).
inline constexpr uint32_t kMaxHopfDepth = 6;
inline constexpr uint32_t kMinEulerBetaNodes = 2;
// Lobe slices a material blends per pixel (1 per constant lobe, 4 per view-grid lobe): the
// runtime's TRILLIUM_MAX_RHO_STREAMS (shaders/render/render_layout.h).
inline constexpr uint32_t kMaxRhoStreams = 40;
// Mip levels of a prefiltered environment.
inline constexpr uint32_t kMaxMipCount = 15;

// Lossless stage: a compressed bufferView decodes to at most this many times its stored bytes
// (plus kCompressionSlack). A writer stores a view uncompressed rather than exceed it.
inline constexpr uint64_t kMaxCompressionRatio = 4096;
inline constexpr uint64_t kCompressionSlack = 64ull << 10;

}  // namespace trillium::format::limits

namespace trillium::format {

// The resource budget of one archive (format/spec/README.md, "Limits"): what reading it may cost
// in total, beyond the per-count caps above. The reader and the validator check the first three
// right after the structure is parsed, before any bufferView is decoded; the runtime
// (runtime/scene) checks the last two before it allocates the resident scene. Exceeding one is a
// finding with its own code (TRL_LIMIT_DECODED_BYTES, TRL_LIMIT_DECOMPRESSIONS,
// TRL_LIMIT_ATLAS_TEXELS, TRL_LIMIT_HOST_BYTES, TRL_LIMIT_GPU_BYTES) naming the parts and sizes.
// The defaults hold every sample with room to spare; readers that expect larger archives raise
// them (ReadOptions::budget, trillium-validate and trillium-player --max-* flags).
struct ResourceBudget {
  // Decoded bytes of every reference to a bufferView, summed: a view that k properties refer to
  // counts k times, as the reader decodes and keeps it once per reference.
  uint64_t decoded_bytes = uint64_t{1} << 30;
  // Decompressions: references to compressed bufferViews.
  uint64_t decompressions = uint64_t{1} << 18;
  // Texels of every visibility texture, summed: a runtime keeps per-texel maps (4 bytes a texel)
  // whatever the coverage.
  uint64_t atlas_texels = uint64_t{1} << 26;
  // Host and GPU bytes a resident scene plans from the archive's counts (runtime/scene).
  uint64_t host_bytes = uint64_t{4} << 30;
  uint64_t gpu_bytes = uint64_t{4} << 30;
};

}  // namespace trillium::format
