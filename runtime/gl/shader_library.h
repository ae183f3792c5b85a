// GLSL sources by file name, with `#include "x.glsl"` resolution and a line map back to files.
//
// The files of shaders/ (*.glsl and the shared C++/GLSL headers *.h) are embedded in the binary
// at build time (trillium_embed_glsl() in runtime/gl/CMakeLists.txt writes them into a
// generated .cpp), so programs run from any directory. Tests and tools can embed their own
// shader folders the same way and layer them over the built-in files (ShaderLibrary::add).
//
// Expansion of a main file (ShaderLibrary::expand):
//   - its `#version` line comes first (`#version 450 core` is inserted if it has none), then
//     one `#define NAME VALUE` line per requested define, then the rest of the file;
//   - a line `#include "name"` (nothing else on it but a trailing // comment) is replaced by the
//     named file, expanded the same way, where `name` is looked up in the library (one flat
//     namespace: the file names of shaders/). Each file is expanded at most once per program
//     (later includes of it are dropped), like #pragma once; so include guards are optional.
//     Includes are expanded textually whatever #if block they sit in, so keep them unconditional;
//     `#include <...>` lines (the C++ includes of a shared header, under #ifdef __cplusplus) are
//     left in place for the GLSL preprocessor, which skips them with their block;
//   - an included file must not have a #version line; a missing file, a #version in an
//     included file or an include cycle throws GlError naming "<file>:<line>".
// Every line of the result remembers its file and line, and translate_log() rewrites a
// driver's info log ("0:12(5): error: ..." for Mesa, "0(12) : error C1008: ..." for NVIDIA,
// "ERROR: 0:12: ..." elsewhere) into "<file>:<line>: <message>" lines.
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace trillium::gl {

struct ShaderFile {
  std::string_view name;  // file name, e.g. "triple_product.glsl"
  std::string_view text;
};

// shaders/*.glsl and shaders/*.h as they were at build time.
std::span<const ShaderFile> builtin_shader_files();

struct Define {
  std::string name;
  std::string value;  // may be empty
};

struct ExpandedSource {
  struct Line {
    int file = 0;  // index into files
    int line = 0;  // 1-based line in that file (0 for generated lines)
  };
  std::string main;                // the main file's name
  std::string text;                // what the driver compiles
  std::vector<std::string> files;  // [0] is the main file; "<defines>" names generated lines
  std::vector<Line> lines;         // by line of text, 0-based

  // "file.glsl:12" for 1-based line `n` of text; "<main>:?" past the end.
  std::string location(int n) const;
  // The driver's info log with every line reference mapped back to its file and line.
  std::string translate_log(std::string_view log) const;
};

class ShaderLibrary {
 public:
  ShaderLibrary() = default;
  // The embedded files of shaders/ (built once, shared).
  static const ShaderLibrary& builtin();

  // Adds or replaces files.
  void add(std::string name, std::string text);
  void add(std::span<const ShaderFile> files);

  bool contains(std::string_view name) const;
  // Throws GlError listing the known files when `name` is unknown.
  const std::string& source(std::string_view name) const;
  std::vector<std::string> names() const;

  ExpandedSource expand(std::string_view main, std::span<const Define> defines = {}) const;

 private:
  std::map<std::string, std::string, std::less<>> files_;
};

}  // namespace trillium::gl
