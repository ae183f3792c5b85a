// libFuzzer target for the player's load path (clang, ASan + UBSan): the bytes are read as an
// archive, paired with a small valid partner of the other kind and of the same basis level (an
// object gets a light, a light gets an object), and then go where trillium-player takes them:
// runtime::load_resident_scene (read_object, the streamed bands, the resident-scene build and
// its budget checks), the scene's default shading mode and one 16 x 16 CPU-evaluator frame of
// it, then one frame in each other mode the scene accepts.
//
// Checksums are off (Draco payloads keep theirs, as in fuzz_archive.cpp): a checksum proves
// nothing against a hostile writer, so the runtime must refuse bad data behind valid checksums
// by its own checks. The only outcomes a bad input may have are an ArchiveError (the reader) or
// a ResidentSceneError (the runtime); any other exception escapes and libFuzzer reports it, as it
// does sanitizer reports, leaks and timeouts.
//
// TRILLIUM_FUZZ_VERBOSE=1 prints how far each input got (for reading a corpus or a finding:
// `trillium_fuzz_player FILE...` runs the given inputs once).
//
// The budget is the default one with the host, GPU and decoded parts lowered to 256 MiB: the
// inputs are at most 256 KiB, and a budget is what keeps a small hostile file from allocating
// more (libFuzzer's -rss_limit_mb is the check that it does).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "format/container/archive_io.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/scene/render_frame.h"
#include "runtime/scene/resident_scene.h"
#include "tests/format/container/synthetic_archive.h"

namespace {

using namespace trillium;

constexpr int kMaxLevel = 3;  // partners exist for basis levels 1..kMaxLevel

struct Partners {
  std::vector<uint8_t> object[kMaxLevel + 1];
  std::vector<uint8_t> light[kMaxLevel + 1];
};

const bool kVerbose = std::getenv("TRILLIUM_FUZZ_VERBOSE") != nullptr;

void note(const char* what, const char* detail = "") {
  if (kVerbose) std::fprintf(stderr, "fuzz_player: %s%s\n", what, detail);
}

const Partners& partners() {
  static const Partners p = [] {
    Partners out;
    for (int level = 1; level <= kMaxLevel; ++level) {
      testing::SyntheticOptions o;
      o.level = level;
      o.atlas_size = 4;
      o.keep = 4;
      out.object[level] = format::object_archive_bytes(testing::synthetic_object(o));
      out.light[level] = format::light_archive_bytes(testing::synthetic_light(level));
    }
    return out;
  }();
  return p;
}

format::ResourceBudget fuzz_budget() {
  format::ResourceBudget b;
  b.decoded_bytes = b.host_bytes = b.gpu_bytes = uint64_t{256} << 20;
  return b;
}

format::ReadOptions read_options() {
  format::ReadOptions r;
  r.verify_checksums = false;
  r.budget = fuzz_budget();
  return r;
}

// One 16 x 16 frame in `mode`, or nothing where the scene cannot run it (a ResidentSceneError).
void render_frame(const cpu::CpuEvaluator& evaluator, runtime::ShadingOptions options,
                  runtime::ShadingMode mode) {
  options.mode = mode;
  if (mode == runtime::ShadingMode::kPaper) options.paper_level = evaluator.scene().level;
  try {
    runtime::check_shading_options(evaluator.scene(), options);
  } catch (const runtime::ResidentSceneError&) {
    return;
  }
  runtime::ImageSpec image;
  image.width = image.height = 16;
  image.camera = runtime::frame_bounds(evaluator.scene(), image.camera.fov_y_deg);
  (void)evaluator.render(options, image);
  note("rendered 16 x 16 in ", runtime::shading_mode_name(mode).data());
}

void load_and_render(std::vector<uint8_t> bytes) {
  const format::ReadOptions read = read_options();
  auto input = format::ArchiveReader::from_bytes(std::move(bytes), "fuzz.glb", read);
  const int level = input.basis().level;
  if (level < 1 || level > kMaxLevel) return;  // no partner: the reader alone was exercised
  const bool is_light = input.kind() == format::ArchiveKind::kLight;
  const Partners& p = partners();
  auto partner = format::ArchiveReader::from_bytes(is_light ? p.object[level] : p.light[level],
                                                   is_light ? "object.glb" : "light.glb", read);
  std::vector<format::ArchiveReader> lights;
  std::shared_ptr<format::ArchiveReader> object;
  if (is_light) {
    object = std::make_shared<format::ArchiveReader>(std::move(partner));
    lights.push_back(std::move(input));
  } else {
    object = std::make_shared<format::ArchiveReader>(std::move(input));
    lights.push_back(std::move(partner));
  }
  runtime::SceneOptions scene_options;
  scene_options.budget = fuzz_budget();
  runtime::ResidentScene scene =
      runtime::load_resident_scene(std::move(object), std::move(lights), scene_options, 1);
  note(is_light ? "light archive: resident scene built" : "object archive: resident scene built");
  const cpu::CpuEvaluator evaluator(scene);  // makes every band resident
  runtime::ShadingOptions options;
  const runtime::ShadingMode first = runtime::default_shading_mode(scene, 0);
  render_frame(evaluator, options, first);
  for (runtime::ShadingMode m : {runtime::ShadingMode::kPaper, runtime::ShadingMode::kWaveletLookup,
                                 runtime::ShadingMode::kWaveletTable}) {
    if (m != first) render_frame(evaluator, options, m);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)partners();  // built once, before the first input is timed
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    load_and_render(std::vector<uint8_t>(data, data + size));
  } catch (const format::ArchiveError& e) {
    note("refused by the reader: ", e.what());
  } catch (const runtime::ResidentSceneError& e) {
    note("refused by the runtime: ", e.what());
  }
  return 0;
}
