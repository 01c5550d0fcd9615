#include "scene/normals.h"

#include <cmath>
#include <utility>

namespace glanz {

namespace {

// Interior angle at corner a of triangle (a, b, c), robust for slivers.
float corner_angle(const vec3& a, const vec3& b, const vec3& c) {
    const vec3 u = b - a, v = c - a;
    return std::atan2(length_of(glm::cross(u, v)), glm::dot(u, v));
}

// A weighted sum of unit normals is taken as cancelled when it is this small
// relative to the sum of the weights: rounding leaves such a sum pointing anywhere.
constexpr float cancelled = 1e-5f;

vec3 normalize_sum(const vec3& sum, float total_weight, const vec3& fallback) {
    if (!(glm::length(sum) > cancelled * total_weight)) return fallback;
    return normalize_or(sum, fallback);
}

std::vector<vec3> summed_normals(const Mesh& m, NormalWeighting w, std::vector<vec3>& fallback,
                                 std::vector<float>& total) {
    std::vector<vec3> sum(m.positions.size(), vec3(0.f));
    fallback.assign(m.positions.size(), vec3(0.f));
    total.assign(m.positions.size(), 0.f);
    for (const uvec3& t : m.triangles) {
        const vec3 raw = face_normal_raw(m, t);
        const vec3 unit = normalize_or(raw, vec3(0.f));
        if (unit == vec3(0.f)) continue;  // degenerate: contributes nothing
        for (int k = 0; k < 3; ++k) {
            const unsigned i = t[k];
            float weight = 1.f;
            if (w == NormalWeighting::area) weight = 0.5f * length_of(raw);
            if (w == NormalWeighting::angle)
                weight = corner_angle(m.positions[i], m.positions[t[(k + 1) % 3]], m.positions[t[(k + 2) % 3]]);
            sum[i] += weight * unit;
            total[i] += weight;
            if (fallback[i] == vec3(0.f)) fallback[i] = unit;
        }
    }
    return sum;
}

}  // namespace

void average_normals(Mesh& m, NormalWeighting w, float crease_degrees) {
    std::vector<vec3> fallback;
    std::vector<float> total;
    const std::vector<vec3> sum = summed_normals(m, w, fallback, total);
    m.normals.resize(m.positions.size());
    for (std::size_t i = 0; i < sum.size(); ++i)
        m.normals[i] = normalize_sum(sum[i], total[i], normalize_or(fallback[i], vec3(0, 0, 1)));
    if (crease_degrees >= 180.f) return;

    // With a crease angle each corner sums only the faces around its vertex
    // whose normals are within the angle of its own face's normal.
    const std::size_t nv = m.positions.size(), nt = m.triangles.size();
    const bool has_uvs = m.uvs.size() == nv;
    std::vector<vec3> unit(nt);
    std::vector<float> area(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const vec3 raw = face_normal_raw(m, m.triangles[t]);
        unit[t] = normalize_or(raw, vec3(0.f));
        area[t] = 0.5f * length_of(raw);
    }
    // The corners around each vertex, as (triangle, corner) in triangle order.
    std::vector<std::size_t> start(nv + 1, 0);
    for (const uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
    for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    std::vector<std::pair<std::size_t, int>> corners(start[nv]);
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t t = 0; t < nt; ++t)
            for (int k = 0; k < 3; ++k) corners[fill[m.triangles[t][k]]++] = {t, k};
    }
    auto weight = [&](std::size_t t, int k) {
        if (w == NormalWeighting::area) return area[t];
        if (w == NormalWeighting::angle) {
            const uvec3& tr = m.triangles[t];
            return corner_angle(m.positions[tr[k]], m.positions[tr[(k + 1) % 3]], m.positions[tr[(k + 2) % 3]]);
        }
        return 1.f;
    };
    // A small tolerance, so that faces exactly at the crease angle (a cube's
    // 90° at crease 90) count as within it despite rounding.
    const float cos_crease = float(std::cos(double(crease_degrees) * M_PI / 180.0)) - 1e-6f;

