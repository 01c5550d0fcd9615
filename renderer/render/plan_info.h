#pragma once
// What `glanz info` states of a scene and its plan. The JSON is the one
// account (Python's glanz.info, `glanz info --json`); the text that `glanz
// info` prints is made from it, so the two cannot tell different stories.
#include "render/plan.h"
#include "scene/scene.h"

#include <nlohmann/json.hpp>

#include <string>

namespace glanz {

// The scene's image, camera, bounds, colour mode, tone map, geometry,
// lights (each area light's sampling), triangle test, conventions, what the
// plan runs, AOVs, the memory estimate and the scene's warnings.
nlohmann::ordered_json info_json(const Scene& scene, const Plan& plan);

// info_json as `glanz info` prints it: a line per subject.
std::string info_text(const nlohmann::ordered_json& info);

}  // namespace glanz
