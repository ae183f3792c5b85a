// Write -> read gives the same data bit for bit; writing what was read gives the same bytes;
// the same input always gives the same bytes; versions are handled as the spec says.
#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "format/container/draco_codec.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"

namespace trillium::format {
namespace {

using testing::triangles;

void expect_same_object(const ObjectArchive& want, const ObjectArchive& got,
                        const DracoSettings& ds) {
  EXPECT_EQ(got.version_major, want.version_major);
  EXPECT_EQ(got.version_minor, want.version_minor);
  EXPECT_EQ(got.basis, want.basis);
  EXPECT_EQ(got.bake_info, want.bake_info);
  EXPECT_EQ(got.visibility, want.visibility);
  EXPECT_EQ(got.lobes, want.lobes);
  EXPECT_EQ(got.materials, want.materials);
  EXPECT_EQ(got.weights, want.weights);
  ASSERT_EQ(got.primitives.size(), want.primitives.size());
  for (size_t i = 0; i < want.primitives.size(); ++i) {
    const Primitive& w = want.primitives[i];
    const Primitive& g = got.primitives[i];
    EXPECT_EQ(g.name, w.name);
    EXPECT_EQ(g.material, w.material);
    EXPECT_EQ(g.visibility, w.visibility);
    EXPECT_FALSE(g.draco.empty());
    EXPECT_EQ(g.uv0.empty(), w.uv0.empty());
    EXPECT_EQ(g.tangents.empty(), w.tangents.empty());
    // Bit for bit the quantized geometry, up to Draco's vertex order.
    EXPECT_TRUE(triangles(g) == triangles(quantize_geometry(w, ds))) << "primitive " << i;
  }
}

TEST(RoundTrip, ObjectArchiveIsBitExactAndRewritesIdentically) {
  const ObjectArchive a = testing::synthetic_object();
  const std::vector<uint8_t> bytes = object_archive_bytes(a);
  const ObjectArchive b = ArchiveReader::from_bytes(bytes).read_object();
  expect_same_object(a, b, {});
  // Written again (each primitive keeps its Draco payload), the file is the same bytes.
  EXPECT_EQ(object_archive_bytes(b), bytes);
  // Re-encoding the decoded geometry from scratch still gives the same triangles.
  ObjectArchive c = b;
  for (Primitive& p : c.primitives) p.draco.clear();
  const ObjectArchive d = ArchiveReader::from_bytes(object_archive_bytes(c)).read_object();
  for (size_t i = 0; i < b.primitives.size(); ++i) {
    EXPECT_EQ(triangles(d.primitives[i]).size(), triangles(b.primitives[i]).size());
  }
  EXPECT_EQ(d.visibility, a.visibility);
}

TEST(RoundTrip, LightArchiveIsBitExactAndRewritesIdentically) {
  const LightArchive a = testing::synthetic_light();
  const std::vector<uint8_t> bytes = light_archive_bytes(a);
  const LightArchive b = ArchiveReader::from_bytes(bytes).read_light();
  EXPECT_EQ(b.basis, a.basis);
  EXPECT_EQ(b.intensity, a.intensity);
  EXPECT_EQ(b.rotation_deg, a.rotation_deg);
  EXPECT_EQ(b.table, a.table);
  EXPECT_EQ(b.prefiltered, a.prefiltered);
  EXPECT_EQ(b.bake_info, a.bake_info);
  EXPECT_EQ(light_archive_bytes(b), bytes);
}

TEST(RoundTrip, EveryEncodingLayoutAndBandSplit) {
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    for (const std::vector<int>& edges : {std::vector<int>{0, 3}, std::vector<int>{0, 1, 3}}) {
      testing::SyntheticOptions o;
      o.encoding = e;
      o.band_edges = edges;
      o.atlas_size = 8;
      const ObjectArchive a = testing::synthetic_object(o);
      WriteOptions w;
      w.lossless = (e != Encoding::kSnorm8);  // both with and without the lossless stage
      const std::vector<uint8_t> bytes = object_archive_bytes(a, w);
      const ObjectArchive b = ArchiveReader::from_bytes(bytes).read_object();
      EXPECT_EQ(b.visibility, a.visibility) << encoding_name(e);
      EXPECT_EQ(b.lobes, a.lobes) << encoding_name(e);
      EXPECT_EQ(object_archive_bytes(b, w), bytes);
    }
  }
}

TEST(RoundTrip, ThePapersDenseLevelOneSetting) {
  // Level 1, dense: 80 coefficients per texel (20 roots + 20 nodes x 3).
  testing::SyntheticOptions o;
  o.level = 1;
  o.atlas_size = 8;
  ObjectArchive a = testing::synthetic_object(o);
  for (VisibilityTexture& v : a.visibility) {
    std::vector<basis::SparseWaveletsF> items;
    for (uint32_t i = 0; i < v.coefficients.item_count; ++i)
      items.push_back(v.coefficients.decode(i));
    v.coefficients = encode_set(1, items, Encoding::kSnorm16, std::vector<int>{0, 1}, true);
    ASSERT_EQ(v.coefficients.bands[0].codes.size(), v.coefficients.item_count * 60u * 2u);
  }
  const ObjectArchive b = ArchiveReader::from_bytes(object_archive_bytes(a)).read_object();
  EXPECT_EQ(b.visibility, a.visibility);
}

TEST(RoundTrip, AnArchiveWithoutGeometry) {
  ObjectArchive a;
  a.basis = BasisId::current(2);
  const ObjectArchive b = ArchiveReader::from_bytes(object_archive_bytes(a)).read_object();
  EXPECT_EQ(b.basis, a.basis);
  EXPECT_TRUE(b.primitives.empty());
}

TEST(Determinism, SameInputSameBytes) {
  const std::vector<uint8_t> x = object_archive_bytes(testing::synthetic_object());
  const std::vector<uint8_t> y = object_archive_bytes(testing::synthetic_object());
  EXPECT_EQ(x, y);
  testing::SyntheticOptions other;
  other.seed = 2;
  EXPECT_NE(object_archive_bytes(testing::synthetic_object(other)), x);
  EXPECT_EQ(light_archive_bytes(testing::synthetic_light()),
            light_archive_bytes(testing::synthetic_light()));
  // The lossless stage changes the bytes, never the data.
  WriteOptions raw;
  raw.lossless = false;
  const std::vector<uint8_t> r = object_archive_bytes(testing::synthetic_object(), raw);
  EXPECT_GT(r.size(), x.size());
  EXPECT_EQ(ArchiveReader::from_bytes(r).read_object().visibility,
            ArchiveReader::from_bytes(x).read_object().visibility);
}

TEST(RoundTrip, FileOnDiskReadsBack) {
  testing::ScratchDir dir("round_trip_file");
  const ObjectArchive a = testing::synthetic_object();
  const ArchiveStats stats = write_object_archive(dir / "a.glb", a);
  EXPECT_EQ(std::filesystem::file_size(dir / "a.glb"), stats.file_bytes);
  EXPECT_EQ(testing::read_bytes(dir / "a.glb"), object_archive_bytes(a));
  expect_same_object(a, read_object_archive(dir / "a.glb"), {});
  write_light_archive(dir / "l.glb", testing::synthetic_light());
  EXPECT_EQ(read_light_archive(dir / "l.glb").table, testing::synthetic_light().table);
  EXPECT_EQ(stats.parts.front().part, "json");
  uint64_t sum = 0;
  for (const PartSize& p : stats.parts) sum += p.stored_bytes;
  EXPECT_LE(sum, stats.file_bytes);
  EXPECT_GE(sum + 64 * stats.parts.size() * 8, stats.file_bytes);
}

TEST(Versioning, NewerMinorIsReadAndUnknownPropertiesIgnored) {
  const std::vector<uint8_t> bytes = object_archive_bytes(testing::synthetic_object());
  nlohmann::json j = testing::glb_json(bytes);
  auto& ext = j["extensions"][kExtensionName];
  ext["version"] = "1.7";
  ext["futureFeature"] = {{"anything", 1}};
  ext["coefficientSets"][0]["futureHint"] = "fast";
  j["materials"][0]["extensions"][kExtensionName]["sheen"] = 0.5;
  const ArchiveReader r = ArchiveReader::from_bytes(testing::with_json(bytes, j));
  EXPECT_EQ(r.version_major(), 1);
  EXPECT_EQ(r.version_minor(), 7);
  const ObjectArchive b = r.read_object();
  EXPECT_EQ(b.visibility, testing::synthetic_object().visibility);
  EXPECT_EQ(b.version_minor, 7);
}

TEST(Versioning, NewerMajorIsRefusedNamingBothVersions) {
  const std::vector<uint8_t> bytes = object_archive_bytes(testing::synthetic_object());
  nlohmann::json j = testing::glb_json(bytes);
  j["extensions"][kExtensionName]["version"] = "2.3";
  j["extensions"][kExtensionName]["basis"] = "a different structure a 2.x reader would know";
  try {
    ArchiveReader::from_bytes(testing::with_json(bytes, j), "future.glb");
    FAIL() << "a 2.x archive was accepted";
  } catch (const ArchiveError& e) {
    EXPECT_EQ(e.code(), "TRL_VERSION_UNSUPPORTED");
    const std::string what = e.what();
    EXPECT_NE(what.find("2.3"), std::string::npos) << what;
    // This reader's version (1.1 since the prefiltered scale, issue 7).
    EXPECT_NE(what.find(std::to_string(kFormatMajor) + "." + std::to_string(kFormatMinor)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("future.glb"), std::string::npos) << what;
    EXPECT_EQ(e.finding().pointer, "/extensions/TRILLIUM_prt_relighting/version");
  }
}

TEST(Reader, RefusesTheOtherKind) {
  const ArchiveReader r =
      ArchiveReader::from_bytes(light_archive_bytes(testing::synthetic_light()));
  EXPECT_EQ(r.kind(), ArchiveKind::kLight);
  try {
    r.read_object();
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_EQ(e.code(), "TRL_KIND_MISMATCH");
  }
}

TEST(Writer, RefusesAnInconsistentArchiveNamingTheProblem) {
  ObjectArchive a = testing::synthetic_object();
  a.materials[0].lobes.push_back(7);  // no such lobe
  a.materials[0].lobe_weights.push_back({1, 1, 1});
  try {
    object_archive_bytes(a);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("TRL_REFERENCE"), std::string::npos) << what;
    EXPECT_NE(what.find("/materials/0/extensions/TRILLIUM_prt_relighting/lobes/2"),
              std::string::npos)
        << what;
  }
  ObjectArchive b = testing::synthetic_object();
  b.visibility[0].coverage[0] ^= 1;  // one texel more or less than the set has items
  EXPECT_THROW(object_archive_bytes(b), std::invalid_argument);
  ObjectArchive c = testing::synthetic_object();
  c.basis.area_checksum ^= 1;
  EXPECT_THROW(object_archive_bytes(c), std::invalid_argument);
  ObjectArchive d = testing::synthetic_object();
  d.primitives[0].normals.pop_back();
  EXPECT_THROW(object_archive_bytes(d), std::invalid_argument);
}

// Since 1.3 a weight texture may lie over the material's texcoords (any size; the primitives that
// use it must have TEXCOORD_0). The atlas, the default, writes no property, so such archives keep
// their bytes.
TEST(RoundTrip, WeightTextureOverTheMaterialCoordinates) {
  const ObjectArchive plain = testing::synthetic_object();
  const nlohmann::json pj = testing::glb_json(object_archive_bytes(plain));
  EXPECT_FALSE(pj["extensions"][kExtensionName]["weightTextures"][0].contains("coordinates"));

  ObjectArchive a = plain;
  WeightTexture& w = a.weights[0];
  w.coordinates = WeightCoordinates::kMaterial;
  w.width = 3;  // not the atlas's size: the weights follow the material's texture
  w.height = 2;
  w.texels.resize(size_t(w.lobe_count) * w.width * w.height * 4);
  // The ground, which uses it, has no TEXCOORD_0 yet.
  ASSERT_TRUE(a.primitives[1].uv0.empty());
  try {
    object_archive_bytes(a);
    FAIL() << "a material-coordinates weight texture on a primitive without TEXCOORD_0";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("TRL_REFERENCE"), std::string::npos) << what;
    EXPECT_NE(what.find("TEXCOORD_0"), std::string::npos) << what;
  }
  for (const glm::vec3& p : a.primitives[1].positions) a.primitives[1].uv0.push_back({p.x, p.z});
  const std::vector<uint8_t> bytes = object_archive_bytes(a);
  const nlohmann::json j = testing::glb_json(bytes);
  EXPECT_EQ(j["extensions"][kExtensionName]["weightTextures"][0]["coordinates"], "material");
  const ObjectArchive b = ArchiveReader::from_bytes(bytes).read_object();
  EXPECT_EQ(b.weights, a.weights);
  EXPECT_EQ(b.weights[0].coordinates, WeightCoordinates::kMaterial);
  EXPECT_EQ(object_archive_bytes(b), bytes);
  // An unknown value is the schema's to refuse.
  nlohmann::json bad = j;
  bad["extensions"][kExtensionName]["weightTextures"][0]["coordinates"] = "uv1";
  EXPECT_THROW(ArchiveReader::from_bytes(testing::with_json(bytes, bad)).read_object(),
               ArchiveError);
}

}  // namespace
}  // namespace trillium::format
