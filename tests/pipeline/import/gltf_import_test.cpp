// glTF import through import_scene: node hierarchies and instancing, both containers,
// interleaved, sparse and strip data, materials and textures, Draco (encoded here with the Draco
// encoder), and errors by glTF pointer.
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "format/container/draco_mesh.h"
#include "format/image/image.h"
#include "format/image/tonemap.h"
#include "tests/pipeline/import/gltf_test_util.h"
#include "tests/pipeline/import/import_test_util.h"

namespace trillium::pipeline {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::GltfBuilder;

class Gltf : public testing::Scratch {
 protected:
  LoadedScene load(const std::filesystem::path& f) { return import_scene(scene::load_scene(f)); }
};

// A unit quad in z = 0 (normal +Z, uvs), as mesh 0 of the builder.
void add_quad_mesh(GltfBuilder& b, int material = -1) {
  const int pos = b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
  const int nor = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
  const int uv = b.floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2", 2);
  const int idx = b.indices({0, 1, 2, 0, 2, 3});
  json prim = {{"attributes", {{"POSITION", pos}, {"NORMAL", nor}, {"TEXCOORD_0", uv}}},
               {"indices", idx}};
  if (material >= 0) prim["material"] = material;
  b.doc["meshes"].push_back({{"primitives", {prim}}});
}

TEST_F(Gltf, NodeHierarchyInstancingAndTransforms) {
  GltfBuilder b;
  add_quad_mesh(b);
  const double s = std::sqrt(0.5);
  // Node 0 translates (0, 0, 5) and holds node 1: scale 2, +90 degrees about X, the quad.
  // Node 2 instances the quad again without a transform.
  b.doc["nodes"] = {{{"translation", {0, 0, 5}}, {"children", {1}}},
                    {{"scale", {2, 2, 2}}, {"rotation", {s, 0, 0, s}}, {"mesh", 0}},
                    {{"mesh", 0}}};
  b.doc["scenes"] = {{{"nodes", {0, 2}}}};
  b.write_gltf(dir_ / "quad.gltf");
  const LoadedScene ls = load(dir_ / "quad.gltf");
  ASSERT_EQ(ls.meshes.size(), 2u);
  const TriangleMesh& m = ls.meshes[0];
  EXPECT_EQ(m.name, (dir_ / "quad.gltf").string() + "#node/1/mesh/0/primitive/0");
  ASSERT_EQ(m.positions.size(), 4u);
  // R_x(90) (x, y, 0) = (x, 0, y); then * 2 and + (0, 0, 5): corner (1, 1, 0) -> (2, 0, 7).
  EXPECT_LT(glm::length(m.positions[2] - glm::vec3(2, 0, 7)), 1e-6f);
  EXPECT_LT(glm::length(m.normals[0] - glm::vec3(0, -1, 0)), 1e-6f);
  EXPECT_EQ(m.uvs[1], glm::vec2(1, 1));  // glTF uvs are taken as they are
  EXPECT_LT(glm::length(ls.meshes[1].positions[2] - glm::vec3(1, 1, 0)), 1e-6f);
  // The winding stays counter-clockwise about the normals.
  for (const TriangleMesh& mesh : ls.meshes) {
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      EXPECT_GT(glm::dot(testing::face_normal(mesh, t), mesh.normals[mesh.triangles[t][0]]),
                0.999f);
    }
  }
  // Its own (default) material: glTF's base colour 1, metallic 1, roughness 1.
  ASSERT_EQ(ls.materials.size(), 1u);
  EXPECT_EQ(ls.materials[0].desc.type, scene::MaterialType::kMetallicRoughness);
  EXPECT_EQ(ls.materials[0].desc.metallic, 1.0);
  EXPECT_EQ(ls.materials[0].desc.roughness, 1.0);
  EXPECT_EQ(ls.report.entries.size(), 2u);
}

