// Internal: the common builder behind make_resident_scene() and load_resident_scene().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/scene/resident_scene.h"

namespace trillium::runtime::detail {

// object: its visibility sets hold roots and scales (bands are taken from `source`); shapes:
// every band of every visibility texture; light_names: how errors name each light archive.
ResidentScene build_resident_scene(format::ObjectArchive object,
                                   std::vector<format::LightArchive> lights,
                                   const SceneOptions& options, int resident_bands,
                                   std::shared_ptr<const BandSource> source,
                                   const std::vector<std::vector<BandShape>>& shapes,
                                   std::vector<std::string> light_names);

}  // namespace trillium::runtime::detail
