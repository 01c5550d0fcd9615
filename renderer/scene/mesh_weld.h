#pragma once
// Welding for glanz's own mesh readers (PLY, OBJ): the result of
// weld_vertices (scene/mesh_import.h), the same vertices in the same order,
// in a fraction of its time and memory. weld_vertices keeps a node-based
// hash map of 32-byte keys (about 80 bytes a vertex); this one an open
// table of vertex numbers (at most 16 bytes a vertex).
#include "scene/scene.h"

namespace glanz {

// Merges the vertices whose position, normal and texture coordinates are
// bit-identical and drops those no triangle uses; the vertices that remain
// keep the order in which the triangles first use them. Indices must be in
// range; normals and uvs are either empty or one per position.
void weld_indexed(Mesh& m);

}  // namespace glanz
