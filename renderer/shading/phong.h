#pragma once
// Phong shading: the lighting model at every pixel sample's own point, with
// the shading normal interpolated from the vertex normals and renormalised
// (eval_mesh_hit in shading/surface.h). Exact spheres are lit the same way
// with their exact normal.
#include "shading/shade.h"

namespace glanz {

// The model at the active lanes of `lanes` (whose geometry and materials are
// set) into out[i].color and their shares; `shadows` false skips visibility.
// Instantiated for every GLANZ_FOR_CHANNEL_COUNTS.
template <int N>
void shade_phong(const ShadeFrame& frame, const ShadeLanesN<N>& lanes, bool shadows, ShadedSampleN<N>* out,
                 Channels<N>* shares, LightingCounts& counts);

}  // namespace glanz