TEST_F(Gltf, MaterialsAndTextures) {
  // A 2x1 base colour texture (sRGB 8-bit PNG) and a metallic-roughness texture.
  image::Image tex(2, 1, 3);
  tex.data = {1.0f, 0.5f, 0.0f, 0.2f, 0.4f, 0.6f};
  image::write_png(dir_ / "bc.png", tex);
  image::write_png(dir_ / "mr.png", tex);
  GltfBuilder b;
  add_quad_mesh(b, 0);
  b.doc["images"] = {{{"uri", "bc.png"}}, {{"uri", "mr.png"}}};
  b.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
  b.doc["materials"] = {{{"name", "paint"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.25, 1.0, 1.0}},
                           {"metallicFactor", 0.2},
                           {"roughnessFactor", 0.7},
                           {"baseColorTexture", {{"index", 0}}},
                           {"metallicRoughnessTexture", {{"index", 1}}}}},
                         {"normalTexture", {{"index", 1}, {"scale", 0.5}}}}};
  b.doc["nodes"] = {{{"mesh", 0}}};
  b.write_gltf(dir_ / "paint.gltf");
  const LoadedScene ls = load(dir_ / "paint.gltf");
  ASSERT_EQ(ls.materials.size(), 1u);
  const ResolvedMaterial& m = ls.materials[0];
  EXPECT_EQ(m.desc.name, "paint");
  EXPECT_EQ(m.desc.base_color, glm::dvec3(0.5, 0.25, 1.0));
  EXPECT_EQ(m.desc.metallic, 0.2);
  EXPECT_EQ(m.desc.roughness, 0.7);
  EXPECT_EQ(m.desc.normal_scale, 0.5);
  EXPECT_EQ(m.desc.base_color_texture, dir_ / "bc.png");
  ASSERT_TRUE(m.base_color && m.metallic_roughness && m.normal);
  EXPECT_EQ(m.base_color->width, 2);
  // Base colour is decoded from sRGB; the others stay linear (alpha, added by TinyGLTF, is 1).
  const float stored = std::round(0.5f * 255) / 255;
  EXPECT_NEAR(m.base_color->at(0, 0, 1), image::srgb_to_linear(stored), 1e-6);
  EXPECT_NEAR(m.metallic_roughness->at(0, 0, 1), stored, 1e-6);
  EXPECT_NEAR(m.normal->at(1, 0, 2), std::round(0.6f * 255) / 255, 1e-6);
  EXPECT_TRUE(m.spatially_varying());
  // A normal map without TANGENT: tangents are generated, along +u, bitangent up the image.
  const TriangleMesh& mesh = ls.meshes[0];
  ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
  for (size_t i = 0; i < mesh.tangents.size(); ++i) {
    const glm::vec4 t = mesh.tangents[i];
    EXPECT_LT(glm::length(glm::vec3(t) - glm::vec3(1, 0, 0)), 1e-5f);
    // v decreases along +y (uv (0, 1) at y = 0), so "up the image" is +y.
    EXPECT_LT(glm::length(glm::cross(mesh.normals[i], glm::vec3(t)) * t.w - glm::vec3(0, 1, 0)),
              1e-5f);
  }
}

TEST_F(Gltf, GlbInterleavedSparseAndStrips) {
  GltfBuilder b;
  // Interleaved position + normal, stride 24; a sparse accessor moves vertex 2 to (3, 3, 0).
  const float inter[] = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
  const int v = b.view(inter, sizeof(inter), 24);
  const int pos = b.accessor(v, testing::kFloat, 4, "VEC3", 0);
  const int nor = b.accessor(v, testing::kFloat, 4, "VEC3", 12);
  const uint16_t sparse_idx[] = {2};
  const float sparse_val[] = {3, 3, 0};
  const int si = b.view(sparse_idx, 2);
  const int sv = b.view(sparse_val, 12);
  b.doc["accessors"][pos]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", si}, {"componentType", testing::kUnsignedShort}}},
      {"values", {{"bufferView", sv}}}};
  // A strip 0 1 3 2: triangles (0 1 3) and (1 2 3) after the winding flip of odd triangles.
  const int strip = b.indices({0, 1, 3, 2});
  b.doc["meshes"] = {
      {{"primitives",
        {{{"attributes", {{"POSITION", pos}, {"NORMAL", nor}}}, {"indices", strip}, {"mode", 5}},
         {{"attributes", {{"POSITION", pos}}}, {"mode", 0}}}}}};  // points: skipped
  b.doc["nodes"] = {{{"mesh", 0}}};
  b.write_glb(dir_ / "strip.glb");
  const LoadedScene ls = load(dir_ / "strip.glb");
  ASSERT_EQ(ls.meshes.size(), 1u);
  const TriangleMesh& m = ls.meshes[0];
  EXPECT_EQ(m.positions[2], glm::vec3(3, 3, 0));
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 3));
  EXPECT_EQ(m.triangles[1], glm::uvec3(1, 2, 3));
  for (size_t t = 0; t < 2; ++t) EXPECT_GT(testing::face_normal(m, t).z, 0.99f);
}

