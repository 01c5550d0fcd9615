// glanz-import FILE WHERE: the mesh import that glanz runs as a separate
// process (scene/isolated_import.h). Reads FILE with Assimp and glanz's own
// checks and writes the meshes, or the input error (its location named by
// WHERE), to standard output in the reply format that glanz reads. Not meant
// to be run by hand.
#include "core/error.h"
#include "scene/isolated_import.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <new>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define GLANZ_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GLANZ_ASAN 1
#endif
#endif

int main(int argc, char** argv) {
    // A fourth argument "gltf" reads the file with tinygltf instead of Assimp.
    if (argc != 3 && !(argc == 4 && std::string(argv[3]) == "gltf")) {
        std::fprintf(stderr, "usage: glanz-import FILE WHERE [gltf] (run by glanz to read a mesh file)\n");
        return 2;
    }
    const glanz::MeshReader reader = argc == 4 ? glanz::MeshReader::gltf : glanz::MeshReader::assimp;
    // RLIMIT_DATA, not RLIMIT_AS: it counts what the process allocates (the
    // heap and private writable mappings, where every allocation of
    // Assimp's lands) and not the libraries' code or reserved address
    // space, so the limit means the same whatever the program links.
    // AddressSanitizer maps terabytes of shadow memory, which either limit
    // would refuse: there the sanitizer's own checks stand in.
    std::error_code ec;
    const std::uintmax_t limit = glanz::import_memory_limit(std::filesystem::file_size(argv[1], ec));
#ifndef GLANZ_ASAN
    const rlimit rl{rlim_t(limit), rlim_t(limit)};
    ::setrlimit(RLIMIT_DATA, &rl);
#endif
    glanz::serve_import(
        [&] {
            try {
                return glanz::import_mesh_file(argv[1], argv[2], {.isolated = false}, reader);
            } catch (const std::bad_alloc&) {
                throw glanz::InputError(std::string(argv[2]) + ": " + argv[1] +
                                        ": the mesh importer needs more memory than its limit of " +
                                        std::to_string(limit >> 20) + " MiB for this file (1 GiB + 64 times its size)");
            }
        },
        STDOUT_FILENO);
}
