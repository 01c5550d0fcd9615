#pragma once
// Object transforms: M = T · Rz · Ry · Rx · S (scale first, then the Euler
// rotations about x, y, z in that order, then the translation).
#include "scene/scene.h"

namespace glanz {

struct Transform {
    vec3 translate{0.f};
    vec3 rotate{0.f};  // degrees about x, y, z
    vec3 scale{1.f};
};

// In double: the loader composes it with the move to camera-relative
// coordinates (Scene::origin), and a float matrix far from the origin would
// round the object's points before that move.
glm::dmat4 make_matrix(const Transform& t);

// Positions by M, in double and rounded to float once; normals by M's
// inverse transpose (renormalised); a mirroring M (det < 0) also flips the
// winding so that the faces keep facing the way their normals do.
void apply_matrix(Mesh& m, const glm::dmat4& M);

inline bool is_identity(const Transform& t) {
    return t.translate == vec3(0.f) && t.rotate == vec3(0.f) && t.scale == vec3(1.f);
}

}  // namespace glanz
