// What the visibility bake stores below the shading horizon (visibility_bake.h says why).
#pragma once

namespace trillium::pipeline {

enum class VisibilityFill {
  kOneBelowShadingHorizon,  // V = 1 where the cosine-weighted BRDF is 0 (the default)
  kZero,                    // V = 0 below the geometric plane (format 1.2 and before)
};

}  // namespace trillium::pipeline
