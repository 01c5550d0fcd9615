#include "render/compare.h"

#include "core/atomic_file.h"
#include "core/image_plugin.h"

#include <cstdio>

namespace glanz {

// The comparison is OpenImageIO's (oiio/compare.cpp); the difference image
// is written here, as every output is (core/atomic_file.h).
CompareReport compare_images(const CompareOptions& o) {
    if (!o.difference.empty()) {
        std::vector<CommandFile> reads;
        for (const std::filesystem::path& in : {o.a, o.b, o.edges_from})
            if (!in.empty()) reads.push_back({in, in.string() + ", which the comparison reads", ""});
        check_writes({{o.difference, "", "--diff " + o.difference.string()}}, reads);
    }
    std::vector<unsigned char> difference;
    const CompareReport r = image_plugin().compare(o, &difference);
    if (!o.difference.empty()) write_file_atomically(o.difference, difference);
    return r;
}

std::string format_report(const CompareOptions& o, const CompareReport& r) {
    std::string s = o.a.string() + " vs " + o.b.string() + ": " + std::to_string(r.width) + "x" +
                     std::to_string(r.height) + "\n";
    char line[160];
    std::snprintf(line, sizeof line, "  %-8s %12s %12s %12s\n", "channel", "max", "mean", "rmse");
    s += line;
    for (const ChannelError& e : r.channels) {
        std::snprintf(line, sizeof line, "  %-8s %12.4e %12.4e %12.4e\n", e.name.c_str(), e.max, e.mean, e.rmse);
        s += line;
    }
    const double within = r.compared > 0 ? 100.0 * double(r.compared - r.outside) / double(r.compared) : 100.0;
    std::snprintf(line, sizeof line, "  within %.6g: %lld of %lld pixels (%.4f %%)", o.tolerance,
                  r.compared - r.outside, r.compared, within);
    s += line;
    if (o.edge_pixels > 0) {
        std::snprintf(line, sizeof line, "; %lld pixels within %d px of an edge left out", r.masked, o.edge_pixels);
        s += line;
    }
    s += "\n";
    if (o.fail_percent) {
        std::snprintf(line, sizeof line, "  %s: %.4f %% outside, %.4g %% allowed\n", r.failed ? "FAIL" : "PASS",
                      100.0 - within, *o.fail_percent);
        s += line;
    }
    return s;
}

}  // namespace glanz
