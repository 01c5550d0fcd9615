#pragma once
// glanz's own OBJ reader: `v`, `vn`, `vt`, polygons `f` (v, v/vt, v//vn,
// v/vt/vn, negative indices counting back), objects `o`, groups `g`,
// smoothing groups `s` (ignored, as Assimp ignores them) and materials
// (`mtllib`, `usemtl`; in the MTL file `newmtl`, Ka, Kd, Ks, Ns, map_Kd, and
// d, Tr, Tf, Ni, Km, illum, Ke, which glanz does not use). The result is the one
// the Assimp path gives for the same file (import_mesh_file): the same
// meshes in the same order (one per material and vertex layout, as
// Assimp's PreTransformVertices joins them), the same numbers to the bit
// (coordinates are read with Assimp's arithmetic, not correctly rounded),
// fans, welding as weld_vertices welds, and the same materials.
//
// It reads the file in bounded chunks and line by line, keeps only the
// coordinates and its own triangles, and checks every index, so it runs in
// glanz's own process, without the import helper.
#include "scene/mesh_import.h"

#include <filesystem>
#include <optional>
#include <string>

namespace glanz {

// The file's meshes, or nullopt for a file that this reader leaves to
// Assimp: one with statements it does not read (points `p`, lines `l`, curves,
// vertex colours, homogeneous coordinates, line continuations), faces that
// mix corners with and without normals or texture coordinates in one mesh,
// a missing or unusual MTL file, a UTF-16 or BOM-marked file, NaN, Inf or
// numbers past the float range (whose triangles the Assimp path drops).
// A face of one or two corners is ignored and counted in
// skipped_non_triangles; a file of only such faces is an InputError.
// Throws InputError (prefixed by `where`, naming the file and line) for an
// index out of range, a word that is not a number, a line longer than
// 64 KiB, control characters.
std::optional<ImportedFile> read_obj(const std::filesystem::path& file, const std::string& where);

// A decimal number as Assimp's OBJ and MTL readers compute it (fast_atof:
// the integer part and at most 15 fraction digits summed in float, then
// scaled by powf(10, exponent)), so that glanz's OBJ reader gives the same
// bits. nullopt where `word` is not such a number as a whole, or is NaN or
// Inf, or is not finite as a float.
std::optional<float> obj_number(std::string_view word);

}  // namespace glanz
