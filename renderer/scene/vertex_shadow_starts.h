#pragma once
// Where a Gouraud vertex's shadow rays start ("vertex_shadows"). A vertex
// is a corner of its faces, and often lies on another surface: a box's
// bottom corners on the floor it stands on. A ray from the vertex itself
// meets that floor at t = 0 and counts as shadowed, and Gouraud spreads
// the black over the face. So the ray starts
// a little way into the vertex's faces: 2⁻¹² of the way from the vertex to
// the mean of its triangles' centroids, along the surface (the part of
// that vector across the vertex normal dropped). There the ray meets the
// floor only where the light is below it, as it does for the face's points
// near the corner. An inner vertex of a smooth surface, whose triangles
// surround it, hardly moves.
#include "scene/scene.h"

#include <vector>

namespace glanz {

// One start per position of m (prepared: unit normals).
std::vector<vec3> vertex_shadow_starts(const Mesh& m);

}  // namespace glanz
