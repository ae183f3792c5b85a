// Test harness of the extremes suite (issue 7): small scenes written into a temporary folder,
// the built tools run on them (bake, light, reference, validate), the runtime image computed by
// the CPU evaluator (the GL renderer's arithmetic, runtime/cpu/evaluator.h; no GL context, so
// the suite runs anywhere), and the two compared with pipeline/metrics.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "format/image/image.h"
#include "pipeline/metrics/metrics.h"
#include "runtime/scene/shading_options.h"
#include "tests/support/files.h"

namespace trillium::extremes {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command line; the executable names "trillium" and "trillium-validate" are the
// built ones (TRILLIUM_BINARY_DIR/bin).
Result run(const std::string& command);
std::string tool(const std::string& name);  // full path of a built executable

// A fresh, empty folder for one test under the system temporary directory, removed by the
// destructor (kept with TRILLIUM_KEEP_TEMP set).
class TempDir : public testing::ScratchDir {
 public:
  explicit TempDir(const std::string& name);
};

void write_text(const fs::path& file, const std::string& text);

// An upward quad of half size h at y = 0 (OBJ, with texcoords and normals unless told not to).
std::string quad_obj(double h, bool texcoords = true, bool normals = true);
// A box of half size h standing on y = 0, faceted (24 vertices through per-face normals).
std::string box_obj(double h);

// A scene JSON: meshes as "file|material|scale", a material block, camera, image and
// environment given as JSON text.
struct SceneSpec {
  std::vector<std::string> meshes;  // "file|material|scale"
  std::string materials = R"({"white": {"type": "lambert", "albedo": [1, 1, 1]}})";
  std::string camera = R"({"position": [0, 2.5, 2.5], "target": [0, 0, 0], "fov_y_deg": 40})";
  int width = 32, height = 32;
  std::string environment = R"({"constant": [1, 1, 1]})";
};
void write_scene(const fs::path& file, const SceneSpec& s);

// The runtime's image (CPU evaluator, background black) of an object and a light archive for
// the scene file's camera, size, environment rotation and intensity, at ssaa x ssaa samples a
// pixel.
image::Image render_runtime(const fs::path& object, const fs::path& light, const fs::path& scene,
                            runtime::ShadingMode mode = runtime::ShadingMode::kWaveletLookup,
                            int ssaa = 1);

// bake, light and reference through the tools (each must succeed), then the runtime image.
struct Outcome {
  image::Image runtime, reference;
  metrics::Report report;  // runtime against reference, covered pixels
};
Outcome bake_light_compare(const TempDir& dir, const fs::path& scene, const std::string& bake_args,
                           const std::string& light_args, int spp, int ssaa = 1);

bool all_finite(const image::Image& img);
// Mean of channel c over the pixels whose alpha is 1 (fully covered).
double covered_mean(const image::Image& img, int c = 0);
std::string describe(const metrics::Report& r);  // "relmse .., mean ratio .., psnr .. dB"

}  // namespace trillium::extremes
