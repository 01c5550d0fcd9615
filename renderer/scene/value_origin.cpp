#include "scene/value_origin.h"

#include <algorithm>

namespace glanz {

const ValueOrigin* origin_of(const std::vector<ValueOrigin>& origins, const std::string& path) {
    const ValueOrigin* best = nullptr;
    for (const ValueOrigin& o : origins) {
        // A prefix at a boundary of components: lights[1] holds lights[1].cutoff, not lights[10].
        const bool holds = path.compare(0, o.path.size(), o.path) == 0 &&
                           (path.size() == o.path.size() || path[o.path.size()] == '.' || path[o.path.size()] == '[' ||
                            o.path.empty());
        if (holds && (!best || o.path.size() >= best->path.size())) best = &o;
    }
    return best;
}

std::string value_place(const std::vector<ValueOrigin>& origins, const std::string& file, const std::string& path,
                        const std::vector<std::string>& others) {
    std::vector<std::string> options;
    auto add = [&](const std::string& p) {
        const ValueOrigin* o = origin_of(origins, p);
        if (o && std::find(options.begin(), options.end(), o->option) == options.end()) options.push_back(o->option);
    };
    add(path);
    for (const std::string& p : others) add(p);
    std::string named;
    for (const std::string& o : options) named += (named.empty() ? "" : ", ") + o;
    const std::string place = file + ": " + (path.empty() ? std::string("(top level)") : path);
    return named.empty() ? place : named + " on " + place;
}

}  // namespace glanz
