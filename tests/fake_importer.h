#pragma once
// The reply that `fake_importer big` sends (a mesh larger than any pipe
// buffer, with bit patterns a text round trip would change: negative zero,
// denormals, NaN payloads, the largest float; several meshes with
// materials), built the same way by the helper and by the test that checks
// what arrives.
#include "scene/mesh_import.h"

#include <cstring>
#include <limits>

namespace glanz::test {

inline ImportedFile fake_big_file() {
    ImportedFile f;
    f.skipped_nonfinite = 7;
    f.skipped_non_triangles = 1ull << 40;
    Material m;
    m.name = std::string("a name with \0 a NUL", 19);
    m.diffuse = Color(0.25f, -0.f, std::numeric_limits<float>::denorm_min());
    m.highlight = Highlight::blinn;
    f.materials = {m, Material{}};
    for (int k = 0; k < 3; ++k) {
        ImportedMesh im;
        im.material_slot = k - 1;
        const unsigned n = k == 1 ? 600000u : 5u + unsigned(k);
        for (unsigned i = 0; i < n; ++i) {
            std::uint32_t bits[3] = {i * 2654435761u, 0x7fc00001u + i, 0x80000000u ^ i};
            vec3 p;
            std::memcpy(&p, bits, sizeof p);
            im.mesh.positions.push_back(p);
            if (k != 2) im.mesh.normals.push_back(vec3(std::numeric_limits<float>::max(), -0.f, float(i)));
        }
        for (unsigned i = 0; i + 2 < n; i += 3) im.mesh.triangles.push_back(uvec3(i, i + 1, i + 2));
        f.meshes.push_back(std::move(im));
    }
    return f;
}

}  // namespace glanz::test
