#pragma once
// Phong shading's barycentrics (the interpolation itself is eval_mesh_hit in
// shading/surface.h).
#include "scene/scene.h"

namespace glanz {

// Barycentrics of Embree's (u, v): p = (1−u−v)·v0 + u·v1 + v·v2.
inline vec3 barycentrics(float u, float v) { return {1.f - u - v, u, v}; }

}  // namespace glanz
