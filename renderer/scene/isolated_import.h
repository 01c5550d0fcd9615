#pragma once
// A mesh import run in a separate process, so that a crash inside a
// third-party reader (Debian's Assimp 5.2 has heap overflows on malformed
// glTF) becomes an input error instead of taking the renderer down.
//
// The helper program glanz-import (cli/import_main.cpp) runs the import and
// writes the result (or the InputError message) to its standard output in a
// length-prefixed binary form (serve_import); the caller reads it while the
// helper writes, so nothing is held twice in the caller. A helper that dies
// from a signal, exits non-zero, overruns `timeout_seconds` or sends a
// malformed reply makes run_isolated throw InputError(where + ": " + file +
// ": the mesh importer ..."). Under AddressSanitizer a report in the helper
// ends the helper, not the caller.
#include "scene/mesh_import.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

// The helper's side: runs `import` and writes its reply to `fd`, then leaves
// the process with _exit(0) (or _exit(3) when the reader has gone).
[[noreturn]] void serve_import(const std::function<ImportedFile()>& import, int fd);

// The caller's side: starts `command` (command[0] is the program's path) with
// its standard output on a pipe and reads the reply. nullopt when no process
// can be started (out of processes or memory), for the caller to import
// in-process instead.
std::optional<ImportedFile> run_isolated(const std::vector<std::string>& command, const std::string& where,
                                         const std::string& file, double timeout_seconds);

// glanz-import beside the running program, else the one in the build tree;
// empty when neither is there. The environment's GLANZ_IMPORT_HELPER, when
// set, names it instead (read once; empty or not executable: none).
std::string import_helper_path();

}  // namespace glanz
