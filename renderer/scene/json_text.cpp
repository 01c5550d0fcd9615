#include "scene/json_text.h"

#include <algorithm>
#include <set>
#include <vector>

namespace glanz {

namespace {

// The pre-pass: depth, duplicate keys, and where in the document it is.
class Checker : public nlohmann::json_sax<Json> {
public:
    std::string problem;  // empty: none found (a syntax error is left to the DOM parser)

    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    // A U+0000 (\u0000) would end a path at the operating system, or a
    // message at the C string, where the text says more.
    bool string(string_t& s) override {
        place();
        if (s.find('\0') == std::string::npos) return true;
        problem = path_here() + ": a string holds the character U+0000, which no value of a scene may contain";
        return false;
    }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(true); }
    bool start_array(std::size_t) override { return open(false); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool key(string_t& k) override {
        if (k.find('\0') != std::string::npos) {
            problem = path_here(frames_.size() - 1) + ": a key holds the character U+0000, which no key of a scene may contain";
            return false;
        }
        Frame& f = frames_.back();
        f.key = k;
        if (!f.keys.insert(k).second) {
            problem = path_here() + ": the key \"" + k + "\" is given twice";
            return false;
        }
        return true;
    }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

private:
    struct Frame {
        bool object;
        std::set<std::string> keys;
        std::string key;      // the member being read (objects)
        std::size_t next = 0; // the index of the next element (arrays)
        std::size_t index = 0;
    };
    std::vector<Frame> frames_;

    // A value starts: in an array it takes the next index.
    void place() {
        if (!frames_.empty() && !frames_.back().object) frames_.back().index = frames_.back().next++;
    }
    bool value() {
        place();
        return true;
    }
    bool open(bool object) {
        place();
        if (int(frames_.size()) >= max_json_depth) {
            problem = path_here() + ": nested deeper than " + std::to_string(max_json_depth) + " levels";
            return false;
        }
        frames_.push_back({object, {}, {}, 0, 0});
        return true;
    }
    bool close() {
        frames_.pop_back();
        return true;
    }
    // The JSON path of the current place, as the loader's messages write it
    // (lights[2].cutoff), or with `depth` that of the value its first `depth`
    // levels lead to.
    std::string path_here(std::size_t depth = std::size_t(-1)) const {
        std::string p;
        for (std::size_t i = 0; i < std::min(depth, frames_.size()); ++i)
            p = frames_[i].object ? join_path(p, frames_[i].key) : index_path(p, frames_[i].index);
        if (p.empty()) return "(top level)";
        // A path hundreds of levels deep says nothing more than its start.
        return p.size() > 80 ? p.substr(0, 77) + "..." : p;
    }
};

Json dom_parse(std::string_view text, const std::string& label) {
    try {
        return Json::parse(text);
    } catch (const Json::parse_error& e) {
        std::string what = e.what();
        if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        throw InputError(label + ": invalid JSON: " + what);
    } catch (const Json::out_of_range& e) {
        // A number too large for a double (1e999): the parser names the
        // token but not its place, so find the place.
        std::string what = e.what(), where;
        const auto q0 = what.find('\''), q1 = what.rfind('\'');
        if (q0 != std::string::npos && q1 > q0) {
            const auto at = text.find(what.substr(q0 + 1, q1 - q0 - 1));
            if (at != std::string::npos)
                where = "line " + std::to_string(1 + std::count(text.begin(), text.begin() + long(at), '\n')) + ": ";
        }
        if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
        throw InputError(label + ": invalid JSON: " + where + what + " (numbers must be finite)");
    }
}

}  // namespace

Json parse_json_text(std::string_view text, const std::string& label) {
    // The parser takes a NUL byte for the end of the input and would ignore
    // whatever follows it.
    if (const auto nul = text.find('\0'); nul != std::string_view::npos)
        throw InputError(label + ": invalid JSON: line " +
                         std::to_string(1 + std::count(text.begin(), text.begin() + long(nul), '\n')) +
                         ": a NUL byte (at byte " + std::to_string(nul) + ")");
    Checker c;
    Json::sax_parse(text, &c, nlohmann::detail::input_format_t::json, true, false);
    if (!c.problem.empty()) throw InputError(label + ": " + c.problem);
    return dom_parse(text, label);
}

bool is_json_text(std::string_view text) {
    Checker c;
    return Json::sax_parse(text, &c, nlohmann::detail::input_format_t::json, true, false) || !c.problem.empty();
}

}  // namespace glanz
