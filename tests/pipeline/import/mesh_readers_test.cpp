// OFF, PLY and OBJ: the CGAL meshes the project uses (and their header variants), the golden
// binary PLYs, every PLY encoding, OBJ references, and the errors with their places.
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>

#include "tests/pipeline/import/import_test_util.h"

namespace trillium::pipeline {
namespace {

using Readers = testing::Scratch;
using testing::error_of;

// Element counts announced by a PLY header, read here independently of the reader.
std::pair<size_t, size_t> ply_header_counts(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  size_t v = 0, f = 0;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    std::istringstream s(line);
    std::string a, b;
    size_t n = 0;
    s >> a >> b >> n;
    if (a == "element" && b == "vertex") v = n;
    if (a == "element" && b == "face") f = n;
  }
  return {v, f};
}

TEST_F(Readers, CgalBunnyOff) {
  const TriangleMesh m = read_mesh_file(cgal_mesh("bunny00.off"));
  EXPECT_EQ(m.positions.size(), 37706u);  // the header: "37706 75408 0"
  EXPECT_EQ(m.triangles.size(), 75408u);
  EXPECT_TRUE(m.normals.empty());
  EXPECT_FALSE(m.quads_source);
  EXPECT_TRUE(m.source_face.empty());
  EXPECT_NEAR(m.positions[0].x, -0.167662f, 1e-6);  // first vertex line
  EXPECT_NEAR(m.positions[0].z, -0.0732205f, 1e-7);
}

TEST_F(Readers, OffQuadsPolygonsColoursAndComments) {
  // cube_quad.off: 8 vertices, 6 quads -> 12 triangles, two per quad.
  TriangleMesh m = read_mesh_file(cgal_mesh("cube_quad.off"));
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.quads_source);
  ASSERT_EQ(m.source_face.size(), 12u);
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(m.source_face[t], t / 2);
  // cube_poly.off: comment lines, 2 triangles and 5 quads.
  m = read_mesh_file(cgal_mesh("cube_poly.off"));
  EXPECT_EQ(m.triangles.size(), 2u + 5u * 2u);
  EXPECT_TRUE(m.quads_source);
  EXPECT_EQ(m.source_face.back(), 6u);
  // mesh_with_colors.off: COFF after two comment lines, per-vertex and per-face colours, inline
  // comments, and a pentagon (5 1 3 4 5 7), fanned from its first vertex.
  m = read_mesh_file(cgal_mesh("mesh_with_colors.off"));
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 3u + 3u);
  EXPECT_EQ(m.triangles[3], glm::uvec3(1, 3, 4));
  EXPECT_EQ(m.triangles[5], glm::uvec3(1, 5, 7));
  EXPECT_EQ(m.positions[3], glm::vec3(1, 0, 0));
  // COFF with RGBA colours: cactus.off (620 vertices, 1236 faces).
  m = read_mesh_file(cgal_mesh("cactus.off"));
  EXPECT_EQ(m.positions.size(), 620u);
  EXPECT_EQ(m.triangles.size(), 1236u);
}

TEST_F(Readers, OffNormalsTextureAndHeaderOnOneLine) {
  const auto f = write("n.off",
                       "NOFF 3 1 0\n"
                       "0 0 0  0 0 1\n1 0 0  0 0 1\n0 1 0  0 0 1\n"
                       "3 0 1 2\n");
  TriangleMesh m = read_mesh_file(f);
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.normals[1], glm::vec3(0, 0, 1));
  const auto g = write("st.off",
                       "STCOFF\n3 1 0\n"
                       "0 0 0 1 0 0 1 0.25 0.5\n1 0 0 1 0 0 1 1 0\n0 1 0 1 0 0 1 0 1\n"
                       "3 0 1 2\n");
  m = read_mesh_file(g);
  ASSERT_EQ(m.uvs.size(), 3u);
  EXPECT_EQ(m.uvs[0], glm::vec2(0.25f, 0.5f));  // t up -> v down: 1 - 0.5
  EXPECT_EQ(m.uvs[2], glm::vec2(0.0f, 0.0f));
}

