#pragma once
// glanz's own PLY reader: ASCII and binary (either byte order), an element
// `vertex` with x y z, optionally nx ny nz and u v (or s t, texture_u
// texture_v, texture_s texture_t) of any scalar type, and an element `face`
// with a list vertex_indices (or vertex_index) of any integer types; every
// other element and property is skipped by its size. Polygons become fans
// around their first vertex, triangles with a non-finite vertex are dropped
// and counted, and the mesh is welded as weld_vertices welds, so that the
// result is Assimp's for the same file.
//
// It reads the file in bounded chunks, checks every count against the
// bytes the file has before it allocates for it, and every index against
// the vertex count, so it runs in glanz's own process, without the import
// helper (docs/robustness.md, "PLY files").
#include "scene/mesh_import.h"

#include <filesystem>
#include <optional>
#include <string>

namespace glanz {

// The file's meshes, or nullopt for a file that this reader leaves to Assimp:
// one that does not start with the line "ply" (Assimp also takes "PLY" and
// other spellings), and one whose materials or triangle strips Assimp
// reads (elements `material` and `tristrips`, a face's material_index).
// Throws InputError (prefixed by `where`) for a malformed or truncated file.
std::optional<ImportedFile> read_ply(const std::filesystem::path& file, const std::string& where);

}  // namespace glanz
