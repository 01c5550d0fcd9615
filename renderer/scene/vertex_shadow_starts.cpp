#include "scene/vertex_shadow_starts.h"

namespace glanz {

std::vector<vec3> vertex_shadow_starts(const Mesh& m) {
    // In double: the sums over a vertex's triangles, and the small step,
    // are then exact enough for any mesh size.
    std::vector<dvec3> toward(m.positions.size(), dvec3(0.0));
    std::vector<int> count(m.positions.size(), 0);
    for (const uvec3& t : m.triangles) {
        const dvec3 c = (dvec3(m.positions[t.x]) + dvec3(m.positions[t.y]) + dvec3(m.positions[t.z])) / 3.0;
        for (int k = 0; k < 3; ++k) {
            toward[t[k]] += c - dvec3(m.positions[t[k]]);
            ++count[t[k]];
        }
    }
    std::vector<vec3> starts(m.positions.size());
    for (std::size_t v = 0; v < starts.size(); ++v) {
        const dvec3 n(m.normals[v]);
        dvec3 d = count[v] ? toward[v] / double(count[v]) : dvec3(0.0);
        d -= glm::dot(d, n) * n;
        starts[v] = vec3(dvec3(m.positions[v]) + 0x1p-12 * d);
    }
    return starts;
}

}  // namespace glanz
