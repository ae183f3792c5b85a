// The window's camera: orbit about a target (yaw about +Y, pitch), pan in the view plane, zoom
// by distance; converted to the camera convention of format/conventions/camera.h.
#pragma once

#include <glm/vec3.hpp>

#include "runtime/embed/trillium_view.h"
#include "runtime/scene/shading_options.h"

namespace trillium::player {

class OrbitCamera {
 public:
  explicit OrbitCamera(const runtime::CameraSpec& c);
  runtime::CameraSpec spec() const;
  // Angles in radians; pitch stays within (-89, 89) degrees.
  void orbit(double d_yaw, double d_pitch);
  // Moves the target along the view's right and up by fractions of the distance.
  void pan(double right, double up);
  // Scales the distance by exp(-steps / 8).
  void zoom(double steps);

 private:
  glm::dvec3 target_;
  double distance_, yaw_, pitch_, fov_;
  glm::dvec3 up_;
};

// The embedding API's camera for a player camera: the look-at convention as it is (so images
// match those of runtime::ImageSpec), depth from `near` (the view's near plane) to infinity.
embed::Camera embed_camera(const runtime::CameraSpec& c, float near);

}  // namespace trillium::player