// Encodes (positions, normals, uvs) with the Draco encoder and returns the glTF primitive.
json draco_primitive(GltfBuilder& b, const std::vector<glm::vec3>& pos,
                     const std::vector<glm::vec3>& nor, const std::vector<glm::vec2>& uv,
                     const std::vector<glm::uvec3>& tris) {
  auto flat = [](const auto& v, size_t k) {
    std::vector<float> out;
    for (const auto& x : v) {
      for (size_t i = 0; i < k; ++i) out.push_back(x[int(i)]);
    }
    return out;
  };
  std::vector<uint32_t> idx;
  for (const glm::uvec3& t : tris) idx.insert(idx.end(), {t[0], t[1], t[2]});
  format::draco_mesh::Encoded enc;
  std::string error;
  EXPECT_TRUE(
      format::draco_mesh::encode(flat(pos, 3), flat(nor, 3), flat(uv, 2), idx, 16, &enc, &error))
      << error;
  // The accessors describe the decoded data, so their counts come from decoding it.
  format::draco_mesh::Mesh decoded;
  EXPECT_TRUE(format::draco_mesh::decode(enc.bytes.data(), enc.bytes.size(), &decoded, &error))
      << error;
  const int view = b.view(enc.bytes.data(), enc.bytes.size());
  json attrs = {{"POSITION", b.accessor(-1, testing::kFloat, decoded.points, "VEC3")}};
  json ids = {{"POSITION", enc.position_id}};
  if (enc.normal_id >= 0) {
    attrs["NORMAL"] = b.accessor(-1, testing::kFloat, decoded.points, "VEC3");
    ids["NORMAL"] = enc.normal_id;
  }
  if (enc.uv_id >= 0) {
    attrs["TEXCOORD_0"] = b.accessor(-1, testing::kFloat, decoded.points, "VEC2");
    ids["TEXCOORD_0"] = enc.uv_id;
  }
  b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  return {{"attributes", attrs},
          {"indices", b.accessor(-1, testing::kUnsignedInt, decoded.indices.size(), "SCALAR")},
          {"extensions",
           {{"KHR_draco_mesh_compression", {{"bufferView", view}, {"attributes", ids}}}}}};
}

TEST_F(Gltf, DracoQuadWithAllAttributes) {
  GltfBuilder b;
  const std::vector<glm::vec3> pos = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<glm::vec3> nor(4, glm::vec3(0, 0, 1));
  const std::vector<glm::vec2> uv = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  b.doc["meshes"] = {{{"primitives", {draco_primitive(b, pos, nor, uv, {{0, 1, 2}, {0, 2, 3}})}}}};
  b.doc["nodes"] = {{{"mesh", 0}, {"translation", {0, 2, 0}}}};
  b.write_glb(dir_ / "draco.glb");
  const LoadedScene ls = load(dir_ / "draco.glb");
  ASSERT_EQ(ls.meshes.size(), 1u);
  const TriangleMesh& m = ls.meshes[0];
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 2u);
  ASSERT_EQ(m.uvs.size(), 4u);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    // Find the source corner: positions are exact up to 16-bit quantisation of a unit box.
    size_t k = 0;
    while (k < 4 && glm::length(m.positions[i] - (pos[k] + glm::vec3(0, 2, 0))) > 1e-4f) ++k;
    ASSERT_LT(k, 4u) << i;
    EXPECT_LT(glm::length(m.uvs[i] - uv[k]), 1e-3f);
    EXPECT_LT(glm::length(m.normals[i] - nor[k]), 1e-3f);
  }
  for (size_t t = 0; t < 2; ++t) EXPECT_GT(testing::face_normal(m, t).z, 0.99f);
}

