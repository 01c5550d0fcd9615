#include "scene/mesh_weld.h"

#include <cstdint>
#include <cstring>
#include <vector>

namespace glanz {

void weld_indexed(Mesh& m) {
    const std::size_t n = m.positions.size();
    const bool normals = m.normals.size() == n, uvs = m.uvs.size() == n;
    auto same = [&](unsigned a, unsigned b) {
        return std::memcmp(&m.positions[a], &m.positions[b], sizeof(vec3)) == 0 &&
               (!normals || std::memcmp(&m.normals[a], &m.normals[b], sizeof(vec3)) == 0) &&
               (!uvs || std::memcmp(&m.uvs[a], &m.uvs[b], sizeof(vec2)) == 0);
    };
    auto hash = [&](unsigned a) {
        std::uint32_t w[8];
        std::size_t k = 0;
        std::memcpy(w, &m.positions[a], sizeof(vec3));
        k += 3;
        if (normals) std::memcpy(w + k, &m.normals[a], sizeof(vec3)), k += 3;
        if (uvs) std::memcpy(w + k, &m.uvs[a], sizeof(vec2)), k += 2;
        std::uint64_t h = 1469598103934665603ull;
        for (std::size_t i = 0; i < k; ++i) h = (h ^ w[i]) * 1099511628211ull;
        // The table is indexed by the low bits: mix the high ones down.
        h ^= h >> 29;
        h *= 0xbf58476d1ce4e5b9ull;
        return h ^ (h >> 32);
    };
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    constexpr unsigned none = ~0u;
    std::vector<unsigned> table(cap, none);  // the first vertex of each distinct value
    std::vector<unsigned> remap(n, none), kept;
    for (uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            const unsigned v = t[k];
            if (remap[v] == none) {
                for (std::size_t s = hash(v) & (cap - 1);; s = (s + 1) & (cap - 1)) {
                    if (table[s] == none) {
                        table[s] = v;
                        remap[v] = unsigned(kept.size());
                        kept.push_back(v);
                        break;
                    }
                    if (same(table[s], v)) {
                        remap[v] = remap[table[s]];
                        break;
                    }
                }
            }
            t[k] = remap[v];
        }
    table = {};
    remap = {};
    auto gather = [&](auto& attribute) {
        std::remove_reference_t<decltype(attribute)> out(kept.size());
        for (std::size_t i = 0; i < kept.size(); ++i) out[i] = attribute[kept[i]];
        attribute = std::move(out);
    };
    gather(m.positions);
    if (normals) gather(m.normals);
    else m.normals.clear();
    if (uvs) gather(m.uvs);
    else m.uvs.clear();
}

}  // namespace glanz
