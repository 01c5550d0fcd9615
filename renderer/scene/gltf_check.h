#pragma once
// Checks of a glTF 2.0 file (.gltf with data: URIs or external buffers, or
// binary .glb) that Assimp 5.2 does not make, run before Assimp reads it:
//
// - every accessor a mesh primitive uses lies inside its buffer view, every
//   buffer view inside its buffer, every buffer inside its data. Assimp
//   copies accessors without that check and overruns its heap on a file that
//   lies (tests/fuzz/assimp_crashes/);
// - every index is below the primitive's vertex count (its POSITION
//   accessor's count). Assimp drops faces with larger indices with only a
//   log warning; glanz rejects such a file, as it does for OBJ and PLY.
//
// Files that are not glTF 2.0 JSON or GLB by content are left alone.
#include <filesystem>
#include <string>

namespace glanz {

// Throws InputError(file_place(where, "glTF", file) + ": <JSON path>: <what
// is wrong>"), scene/file_place.h.
void check_gltf(const std::filesystem::path& file, const std::string& where);

}  // namespace glanz
