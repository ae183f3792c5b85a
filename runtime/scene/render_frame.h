// The per-frame block (shaders/render/render_layout.h RenderFrame) from a scene, the user's
// options and the image: camera in the convention of format/conventions/camera.h (rounded to
// float once), R_y(phi) of the environment rotation, the mode and its table layout. The GL
// renderer uploads it as a uniform block; the CPU evaluator reads the same struct.
#pragma once

#include "format/conventions/camera.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/shading_options.h"
#include "shaders/render/render_layout.h"

namespace trillium::runtime {

// Throws ResidentSceneError when the mode cannot run on this scene and light (no table, no
// prefiltered environment, levels that do not fit), naming what is missing.
gpu::RenderFrame make_render_frame(const ResidentScene& scene, const ShadingOptions& options,
                                   const ImageSpec& image);
// The same from a camera frame given directly (its width x height is the image, `ssaa` x `ssaa`
// samples per pixel): runtime/embed builds it from a caller's view and projection matrices.
gpu::RenderFrame make_render_frame(const ResidentScene& scene, const ShadingOptions& options,
                                   const conventions::CameraFrame& camera, int ssaa);

// Checks that `options` can run on `scene` (the same errors as make_render_frame).
void check_shading_options(const ResidentScene& scene, const ShadingOptions& options);

// The mode that fits the archives: paper for a level-1 or 2 object whose light has a rotation
// table (what the paper preset and `trillium light` write), else wavelet-table where the light
// has a table at the object's level and a prefiltered map (`trillium light --table-level L`: as
// accurate as the lookup, and faster), else wavelet-lookup where the light has a prefiltered
// map (the all-frequency preset), else wavelet-table.
ShadingMode default_shading_mode(const ResidentScene& scene, int light);

// The light floats the mode reads: the wavelet table, the paper table, or none (lookup).
const PackedTable* mode_table(const ResidentScene& scene, const ShadingOptions& options);

// A camera looking at the scene's bounding box from the +Z, +X, +Y octant, far enough for its
// bounding sphere to fill the vertical field of view (the player's camera when none is given).
CameraSpec frame_bounds(const ResidentScene& scene, double fov_y_deg = 35.0);

}  // namespace trillium::runtime
