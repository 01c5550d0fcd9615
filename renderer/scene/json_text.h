#pragma once
// JSON text to a Json value, strictly and in linear time: one pass over the
// text (nlohmann's SAX interface, no document built) rejects nesting deeper
// than max_json_depth and a key given twice in one object, naming its JSON
// path; only then is the document built, without a parse callback (whose
// bookkeeping is quadratic in the members of one object). Deep nesting would
// otherwise overflow the stack where a document is destroyed or written out
// recursively.
#include "scene/json_fields.h"

#include <string>
#include <string_view>

namespace glanz {

constexpr int max_json_depth = 256;

// `label` prefixes every message ("scene.json: ..."). Throws InputError for
// text that is not JSON, nested too deep, or has duplicate keys.
Json parse_json_text(std::string_view text, const std::string& label);

// True when `text` is JSON at all (for --set values, which are a plain string
// otherwise); if it is, it is checked as parse_json_text checks.
bool is_json_text(std::string_view text);

}  // namespace glanz
