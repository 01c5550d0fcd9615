#pragma once
// Vertex normals for Phong and Gouraud shading.
#include "scene/scene.h"

namespace glanz {

// The unnormalised face normal (v1−v0)×(v2−v0): its length is twice the area.
inline vec3 face_normal_raw(const Mesh& m, const uvec3& t) {
    const vec3 a = m.positions[t.x], b = m.positions[t.y], c = m.positions[t.z];
    return glm::cross(b - a, c - a);
}

// Replaces m.normals by the normalised sum of the adjacent face normals,
// weighted by `w`. A vertex whose sum vanishes (opposite faces cancelling, or
// only degenerate faces) gets the normal of its first non-degenerate face,
// or +z when it has none, so no normal is ever zero or NaN.
// A crease angle below 180 degrees keeps edges sharp: at each corner only the
// faces around the vertex whose normals are within `crease_degrees` of the
// corner's own face are summed (a zero sum gives that face's normal), and a
// vertex whose corners get different normals is split into one vertex per
// normal. Vertices are shared by index: coincident but separate vertices (a
// box's faces) are never joined.
void average_normals(Mesh& m, NormalWeighting w, float crease_degrees = 180.f);

// Gives every triangle its own three vertices carrying the face normal.
void make_face_normals(Mesh& m);

// Keeps the file's normals but replaces the unusable ones (zero, NaN, Inf,
// missing) by the averaged normal at that vertex; returns how many it replaced.
std::size_t repair_normals(Mesh& m);

}  // namespace glanz
