// Shared by the import tests: a scratch folder, file writing, error capture, CGAL's meshes.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/import/scene_import.h"
#include "tests/support/scratch_test.h"

namespace trillium::pipeline::testing {

class Scratch : public trillium::testing::ScratchTest {
 protected:
  Scratch()
      : ScratchTest(
            "trillium_import_" +
            std::string(
                ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) +
            "_") {}
  // data/meshes/<name> from libcgal-dev's data archive (a Debian package of the build). The
  // meshes the tests use are extracted once per process (the archive is read whole each time),
  // into a folder of the process's own, since ctest runs tests in parallel processes.
  static std::filesystem::path cgal_mesh(const std::string& name) {
    struct Extracted {
      std::filesystem::path dir;
      Extracted() {
        const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) /
                                        ("trillium_import_cgal_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::string cmd = "tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C '" + d.string() + "'";
        for (const char* m : {"bunny00.off", "cube_quad.off", "cube_poly.off",
                              "mesh_with_colors.off", "cactus.off", "colored_tetra.ply"}) {
          cmd += std::string(" data/meshes/") + m;
        }
        EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
        dir = d;
      }
      ~Extracted() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    };
    static const Extracted extracted;
    return extracted.dir / "data/meshes" / name;
  }
};

// The message of the SceneError that f throws, or "no error".
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "no error";
}

inline glm::vec3 face_normal(const TriangleMesh& m, size_t t) {
  const glm::uvec3 f = m.triangles[t];
  return glm::normalize(
      glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]));
}

}  // namespace trillium::pipeline::testing
