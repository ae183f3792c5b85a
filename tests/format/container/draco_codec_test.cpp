// Draco geometry: what quantize_geometry() predicts is exactly what a reader decodes, within the
// documented error, and invalid geometry is refused.
#include "format/container/draco_codec.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/container/limits.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"

namespace trillium::format {
namespace {

using testing::triangles;

Primitive decode(const DracoPayload& p, const Primitive& like) {
  Primitive out;
  std::string why;
  EXPECT_TRUE(decode_draco(p.bytes, p.attributes, atlas_semantic(like), &out, &why,
                           limits::kMaxVertices, limits::kMaxTriangles))
      << why;
  return out;
}

// Largest per-component extent of an attribute (Draco's quantization range).
template <class V>
double range_of(const std::vector<V>& v) {
  double r = 0;
  for (int c = 0; c < V::length(); ++c) {
    double lo = INFINITY, hi = -INFINITY;
    for (const V& x : v) {
      lo = std::min(lo, double{x[c]});
      hi = std::max(hi, double{x[c]});
    }
    r = std::max(r, hi - lo);
  }
  return r;
}

template <class V>
double max_error(const std::vector<V>& a, const std::vector<V>& b) {
  double e = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < V::length(); ++c) e = std::max(e, std::fabs(double{a[i][c]} - b[i][c]));
  }
  return e;
}

TEST(Draco, DecodedGeometryIsExactlyTheQuantizedGeometry) {
  const ObjectArchive a = testing::synthetic_object();
  for (const Primitive& p : a.primitives) {
    const DracoSettings s;
    const Primitive q = quantize_geometry(p, s);
    const Primitive d = decode(encode_draco(p, s), p);
    EXPECT_TRUE(triangles(d) == triangles(q)) << p.name;
    EXPECT_EQ(d.indices.size(), p.indices.size());
  }
}

TEST(Draco, QuantizationErrorIsWithinTheStatedBound) {
  const Primitive p = testing::synthetic_object().primitives[0];  // the sphere
  const DracoSettings s;
  const Primitive q = quantize_geometry(p, s);
  ASSERT_EQ(q.positions.size(), p.positions.size() - 2);  // the two unused pole vertices
  // Map q back to p's order: quantize_geometry keeps the order of the referenced vertices.
  std::vector<uint32_t> used;
  std::vector<bool> referenced(p.positions.size());
  for (uint32_t v : p.indices) referenced[v] = true;
  for (uint32_t v = 0; v < p.positions.size(); ++v) {
    if (referenced[v]) used.push_back(v);
  }
  auto pick = [&](const auto& arr) {
    std::decay_t<decltype(arr)> out;
    for (uint32_t v : used) out.push_back(arr[v]);
    return out;
  };
  auto bound = [](double range, int bits) {
    return range / (2.0 * ((1 << bits) - 1)) * (1 + 1e-6) + 2e-7 * range;
  };
  const auto pos = pick(p.positions);
  const auto atlas = pick(p.atlas_uv);
  const auto uv0 = pick(p.uv0);
  const auto tan = pick(p.tangents);
  const auto ftan = pick(p.frame_tangent);
  const auto nrm = pick(p.normals);
  const double ep = max_error(pos, q.positions), ea = max_error(atlas, q.atlas_uv);
  const double eu = max_error(uv0, q.uv0), et = max_error(tan, q.tangents),
               ef = max_error(ftan, q.frame_tangent);
  EXPECT_LE(ep, bound(range_of(pos), s.position_bits));
  EXPECT_LE(ea, bound(range_of(atlas), s.atlas_bits));
  EXPECT_LE(eu, bound(range_of(uv0), s.uv0_bits));
  EXPECT_LE(et, bound(range_of(tan), s.tangent_bits));
  EXPECT_LE(ef, bound(range_of(ftan), s.tangent_bits));
  double angle = 0, unit = 0;
  for (size_t i = 0; i < nrm.size(); ++i) {
    const glm::dvec3 x = glm::normalize(glm::dvec3(nrm[i])), y(q.normals[i]);
    angle = std::max(angle, std::acos(std::min(1.0, glm::dot(x, y) / glm::length(y))));
    unit = std::max(unit, std::fabs(glm::length(y) - 1.0));
  }
  const double degrees = angle * 180.0 / 3.141592653589793;
  std::printf(
      "Draco errors: position %.3g m (range %.3g m), atlas %.3g, uv0 %.3g, tangent %.3g, "
      "frame tangent %.3g, normal %.4f deg (|n| - 1 <= %.2g)\n",
      ep, range_of(pos), ea, eu, et, ef, degrees, unit);
  EXPECT_LE(degrees, 0.02);  // 14-bit octahedral
  EXPECT_LE(unit, 1e-6);
}

TEST(Draco, RefusesInvalidGeometry) {
  const Primitive good = testing::synthetic_object().primitives[1];
  auto bad = [&](auto change) {
    Primitive p = good;
    change(p);
    EXPECT_THROW(encode_draco(p), std::invalid_argument);
  };
  bad([](Primitive& p) { p.normals.pop_back(); });
  bad([](Primitive& p) { p.frame_tangent.clear(); });
  bad([](Primitive& p) { p.positions[2].y = NAN; });
  bad([](Primitive& p) { p.indices[4] = p.indices[3]; });
  bad([](Primitive& p) { p.indices[0] = 1000; });
  bad([](Primitive& p) { p.indices.pop_back(); });
  bad([](Primitive& p) { p = Primitive{}; });
  bad([](Primitive& p) { p.uv0.resize(3); });
}

TEST(Draco, DecoderRejectsGarbageWithoutCrashing) {
  const Primitive p = testing::synthetic_object().primitives[1];
  const DracoPayload payload = encode_draco(p);
  Primitive out;
  std::string why;
  for (size_t cut : {size_t{0}, size_t{4}, size_t{11}, payload.bytes.size() / 2}) {
    const std::vector<uint8_t> part(payload.bytes.begin(), payload.bytes.begin() + cut);
    EXPECT_FALSE(
        decode_draco(part, payload.attributes, "TEXCOORD_0", &out, &why, 1 << 20, 1 << 20));
  }
  std::map<std::string, int> missing = payload.attributes;
  missing.erase(kFrameTangentSemantic);
  EXPECT_FALSE(decode_draco(payload.bytes, missing, "TEXCOORD_0", &out, &why, 1 << 20, 1 << 20));
  EXPECT_NE(why.find(kFrameTangentSemantic), std::string::npos);
  std::map<std::string, int> wrong = payload.attributes;
  wrong["POSITION"] = wrong["TEXCOORD_0"];  // 2 components, not 3
  EXPECT_FALSE(decode_draco(payload.bytes, wrong, "TEXCOORD_0", &out, &why, 1 << 20, 1 << 20));
  EXPECT_FALSE(
      decode_draco(payload.bytes, payload.attributes, "TEXCOORD_0", &out, &why, 3, 1 << 20));
}

}  // namespace
}  // namespace trillium::format
