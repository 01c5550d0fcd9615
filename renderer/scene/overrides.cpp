#include "scene/overrides.h"

#include "scene/json_text.h"

#include <algorithm>
#include <charconv>

namespace glanz {

std::vector<JsonPathPart> split_json_path(const std::string& key) {
    std::vector<JsonPathPart> parts;
    std::size_t i = 0;
    while (i < key.size() || parts.empty()) {
        if (i < key.size() && key[i] == '[') {
            const auto close = key.find(']', i);
            if (close == std::string::npos) throw InputError("unclosed [ in the key");
            const std::string index = key.substr(i + 1, close - i - 1);
            if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
                throw InputError("[" + index + "] is not an array index");
            parts.push_back({index, true});
            i = close + 1;
            continue;
        }
        if (!parts.empty()) {
            if (key[i] != '.') throw InputError("expected . or [ after " + key.substr(0, i));
            ++i;
        }
        const auto end = std::min(key.find_first_of(".[", i), key.size());
        if (end == i) throw InputError("empty component in the key");
        parts.push_back({key.substr(i, end - i), false});
        i = end;
    }
    return parts;
}

Json override_value(const std::string& text, const std::string& label) {
    // JSON, checked as the scene file is (depth, duplicate keys), or else a
    // plain string.
    return is_json_text(text) ? parse_json_text(text, label) : Json(text);
}

std::string apply_override(Json& scene, const std::string& assignment) {
    if (assignment.find('\0') != std::string::npos) {
        // Only from the Python module: a command line holds no NUL byte.
        std::string shown;
        for (const char c : assignment) shown += c == '\0' ? std::string("\\0") : std::string(1, c);
        throw InputError("--set " + shown + ": holds the character U+0000, which no key or value of a scene may contain",
                         "", shown.substr(0, shown.find('=')));
    }
    const auto eq = assignment.find('=');
    const std::string key = assignment.substr(0, eq);
    auto fail = [&](const std::string& what) { throw InputError("--set " + assignment + ": " + what, "", key); };
    if (eq == std::string::npos || eq == 0) fail("expected KEY=VALUE");
    const std::string text = assignment.substr(eq + 1);
    std::vector<JsonPathPart> parts;
    try {
        parts = split_json_path(key);
    } catch (const InputError& e) {
        fail(e.what());
    }

    Json value = override_value(text, "--set " + key);

    // The path returned is where the option's value begins: the first node
    // it creates (an appended entry, a new member), else the value it sets.
    // An error at that node or below is the option's.
    Json* node = &scene;
    std::string walked, created;
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const JsonPathPart& part = parts[k];
        const bool last = k + 1 == parts.size();
        const std::string here = walked.empty() ? std::string("the scene") : walked;
        if (node->is_array()) {
            std::size_t index = 0;
            const auto [p, ec] = std::from_chars(part.text.data(), part.text.data() + part.text.size(), index);
            if (ec != std::errc() || p != part.text.data() + part.text.size())
                fail(here + " is an array; \"" + part.text + "\" is not an index");
            const std::size_t n = node->size();
            if (index > n)
                fail(here + " has " + std::to_string(n) + (n == 1 ? " entry" : " entries") + ", no index " + part.text +
                     " (" + std::to_string(n) + " appends)");
            if (index == n) node->push_back(last ? Json() : Json::object());
            node = &(*node)[index];
            walked = index_path(walked, index);
            if (index == n && created.empty()) created = walked;
        } else if (node->is_object()) {
            if (part.bracketed) fail(here + " is an object; [" + part.text + "] indexes arrays only");
            const bool added = !node->contains(part.text);
            if (added && !last) (*node)[part.text] = Json::object();
            node = &(*node)[part.text];
            walked = join_path(walked, part.text);
            if (added && created.empty()) created = walked;
        } else {
            fail(here + " is a " + std::string(node->type_name()) + ", it has no member \"" + part.text + "\"");
        }
    }
    *node = std::move(value);
    return created.empty() ? walked : created;
}

}  // namespace glanz
