// Reads an object archive through the installed Trillium::format and validates it.
//   read_archive OBJECT.glb   ->  "primitives N level L errors E"
#include <cstdio>

#include "format/container/archive_io.h"
#include "format/validate/validator.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OBJECT.glb\n", argv[0]);
    return 2;
  }
  const trillium::format::ObjectArchive a = trillium::format::read_object_archive(argv[1]);
  const trillium::validate::FileReport r = trillium::validate::validate_file(argv[1]);
  std::printf("primitives %zu level %d errors %zu\n", a.primitives.size(), int(a.basis.level),
              r.errors);
  return r.errors == 0 ? 0 : 1;
}