    std::vector<uvec3> tris = m.triangles;
    for (std::size_t v = 0; v < nv; ++v) {
        const std::size_t b = start[v], e = start[v + 1];
        // All faces within the angle of each other (the common case on smooth
        // surfaces, and the only one that is cheap at a high-valence pole):
        // every corner keeps the plain average. Checked conservatively: every
        // normal within half the angle of their mean.
        vec3 mean(0.f);
        for (std::size_t c = b; c < e; ++c) mean += unit[corners[c].first];
        mean = normalize_or(mean, vec3(0.f));
        const double half = double(crease_degrees) * M_PI / 360.0;
        bool smooth = mean != vec3(0.f);
        for (std::size_t c = b; c < e && smooth; ++c)
            if (unit[corners[c].first] != vec3(0.f) && glm::dot(unit[corners[c].first], mean) < float(std::cos(half)))
                smooth = false;
        if (smooth) continue;
        // Per corner: its own normal; corners with equal normals share a
        // vertex, the first keeps the original one, others get copies.
        std::vector<std::pair<vec3, unsigned>> made;
        const vec3 average = m.normals[v];
        for (std::size_t c = b; c < e; ++c) {
            const auto [t, k] = corners[c];
            vec3 n = average;  // degenerate faces keep the vertex's average
            if (unit[t] != vec3(0.f)) {
                vec3 s(0.f);
                float sw = 0;
                for (std::size_t g = b; g < e; ++g) {
                    const auto [tg, kg] = corners[g];
                    if (unit[tg] == vec3(0.f) || glm::dot(unit[tg], unit[t]) < cos_crease) continue;
                    const float wg = weight(tg, kg);
                    s += wg * unit[tg];
                    sw += wg;
                }
                n = normalize_sum(s, sw, unit[t]);
            }
            unsigned index = ~0u;
            for (const auto& [mn, mi] : made)
                if (mn == n) index = mi;
            if (index == ~0u) {
                if (made.empty()) {
                    index = unsigned(v);
                    m.normals[v] = n;
                } else {
                    index = unsigned(m.positions.size());
                    m.positions.push_back(m.positions[v]);
                    m.normals.push_back(n);
                    if (has_uvs) m.uvs.push_back(m.uvs[v]);
                }
                made.push_back({n, index});
            }
            tris[t][k] = index;
        }
    }
    m.triangles = std::move(tris);
}

void make_face_normals(Mesh& m) {
    Mesh out;
    const bool has_uvs = m.uvs.size() == m.positions.size();
    out.positions.reserve(3 * m.triangles.size());
    out.normals.reserve(3 * m.triangles.size());
    for (const uvec3& t : m.triangles) {
        const vec3 n = normalize_or(face_normal_raw(m, t), vec3(0, 0, 1));
        const auto base = static_cast<unsigned>(out.positions.size());
        for (int k = 0; k < 3; ++k) {
            out.positions.push_back(m.positions[t[k]]);
            out.normals.push_back(n);
            if (has_uvs) out.uvs.push_back(m.uvs[t[k]]);
        }
        out.triangles.push_back({base, base + 1, base + 2});
    }
    m.positions = std::move(out.positions);
    m.normals = std::move(out.normals);
    m.uvs = std::move(out.uvs);
    m.triangles = std::move(out.triangles);
}

std::size_t repair_normals(Mesh& m) {
    // In double: a finite normal such as (1e20, 0, 0) overflows dot(n, n) in
    // float, and normalising it there would give a zero vector.
    auto usable = [](const vec3& n) { return is_finite(n) && glm::dot(dvec3(n), dvec3(n)) > 1e-12; };
    std::size_t bad = m.normals.size() == m.positions.size() ? 0 : m.positions.size();
    if (bad == 0)
        for (const vec3& n : m.normals) bad += usable(n) ? 0 : 1;
    // Normals that are unit already stay bit for bit as the file gave them.
    // A mesh that keeps its normals' lengths (GL_NORMALIZE off) keeps them as given.
    auto unit = [&m](const vec3& n) {
        if (!m.normalize) return n;
        const float l2 = glm::dot(n, n);
        return std::abs(l2 - 1.f) < 4e-7f ? n : vec3(glm::normalize(dvec3(n)));
    };
    if (bad == 0) {
        for (vec3& n : m.normals) n = unit(n);
        return 0;
    }
    std::vector<vec3> fallback;
    std::vector<float> total;
    const std::vector<vec3> sum = summed_normals(m, NormalWeighting::angle, fallback, total);
    m.normals.resize(m.positions.size(), vec3(0.f));
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        if (usable(m.normals[i])) m.normals[i] = unit(m.normals[i]);
        else m.normals[i] = normalize_sum(sum[i], total[i], normalize_or(fallback[i], vec3(0, 0, 1)));
    }
    return bad;
}

}  // namespace glanz
