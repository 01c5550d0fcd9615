#include "scene/transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace glanz {

glm::dmat4 make_matrix(const Transform& t) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), dvec3(t.translate));
    m = glm::rotate(m, glm::radians(double(t.rotate.z)), dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(double(t.rotate.y)), dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(double(t.rotate.x)), dvec3(1, 0, 0));
    return glm::scale(m, dvec3(t.scale));
}

void apply_matrix(Mesh& m, const glm::dmat4& M) {
    for (vec3& p : m.positions) p = vec3(M * glm::dvec4(dvec3(p), 1.0));
    // A translation keeps the normals as they are, unit or not.
    if (glm::dmat3(M) == glm::dmat3(1.0)) return;
    const glm::dmat3 N = glm::transpose(glm::inverse(glm::dmat3(M)));
    // Without normalisation (GL_NORMALIZE off) the normals scale with the
    // transform, as OpenGL's inverse transpose of the modelview scales them.
    for (vec3& n : m.normals) n = m.normalize ? normalize_or(vec3(N * dvec3(n)), n) : vec3(N * dvec3(n));
    if (glm::determinant(glm::dmat3(M)) < 0)
        for (uvec3& tri : m.triangles) std::swap(tri.y, tri.z);
}

}  // namespace glanz