TEST_F(Gltf, DracoBunnyMatchesTheOffImport) {
  const TriangleMesh off = read_mesh_file(cgal_mesh("bunny00.off"));
  GltfBuilder b;
  b.doc["meshes"] = {{{"primitives", {draco_primitive(b, off.positions, {}, {}, off.triangles)}}}};
  b.doc["nodes"] = {{{"mesh", 0}}};
  b.write_gltf(dir_ / "bunny.gltf");
  const LoadedScene ls = load(dir_ / "bunny.gltf");
  ASSERT_EQ(ls.meshes.size(), 1u);
  TriangleMesh welded = off;
  ImportReport::Entry e;
  clean_mesh(welded, e);
  EXPECT_EQ(ls.meshes[0].triangles.size(), welded.triangles.size());
  EXPECT_EQ(ls.meshes[0].positions.size(), welded.positions.size());
  glm::vec3 lo_a(1e9f), hi_a(-1e9f), lo_b(1e9f), hi_b(-1e9f);
  for (const glm::vec3& p : ls.meshes[0].positions)
    lo_a = glm::min(lo_a, p), hi_a = glm::max(hi_a, p);
  for (const glm::vec3& p : welded.positions) lo_b = glm::min(lo_b, p), hi_b = glm::max(hi_b, p);
  // 16-bit quantisation of a box about 0.3 wide: steps of 5e-6.
  EXPECT_LT(glm::length(lo_a - lo_b) + glm::length(hi_a - hi_b), 2e-5f);
}

TEST_F(Gltf, ErrorsNameTheGltfPointer) {
  GltfBuilder b;
  add_quad_mesh(b);
  b.doc["nodes"] = {{{"mesh", 0}}};
  json bad = b.doc;
  bad["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 9;
  GltfBuilder c = b;
  c.doc = bad;
  c.write_gltf(dir_ / "a.gltf");
  EXPECT_EQ(error_of([&] { load(dir_ / "a.gltf"); }),
            (dir_ / "a.gltf").string() +
                ": /meshes/0/primitives/0/attributes/POSITION: accessor index 9 out of "
                "range (4 accessors)");
  c.doc = b.doc;
  c.doc["materials"] = {
      {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}}};
  c.doc["meshes"][0]["primitives"][0]["material"] = 0;
  c.doc["textures"] = {{{"source", 0}}};
  image::write_png(dir_ / "t.png", image::Image(1, 1, 3));
  c.doc["images"] = {{{"uri", "t.png"}}};
  c.write_gltf(dir_ / "b.gltf");
  EXPECT_EQ(error_of([&] { load(dir_ / "b.gltf"); }),
            (dir_ / "b.gltf").string() +
                ": /materials/0/pbrMetallicRoughness/baseColorTexture/texCoord: TEXCOORD_1: only "
                "TEXCOORD_0 is "
                "supported");
  c.doc = b.doc;
  c.doc["meshes"][0]["primitives"][0]["mode"] = 1;  // lines only
  c.write_gltf(dir_ / "c.gltf");
  EXPECT_EQ(
      error_of([&] { load(dir_ / "c.gltf"); }),
      (dir_ / "c.gltf").string() + ": the mesh is empty: the scene has no triangle primitives");
  c.doc = b.doc;
  c.doc["accessors"][0]["count"] = 40;  // more than the buffer view holds
  c.write_gltf(dir_ / "d.gltf");
  EXPECT_EQ(error_of([&] { load(dir_ / "d.gltf"); }),
            (dir_ / "d.gltf").string() +
                ": /accessors/0: 40 elements of 12 bytes (stride 12) from byte 0 exceed the "
                "buffer view's 48 bytes");
  c.doc = b.doc;
  c.doc["extensionsRequired"] = {"KHR_mesh_quantization_x"};
  c.write_gltf(dir_ / "e.gltf");
  EXPECT_EQ(error_of([&] { load(dir_ / "e.gltf"); }),
            (dir_ / "e.gltf").string() +
                ": /extensionsRequired: required extension KHR_mesh_quantization_x is not "
                "supported");
}

}  // namespace
}  // namespace trillium::pipeline
