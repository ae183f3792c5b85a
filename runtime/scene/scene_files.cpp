// Loading a resident scene from archive files: the object's coarse bands up front, the rest
// streamed from the file (positional, checked reads: format/container/archive_io.h).
#include <filesystem>

#include <fmt/core.h>

#include "format/container/archive_io.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/scene_build.h"

namespace trillium::runtime {

namespace {

class ReaderBandSource final : public BandSource {
 public:
  ReaderBandSource(std::shared_ptr<format::ArchiveReader> reader,
                   std::vector<size_t> set_of_texture)
      : reader_(std::move(reader)), set_of_texture_(std::move(set_of_texture)) {}
  format::CoefficientBand band(size_t texture, int b) const override {
    if (texture >= set_of_texture_.size()) {
      throw ResidentSceneError(
          fmt::format("{}: no visibility texture {}", reader_->name(), texture));
    }
    return reader_->read_band(set_of_texture_[texture], b);
  }

 private:
  std::shared_ptr<format::ArchiveReader> reader_;
  std::vector<size_t> set_of_texture_;
};

}  // namespace

ResidentScene load_resident_scene(const std::string& object_path,
                                  const std::vector<std::string>& light_paths,
                                  const SceneOptions& options, int resident_bands) {
  format::ReadOptions read_options;
  read_options.budget = options.budget;
  auto object = std::make_shared<format::ArchiveReader>(
      format::ArchiveReader::open(object_path, read_options));
  std::vector<format::ArchiveReader> lights;
  for (const std::string& p : light_paths) {
    lights.push_back(format::ArchiveReader::open(p, read_options));
  }
  return load_resident_scene(std::move(object), std::move(lights), options, resident_bands);
}

ResidentScene load_resident_scene(std::shared_ptr<format::ArchiveReader> reader,
                                  std::vector<format::ArchiveReader> light_readers,
                                  const SceneOptions& options, int resident_bands) {
  if (reader->kind() != format::ArchiveKind::kObject) {
    throw ResidentSceneError(
        fmt::format("{}: a light archive where an object archive was expected", reader->name()));
  }
  format::ObjectArchive object = reader->read_object(std::max(resident_bands, 0));
  std::vector<size_t> set_of_texture(object.visibility.size(), 0);
  std::vector<std::vector<BandShape>> shapes(object.visibility.size());
  for (size_t s = 0; s < reader->set_count(); ++s) {
    const format::SetLayout& l = reader->set_layout(s);
    // BRDF slices are small and needed whole: their remaining bands are read now.
    if (l.owner == format::SetOwner::kLobe && l.owner_index < object.lobes.size()) {
      format::CoefficientSet& set = object.lobes[l.owner_index].slices;
      for (int b = int(set.bands.size()); b < l.band_count(); ++b) {
        set.bands.push_back(reader->read_band(s, b));
      }
      continue;
    }
    if (l.owner != format::SetOwner::kVisibility || l.owner_index >= object.visibility.size())
      continue;
    set_of_texture[l.owner_index] = s;
    for (const auto& b : l.bands)
      shapes[l.owner_index].push_back({b.depth_begin, b.depth_end, b.entry_count});
  }
  // The bands read with the object are copied into the layout; the rest come from the reader.
  for (format::VisibilityTexture& v : object.visibility) v.coefficients.bands.clear();
  const std::string object_name = reader->name();
  auto source = std::make_shared<ReaderBandSource>(std::move(reader), std::move(set_of_texture));
  std::vector<format::LightArchive> lights;
  std::vector<std::string> names;
  for (const format::ArchiveReader& lr : light_readers) {
    if (lr.kind() != format::ArchiveKind::kLight) {
      throw ResidentSceneError(
          fmt::format("{}: an object archive where a light archive was expected", lr.name()));
    }
    lights.push_back(lr.read_light());
    names.push_back(lr.name());
  }
  ResidentScene s =
      detail::build_resident_scene(std::move(object), std::move(lights), options, resident_bands,
                                   std::move(source), shapes, std::move(names));
  s.name = object_name;
  return s;
}

}  // namespace trillium::runtime
