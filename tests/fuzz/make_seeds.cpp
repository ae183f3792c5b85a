// trillium-fuzz-seeds DIR: writes the fuzzer's seed corpus: small valid object and light
// archives (levels 1 and 2, tiny atlases, every encoding) and a few damaged variants.
#include <cstdio>
#include <filesystem>
#include <string>

#include "format/container/archive_io.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/validate/corpus.h"

namespace {

void save(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "trillium-fuzz-seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace trillium;
  if (argc != 2) {
    std::fprintf(stderr, "usage: trillium-fuzz-seeds DIR\n");
    return 1;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  int n = 0;
  auto put = [&](const std::string& name, const std::vector<uint8_t>& bytes) {
    save(dir / (std::to_string(n++) + "_" + name + ".glb"), bytes);
  };
  for (int level : {1, 2}) {
    for (format::Encoding e : {format::Encoding::kSnorm16, format::Encoding::kFloat16,
                               format::Encoding::kSnorm8, format::Encoding::kFloat32}) {
      testing::SyntheticOptions o;
      o.level = level;
      o.atlas_size = 4;
      o.keep = 4;
      o.encoding = e;
      format::WriteOptions w;
      w.lossless = e != format::Encoding::kFloat32;
      put("object_l" + std::to_string(level) + "_" + std::string(format::encoding_name(e)),
          format::object_archive_bytes(testing::synthetic_object(o), w));
    }
    put("light_l" + std::to_string(level),
        format::light_archive_bytes(testing::synthetic_light(level)));
  }
  // Damaged small archives, so the mutations start near every kind of error path.
  testing::SyntheticOptions small;
  small.atlas_size = 6;
  small.keep = 24;
  const std::vector<testing::Variant> corpus = testing::damaged_corpus(small);
  for (size_t i = 0; i < corpus.size(); i += 4) put("damaged", corpus[i].bytes);
  std::printf("%d seeds in %s\n", n, dir.c_str());
  return 0;
}