TEST_F(Readers, OffErrorsNameTheFaceOrVertex) {
  const auto f = write("bad.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 40000\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(f); }),
            f.string() + ": face 1: vertex index 40000 out of range (4 vertices)");
  const auto g = write("short.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(g); }),
            g.string() + ": face 1: unexpected end of file (2 faces announced)");
  const auto h = write("coord.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(h); }),
            h.string() + ": vertex 1 (line 4): expected 3 values, got 2");
  const auto e = write("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(e); }), e.string() + ": the mesh has no faces");
  const auto x = write("x.off", "PLY\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(x); }),
            x.string() + ": line 1: not an OFF file (header 'PLY')");
  const auto two = write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(two); }),
            two.string() + ": face 0: a face needs at least 3 vertices, got 2");
  EXPECT_EQ(error_of([&] { read_mesh_file(dir_ / "none.off"); }),
            (dir_ / "none.off").string() + ": file not found");
}

TEST_F(Readers, GoldenBinaryPlyWithNormals) {
  const std::filesystem::path golden =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden";
  for (const char* name : {"bunny-forest", "sphere-sun"}) {
    const std::filesystem::path f = golden / name / "mesh.ply";
    const auto [nv, nf] = ply_header_counts(f);
    const TriangleMesh m = read_mesh_file(f);
    EXPECT_EQ(m.positions.size(), nv) << name;
    EXPECT_EQ(m.triangles.size(), nf) << name;
    ASSERT_EQ(m.normals.size(), nv) << name;
    float lowest = 1e9f, highest = -1e9f;
    for (size_t i = 0; i < nv; ++i) {
      EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-3f) << name << " vertex " << i;
      lowest = std::min(lowest, m.positions[i].y);
      highest = std::max(highest, m.positions[i].y);
    }
    // Both objects stand on the ground (y = 0); the bunny is 1 m tall.
    EXPECT_NEAR(lowest, 0.0f, 0.02f) << name;
    if (std::string(name) == "bunny-forest") {
      EXPECT_NEAR(highest, 1.0f, 0.01f);
    }
  }
}

TEST_F(Readers, CgalAsciiPlyWithExtraElements) {
  // colored_tetra.ply: normals, colours, an int id per vertex, per-face properties after the
  // index list, and a trailing "edge" element.
  const TriangleMesh m = read_mesh_file(cgal_mesh("colored_tetra.ply"));
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 3, 1));
  EXPECT_EQ(m.normals[1], glm::vec3(-0.5f, -0.5f, 0.0f));
  EXPECT_EQ(m.positions[3], glm::vec3(1, 0, 0));
}

// A quad (two triangles) with uvs and an interleaved colour property, in each PLY encoding.
std::string make_ply(const std::string& format) {
  const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::string s =
      "ply\nformat " + format +
      " 1.0\ncomment test\nelement material 1\nproperty int id\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty uchar red\nproperty float z\n"
      "property float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  if (format == "ascii") {
    s += "7\n";
    for (int i = 0; i < 4; ++i) {
      s += std::to_string(pos[i][0]) + " " + std::to_string(pos[i][1]) + " 200 " +
           std::to_string(pos[i][2]) + " " + std::to_string(uv[i][0]) + " " +
           std::to_string(uv[i][1]) + "\n";
    }
    s += "4 0 1 2 3\n";
    return s;
  }
  const bool big = format == "binary_big_endian";
  auto put = [&](const void* p, size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big != (std::endian::native == std::endian::big)) std::reverse(b.begin(), b.end());
    s += b;
  };
  const int32_t id = 7;
  put(&id, 4);
  for (int i = 0; i < 4; ++i) {
    put(&pos[i][0], 4);
    put(&pos[i][1], 4);
    s.push_back(char(200));
    put(&pos[i][2], 4);
    put(&uv[i][0], 4);
    put(&uv[i][1], 4);
  }
  s.push_back(4);
  for (int32_t k = 0; k < 4; ++k) put(&k, 4);
  return s;
}

