#pragma once
// A mesh import run in a child process, so that a crash inside a third-party
// reader (Debian's Assimp 5.2 has heap overflows on malformed glTF) becomes
// an input error instead of taking the renderer down.
//
// The child runs `import`, writes the result (or the InputError message) to
// a pipe in a length-prefixed binary form and leaves with _exit; the parent
// reads it while the child writes, so nothing is held twice in the parent.
// A child that dies from a signal, exits non-zero, overruns `timeout_seconds`
// or sends a malformed reply makes run_isolated throw
// InputError(where + ": " + file + ": the mesh importer ..."). Under
// AddressSanitizer a report in the child ends the child, not the caller.
#include "scene/mesh_import.h"

#include <functional>
#include <string>

namespace glanz {

ImportedFile run_isolated(const std::function<ImportedFile()>& import, const std::string& where,
                          const std::string& file, double timeout_seconds);

}  // namespace glanz
