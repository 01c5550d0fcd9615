// glanz-import FILE WHERE: the mesh import that glanz runs as a separate
// process (scene/isolated_import.h). Reads FILE with Assimp and glanz's own
// checks and writes the meshes, or the input error (its location named by
// WHERE), to standard output in the reply format that glanz reads. Not meant
// to be run by hand.
#include "scene/isolated_import.h"

#include <cstdio>
#include <unistd.h>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: glanz-import FILE WHERE (run by glanz to read a mesh file)\n");
        return 2;
    }
    glanz::serve_import([&] { return glanz::import_mesh_file(argv[1], argv[2], {.isolated = false}); }, STDOUT_FILENO);
}
