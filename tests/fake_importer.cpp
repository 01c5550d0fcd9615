// fake_importer MODE: a stand-in for glanz-import that behaves as MODE says,
// for the tests of the caller's side of run_isolated (mesh_import_test.cpp).
#include "fake_importer.h"
#include "scene/isolated_import.h"

#include "core/error.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
    using namespace glanz;
    const std::string mode = argc == 2 ? argv[1] : "";
    if (mode == "big") serve_import([] { return test::fake_big_file(); }, STDOUT_FILENO);
    if (mode == "input-error")
        serve_import([]() -> ImportedFile { throw InputError("a.json: b: exactly this"); }, STDOUT_FILENO);
    if (mode == "internal-error")
        serve_import([]() -> ImportedFile { throw std::logic_error("internal"); }, STDOUT_FILENO);
    if (mode == "segv") ::raise(SIGSEGV);
    if (mode == "exit23") ::_exit(23);
    if (mode == "hang") ::sleep(30);
    if (mode == "inconsistent")
        serve_import([] {
            // A mesh naming a material that was not sent.
            ImportedFile f;
            f.meshes.resize(1);
            f.meshes[0].material_slot = 3;
            return f;
        }, STDOUT_FILENO);
    if (mode == "garbage") {
        const char junk[] = "not a reply at all";
        return ::write(STDOUT_FILENO, junk, sizeof junk) == ssize_t(sizeof junk) ? 0 : 1;
    }
    std::fprintf(stderr, "fake_importer: unknown mode \"%s\"\n", mode.c_str());
    return 2;
}
