// Findings about an archive, shared by the reader (which throws on the first error) and the
// validator (which collects them all), in the manner of Khronos' glTF-Validator.
//
// A finding has a stable code ("TRL_GLB_TRUNCATED"), a severity, a place (a JSON pointer into the
// glTF JSON, a byte offset into the file, or both) and a message that says what was expected.
// Codes never change meaning; new checks get new codes. The table of every code is all_codes()
// (also listed in format/spec/README.md, "Validation codes").
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace trillium::format {

// Numbered as glTF-Validator numbers its severities.
enum class Severity : uint8_t { kError = 0, kWarning = 1, kInfo = 2, kHint = 3 };
std::string_view severity_name(Severity s);  // "error", "warning", "info", "hint"

struct CodeInfo {
  std::string_view code;
  Severity severity;         // default severity
  std::string_view summary;  // one line
};
// Every code, sorted by name.
std::span<const CodeInfo> all_codes();
// The entry of a code; throws std::logic_error for an unknown code (a programming error).
const CodeInfo& code_info(std::string_view code);

struct Finding {
  std::string code;
  Severity severity = Severity::kError;
  std::string pointer;             // JSON pointer ("" when the finding is about bytes only)
  std::optional<uint64_t> offset;  // byte offset in the file
  std::string message;
};

// "FILE: /pointer (byte N): message [CODE]"
std::string format_finding(std::string_view file, const Finding& f);

// An input error found by the reader: carries the finding; what() is format_finding().
class ArchiveError : public std::runtime_error {
 public:
  ArchiveError(std::string file, Finding finding);
  const std::string& file() const { return file_; }
  const Finding& finding() const { return finding_; }
  const std::string& code() const { return finding_.code; }

 private:
  std::string file_;
  Finding finding_;
};

// The sink every check reports to. In throwing mode (the reader) an error throws ArchiveError at
// once; in collecting mode (the validator) findings accumulate, at most max_findings of them
// (further ones are counted, not stored).
class Diagnostics {
 public:
  enum class Mode { kThrow, kCollect };
  Diagnostics(std::string file, Mode mode, size_t max_findings = 10000);

  // Reports with the code's default severity (or the given one).
  void report(std::string_view code, std::string pointer, std::string message,
              std::optional<uint64_t> offset = std::nullopt);
  void report(std::string_view code, Severity severity, std::string pointer, std::string message,
              std::optional<uint64_t> offset = std::nullopt);

  const std::string& file() const { return file_; }
  Mode mode() const { return mode_; }
  size_t error_count() const { return errors_; }
  size_t dropped_count() const { return dropped_; }
  const std::vector<Finding>& findings() const { return findings_; }

 private:
  std::string file_;
  Mode mode_;
  size_t max_findings_;
  size_t errors_ = 0, dropped_ = 0;
  std::vector<Finding> findings_;
};

// Appends a reference token to a JSON pointer, escaping '~' and '/' (RFC 6901).
std::string json_pointer(std::string_view base, std::string_view token);
std::string json_pointer(std::string_view base, uint64_t index);

}  // namespace trillium::format
