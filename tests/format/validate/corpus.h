// The damaged-archive corpus: variants of valid archives, each with the finding it must produce.
// Shared by the corpus test and the fuzzer's seed generator.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "format/container/diagnostics.h"
#include "format/container/limits.h"
#include "tests/format/container/synthetic_archive.h"

namespace trillium::testing {

struct Variant {
  std::string name;
  std::vector<uint8_t> bytes;
  std::string code;  // a finding that must be reported
  format::Severity severity = format::Severity::kError;
  std::vector<uint8_t> light;  // when set: validated together with this light archive
  // When set: the validator and the reader run with this resource budget instead of the default.
  std::optional<format::ResourceBudget> budget;
};

// Builds the corpus from synthetic archives of the given options (deterministic; the level must
// be at least 3, so the sets have three bands).
std::vector<Variant> damaged_corpus(const SyntheticOptions& base = {});
// The --max-* flags of trillium-validate and trillium-player for a variant's budget ("" when it
// has none); the host and GPU parts only with `runtime`.
std::string budget_flags(const Variant& v, bool runtime);
// Runs `command` with its address space limited to `address_space` bytes (setrlimit RLIMIT_AS,
// through the shell's ulimit -v) and killed after `seconds`: the exit status (124 on the time
// limit, -1 when killed by a signal) and the output, stderr included.
struct LimitedRun {
  int status = -1;
  std::string out;
};
LimitedRun run_limited(const std::string& command, uint64_t address_space, int seconds);

// Truncations of a valid object archive at `count` offsets spread over the file.
std::vector<Variant> truncations(size_t count);

}  // namespace trillium::testing
