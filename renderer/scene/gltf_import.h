#pragma once
// glTF 2.0 scenes (.gltf, .glb) read with tinygltf: the meshes of every node
// of the file's scene with the node transforms composed down the tree, their
// materials, the cameras and the KHR_lights_punctual lights placed by their
// nodes, and a warning naming everything glanz drops (docs/gltf.md).
//
// The reading runs where the Assimp import runs (in the helper process,
// scene/isolated_import.h), after glanz's own accessor checks
// (scene/gltf_check.h); what is not a mesh travels as JSON text in
// ImportedFile::gltf and is decoded with gltf_content.
#include "scene/mesh_import.h"

#include <filesystem>
#include <string>
#include <vector>

namespace glanz {

// A camera where a node places it, in the file's coordinates.
struct GltfCamera {
    int index = -1;          // into the file's cameras
    std::string name, node;  // the camera's and its node's names (either may be empty)
    bool orthographic = false;
    double yfov = 0, aspect = 0;  // radians; aspect 0 when the file gives none
    double xmag = 0, ymag = 0;
    double znear = 0, zfar = 0;   // zfar 0: infinite
    glm::dvec3 eye{0.0}, forward{0, 0, -1}, up{0, 1, 0};  // forward and up unit
};

// A KHR_lights_punctual light where a node places it.
struct GltfLight {
    int index = -1;
    std::string name, node;
    std::string type;                      // point, spot or directional
    glm::dvec3 intensity{1.0};             // color × intensity: cd (point, spot) or lx (directional)
    double range = 0;                      // 0: infinite
    double inner = 0, outer = 0.7853981633974483;  // radians, spot only
    glm::dvec3 position{0.0}, direction{0, 0, -1};  // direction unit, where the light travels
};

struct GltfContent {
    std::vector<GltfCamera> cameras;    // one per node with a camera, in node order
    std::vector<GltfLight> lights;      // one per node with a light, in node order
    std::vector<char> two_sided;        // per ImportedFile::meshes: its material's doubleSided
    std::vector<std::string> warnings;  // what glanz drops, each naming it
};

bool is_gltf_path(const std::filesystem::path& file);  // .gltf or .glb, in any case

// Reads the file in this process. Throws InputError(file_place(where,
// "glTF", file) + ": <JSON path>: <what>") for files glanz or tinygltf
// reject (scene/file_place.h).
ImportedFile import_gltf_in_process(const std::filesystem::path& file, const std::string& where);

GltfContent gltf_content(const ImportedFile& f);

}  // namespace glanz
