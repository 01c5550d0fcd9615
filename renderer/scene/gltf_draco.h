#pragma once
// The geometry of a glTF primitive compressed with KHR_draco_mesh_compression,
// decoded by libdraco and checked: the decoder's status, that every mapped
// attribute exists in the Draco data with the component count glTF requires
// (POSITION and NORMAL 3, TEXCOORD_n 2), that each value converts to float,
// that the point and face counts are within glanz's limits before glanz
// allocates for them, and that every corner's point is in range.
//
// libdraco is not trusted to be safe on hostile bytes: like the rest of the
// glTF import, this runs in the import helper (scene/isolated_import.h).
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace glanz {

struct DracoPrimitive {
    std::size_t points = 0;
    std::vector<float> positions;         // 3 per point
    std::vector<float> normals;           // 3 per point; empty unless NORMAL is mapped
    std::vector<float> texcoords;         // 2 per point; empty unless `texcoord` is mapped
    std::vector<std::uint32_t> indices;   // 3 per triangle, each below `points`
};

// `attributes`: the extension's map of glTF attribute names to Draco unique
// ids; `texcoord`: the TEXCOORD_n set to read (or empty). Throws
// InputError(where + [".attributes.NAME"] + ": " + what), `where` naming the
// extension ("<scene>: glTF <file>: meshes[0].primitives[0].extensions.KHR_draco_mesh_compression").
// Weak, like import_with_assimp (scene/mesh_import.h): null in the glanz
// executable, which links no libdraco.
[[gnu::weak]] DracoPrimitive decode_draco(const unsigned char* bytes, std::size_t size, const std::map<std::string, std::uint32_t>& attributes,
                            const std::string& texcoord, std::size_t max_points, std::size_t max_triangles,
                            const std::string& where);

}  // namespace glanz
