// `trillium generate`: inputs that need no download. Each generator writes either a folder (a
// scene: scene.json in the format of format/scene/README.md with the meshes, maps and textures it
// names, by relative paths) or one environment map (.exr). What each writes, with its defaults:
//
//   scene generators (output: a folder)
//     sphere-box      a unit-radius-0.5 sphere and a 0.7 m box on a 20 m ground plane under an
//                     analytic sun disk (0.5 deg) in a constant grey sky. sphere.ply (smooth,
//                     10242 vertices, 20480 triangles), box.ply (24 vertices, 12 triangles).
//     direction-map   direction.exr (the colour-coded direction map of environment_maps.h), a
//                     camera at the origin looking at +X (the map's centre; +Z to the right, +Y
//                     up), and below the horizon a mirror sphere and a Lambert sphere of albedo 1,
//                     no ground: the picture shows the conventions of docs/design.md §1.
//     furnace         the white furnace: constant environment 1, a faceted Lambert sphere of albedo
//                     1 (shading normal = face normal, so the answer is exactly 1), no ground.
//     textured-floor  a chrome sphere on a 16 m floor of the floor-tiles material (texture-driven
//                     base colour, roughness and metallic), under sky.exr (a sun-sky map).
//   texture generators (output: a folder)
//     floor-tiles     tiles_base_color.png, tiles_metallic_roughness.png (floor_tiles.h)
//   environment generators (output: an .exr file)
//     constant        every texel --radiance (default 1), 1024 x 512
//     sun-sky         a constant sky with a sun disk (environment_maps.h), 1024 x 512
//     direction       the colour-coded direction map, 1024 x 512
//
// Options (the CLI flags of the same names; each generator takes only those listed for it in
// generators(), and any other given option is an error):
//   size           scenes: the image size of the scene's camera; maps: the map's size;
//                  floor-tiles: the texture's side (width only)
//   env-size       the size of the map a scene writes (direction-map, textured-floor)
//   texture-size   the floor texture's side (textured-floor)
//   sun-elevation, sun-azimuth, radius, ratio, sky
//                  the sun (degrees above the horizon; azimuth from +X towards +Z; angular radius
//                  in degrees; sun radiance / sky radiance) and the sky radiance, for sun-sky,
//                  sphere-box (analytic sun + constant) and textured-floor (its sky.exr)
//   radiance       constant
// Every file is written atomically; the output folder is created when missing. Deterministic:
// the same name and options give the same bytes, any thread count.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::generate {

enum class OutputKind { kFolder, kExrFile };

struct GeneratorInfo {
  std::string name;
  OutputKind output;
  std::string summary;
  std::vector<std::string> options;  // the option names it takes (see above)
};

// Every generator, in the order of the list above.
const std::vector<GeneratorInfo>& generators();
const GeneratorInfo* find_generator(const std::string& name);

struct GenerateOptions {
  std::optional<glm::ivec2> size;
  std::optional<glm::ivec2> env_size;
  std::optional<int> texture_size;
  std::optional<double> sun_elevation_deg, sun_azimuth_deg, radius_deg, ratio;
  std::optional<glm::dvec3> sky, radiance;
  int threads = 0;  // 0: all cores
  // Fraction of the environment map written so far, called from the calling thread.
  std::function<void(double)> progress;
};

struct GeneratedFile {
  std::filesystem::path path;
  std::string role;           // "scene", "mesh", "environment", "texture"
  size_t vertices = 0;        // meshes
  size_t triangles = 0;       // meshes
  int width = 0, height = 0;  // maps and textures
};

// Runs generator `name` into `output` (a folder or an .exr path, per GeneratorInfo::output).
// Throws std::invalid_argument naming the generator for an unknown name, an option it does not
// take or a value out of range, and std::runtime_error (or image::ImageError) for I/O failures.
std::vector<GeneratedFile> generate(const std::string& name, const std::filesystem::path& output,
                                    const GenerateOptions& options);

}  // namespace trillium::generate
