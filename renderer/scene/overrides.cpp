#include "scene/overrides.h"

#include "scene/json_text.h"

#include <charconv>

namespace glanz {

void apply_override(Json& scene, const std::string& assignment) {
    const auto eq = assignment.find('=');
    const std::string key = assignment.substr(0, eq);
    auto fail = [&](const std::string& what) { throw InputError("--set " + assignment + ": " + what, "", key); };
    if (eq == std::string::npos || eq == 0) fail("expected KEY=VALUE");
    const std::string text = assignment.substr(eq + 1);

    // JSON, checked as the scene file is (depth, duplicate keys), or else a
    // plain string.
    Json value = is_json_text(text) ? parse_json_text(text, "--set " + key) : Json(text);

    Json* node = &scene;
    std::string walked;
    std::size_t start = 0;
    while (true) {
        const auto dot = key.find('.', start);
        const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty()) fail("empty component in the key");
        const bool last = dot == std::string::npos;
        if (node->is_array()) {
            std::size_t index = 0;
            const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
            if (ec != std::errc() || p != part.data() + part.size())
                fail((walked.empty() ? std::string("the scene") : walked) + " is an array; \"" + part +
                     "\" is not an index");
            if (index >= node->size())
                fail(walked + " has " + std::to_string(node->size()) + " entries, no index " + part);
            node = &(*node)[index];
        } else if (node->is_object()) {
            if (!node->contains(part) && !last) (*node)[part] = Json::object();
            node = &(*node)[part];
        } else {
            fail(walked + " is a " + std::string(node->type_name()) + ", it has no member \"" + part + "\"");
        }
        walked += (walked.empty() ? "" : ".") + part;
        if (last) break;
        start = dot + 1;
    }
    *node = std::move(value);
}

}  // namespace glanz
