#pragma once
// Flat shading: the lighting model once per triangle, at its provoking
// vertex (OpenGL's: the last by default, or the first), from the vertex
// cache; or at the centroid with the face normal, as the lecture defines it.
#include "shading/shade.h"

namespace glanz {

struct MeshHit;     // shading/surface.h
struct ShadeLanes;  // lighting/shade_lanes.h

// Lane `lane`: a hit on triangle `prim` of mesh `mesh` (index mi), seen
// from the back side when `back`, takes its provoking vertex's colour.
void shade_flat_vertex(const ShadeFrame& frame, const Mesh& mesh, int mi, unsigned prim, bool back,
                       ShadedSample& out, Color* shares, int lane);

// The lanes whose centroid[i] is set: the model at the triangle's centroid
// with its geometric normal, viewed from the centroid, unshadowed. `lanes`
// holds the hits' own geometry and materials (left unchanged).
void shade_flat_centroid(const ShadeFrame& frame, const ShadeLanes& lanes, const MeshHit* hits, const bool* centroid,
                         ShadedSample* out, Color* shares, std::uint64_t& shadow_rays);

}  // namespace glanz