TEST_F(Readers, PlyAllEncodingsAgree) {
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    const TriangleMesh m = read_mesh_file(write(std::string(format) + ".ply", make_ply(format)));
    ASSERT_EQ(m.positions.size(), 4u) << format;
    EXPECT_EQ(m.positions[2], glm::vec3(1, 1, 0)) << format;
    ASSERT_EQ(m.uvs.size(), 4u) << format;
    EXPECT_EQ(m.uvs[3], glm::vec2(0, 0)) << format;  // v up -> down: 1 - 1
    EXPECT_EQ(m.uvs[1], glm::vec2(1, 1)) << format;
    EXPECT_TRUE(m.normals.empty());
    ASSERT_EQ(m.triangles.size(), 2u) << format;
    EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3)) << format;
    EXPECT_TRUE(m.quads_source);
  }
}

TEST_F(Readers, PlyErrorsNameTheByteOrLine) {
  std::string binary = make_ply("binary_little_endian");
  const auto cut = write("cut.ply", binary.substr(0, binary.size() - 6));
  const std::string msg = error_of([&] { read_mesh_file(cut); });
  const size_t header = binary.find("end_header\n") + 11;
  // The last index starts 4 bytes before the end; cutting 6 bytes stops inside the third.
  EXPECT_EQ(msg, cut.string() + ": byte " + std::to_string(header + 4 + 4 * 21 + 1 + 8) +
                     ": unexpected end of file in face 0");
  const auto type =
      write("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\nend_header\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(type); }),
            type.string() + ": line 4: unknown property type 'flot'");
  const auto idx =
      write("idx.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(idx); }),
            idx.string() + ": face 0: vertex index 3 out of range (3 vertices)");
}

TEST_F(Readers, ObjReferencesPolygonsAndNegativeIndices) {
  const auto f = write("m.obj",
                       "# a quad and a triangle\n"
                       "mtllib m.mtl\no thing\n"
                       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
                       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                       "vn 0 0 1\nvn 0 0 -1\n"
                       "usemtl red\ns 1\n"
                       "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                       "f -5/1/2 \\\n -4/2/2 -1/3/2\n"  // relative indices and a continued line
                       "f 1//1 2//1 5//1\n");
  const TriangleMesh m = read_mesh_file(f);
  // Distinct (v, vt, vn) triples: 4 from the quad, 3 from the triangle (normal 2), 1/0/1, 2/0/1,
  // 5/0/1 from the last face.
  EXPECT_EQ(m.positions.size(), 4u + 3u + 3u);
  ASSERT_EQ(m.triangles.size(), 2u + 1u + 1u);
  EXPECT_TRUE(m.quads_source);
  EXPECT_EQ(m.positions[m.triangles[2][2]], glm::vec3(0.5f, 0.5f, 1.0f));  // -1 is the last v
  EXPECT_EQ(m.normals[m.triangles[2][0]], glm::vec3(0, 0, -1));
  EXPECT_EQ(m.uvs[m.triangles[0][2]], glm::vec2(1, 0));  // vt 1 1 -> glTF (1, 0)
  const auto g = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(g); }),
            g.string() + ": face 1 (line 5): vertex index 4 out of range (3 vertices)");
  const auto h = write("vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
  EXPECT_EQ(
      error_of([&] { read_mesh_file(h); }),
      h.string() +
          ": face 0 (line 5): texture coordinate index 2 out of range (1 texture coordinates)");
  const auto e = write("e.obj", "v 0 0 0\n");
  EXPECT_EQ(error_of([&] { read_mesh_file(e); }), e.string() + ": the mesh has no faces");
}

}  // namespace
}  // namespace trillium::pipeline
