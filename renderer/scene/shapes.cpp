#include "scene/shapes.h"

#include <cmath>

namespace glanz {

Mesh make_uv_sphere(const vec3& center, float radius, int u, int v) {
    Mesh m;
    // Rings from the north pole (+y) to the south pole; the seam column is
    // duplicated nowhere: ring vertices wrap with a modulo, so averaged
    // normals need no welding.
    auto ring_vertex = [&](int ring, int seg) {
        const double theta = M_PI * ring / v;        // polar angle from +y
        const double phi = 2 * M_PI * seg / u;       // azimuth
        const dvec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
        m.normals.push_back(vec3(n));
        m.positions.push_back(vec3(dvec3(center) + double(radius) * n));
    };
    m.positions.push_back(center + vec3(0, radius, 0));
    m.normals.push_back({0, 1, 0});
    for (int r = 1; r < v; ++r)
        for (int s = 0; s < u; ++s) ring_vertex(r, s);
    m.positions.push_back(center - vec3(0, radius, 0));
    m.normals.push_back({0, -1, 0});

    const auto north = 0u;
    const auto south = static_cast<unsigned>(m.positions.size() - 1);
    auto idx = [&](int ring, int seg) { return static_cast<unsigned>(1 + (ring - 1) * u + (seg % u)); };
    // Counter-clockwise seen from outside: azimuth grows from +z towards +x.
    for (int s = 0; s < u; ++s) {
        if (v == 2) {
            m.triangles.push_back({north, idx(1, s), idx(1, s + 1)});
            m.triangles.push_back({south, idx(1, s + 1), idx(1, s)});
            continue;
        }
        m.triangles.push_back({north, idx(1, s), idx(1, s + 1)});
        for (int r = 1; r < v - 1; ++r) {
            const unsigned a = idx(r, s), b = idx(r, s + 1), c = idx(r + 1, s), d = idx(r + 1, s + 1);
            m.triangles.push_back({a, c, d});
            m.triangles.push_back({a, d, b});
        }
        m.triangles.push_back({south, idx(v - 1, s + 1), idx(v - 1, s)});
    }
    return m;
}

Mesh make_quad(const vec3& corner, const vec3& edge1, const vec3& edge2) {
    Mesh m;
    // In double: the float cross product of long edges (1e10) overflows.
    const vec3 n(glm::normalize(glm::cross(dvec3(edge1), dvec3(edge2))));
    m.positions = {corner, corner + edge1, corner + edge1 + edge2, corner + edge2};
    m.normals = {n, n, n, n};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    // (0, 0) at the corner, u along edge1, v along edge2.
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return m;
}

Mesh make_box(const vec3& lo, const vec3& hi) {
    Mesh m;
    // Each face: corner, edge1, edge2 with edge1 × edge2 pointing outwards.
    const vec3 d = hi - lo;
    const vec3 ex(d.x, 0, 0), ey(0, d.y, 0), ez(0, 0, d.z);
    const struct { vec3 corner, e1, e2; } faces[6] = {
        {lo, ey, ex},             // −z
        {lo + ez, ex, ey},        // +z
        {lo, ez, ey},             // −x
        {lo + ex, ey, ez},        // +x
        {lo, ex, ez},             // −y
        {lo + ey, ez, ex},        // +y
    };
    for (const auto& f : faces) {
        const Mesh q = make_quad(f.corner, f.e1, f.e2);
        const auto base = static_cast<unsigned>(m.positions.size());
        m.positions.insert(m.positions.end(), q.positions.begin(), q.positions.end());
        m.normals.insert(m.normals.end(), q.normals.begin(), q.normals.end());
        m.uvs.insert(m.uvs.end(), q.uvs.begin(), q.uvs.end());
        for (const uvec3& t : q.triangles) m.triangles.push_back(t + uvec3(base));
    }
    return m;
}

}  // namespace glanz
