// libFuzzer target for the archive reader and the validator (clang, ASan + UBSan).
//
// Every input goes through the validator with checksum verification off, so mutated bytes reach
// the JSON parser, the schema checker, the zstd decoder and the data checks behind the
// checksums (Draco payloads stay checksum-verified: libdraco 1.5.5 needs seconds for some
// corrupt payloads, which would starve the run; format/spec/README.md, "Security"); then through
// the public reader (its own paths: the streaming band reads and a light archive's assembly; an
// object's geometry is the validator's load_primitive again, and libdraco dominates the time, so
// the reader does not decode it a second time). The only outcome a bad input may have is findings
// (the validator never throws) or an ArchiveError (the reader); any other exception escapes, and
// libFuzzer reports it as a crash, as it does sanitizer reports and leaks.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "format/container/archive_io.h"
#include "format/validate/validator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trillium;
  const std::span<const uint8_t> bytes(data, size);
  validate::Options options;
  options.max_findings = 64;
  options.verify_checksums = false;
  (void)validate::validate_bytes(bytes, "fuzz.glb", options);
  try {
    format::ReadOptions read;
    read.verify_checksums = false;
    const format::ArchiveReader r = format::ArchiveReader::from_bytes(
        std::vector<uint8_t>(data, data + size), "fuzz.glb", read);
    if (r.kind() == format::ArchiveKind::kLight) (void)r.read_light(0);
    for (size_t s = 0; s < r.set_count(); ++s) {
      for (int b = 0; b < r.set_layout(s).band_count(); ++b) (void)r.read_band(s, b);
    }
  } catch (const format::ArchiveError&) {
  }
  return 0;
}
