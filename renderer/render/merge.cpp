#include "render/merge.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_plugin.h"
#include "render/image_output.h"
#include "render/run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>

namespace glanz {

std::string scene_hash(const std::string& settings_json) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const unsigned char c : settings_json) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
    return text;
}

std::string tonemap_name(Tonemap t) { return std::string(tonemap_names[int(t)]); }

std::string exposure_text(float stops) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", double(stops));  // round-trips a float
    return text;
}

std::optional<Tonemap> tonemap_of_name(const std::string& name) {
    for (int k = 0; k < int(std::size(tonemap_names)); ++k)
        if (name == tonemap_names[k]) return Tonemap(k);
    return std::nullopt;
}

void check_region(const PixelWindow& r, int width, int height) {
    if (r.x0 < 0 || r.x0 >= r.x1 || r.x1 > width || r.y0 < 0 || r.y0 >= r.y1 || r.y1 > height)
        throw InputError("--region " + std::to_string(r.x0) + "," + std::to_string(r.y0) + "," + std::to_string(r.x1) +
                         "," + std::to_string(r.y1) + ": must lie in the " + std::to_string(width) + "x" +
                         std::to_string(height) + " image, with 0 <= x0 < x1 <= " + std::to_string(width) +
                         " and 0 <= y0 < y1 <= " + std::to_string(height));
}

namespace {

std::string window_text(const PixelWindow& w) {
    return std::to_string(w.x0) + "," + std::to_string(w.y0) + "," + std::to_string(w.x1) + "," + std::to_string(w.y1);
}

// A part's header: what must agree across the parts, and where its pixels go.
struct Part {
    std::filesystem::path path;
    PixelWindow data;                 // in the pixels of the full image
    int full_width = 0, full_height = 0;
    std::vector<std::string> channels;
    std::string scene, settings, hash, options, tonemap, exposure_text, encoding_text, bits_text;
    float exposure = 0;
    Encoding encoding = Encoding::srgb;
    int bits = 8;
    nlohmann::ordered_json stats;
};

Part read_header(const std::filesystem::path& path) {
    const std::string name = path.string();
    ImageIn spec;
    std::string why;
    if (!image_plugin().read(path, false, spec, why))
        throw InputError(name + ": not a glanz part: cannot read it as an image (" + why + ")");
    if (spec.format != "openexr") throw InputError(name + ": not a glanz part: not an EXR (" + spec.format + ")");
    Part p;
    p.path = path;
    const auto text = [&](const char* key) {
        const std::string* v = spec.attribute(key);
        if (!v) throw InputError(name + ": not a glanz part: its header has no " + key);
        return *v;
    };
    p.scene = text("glanz:scene");
    p.settings = text("glanz:settings");
    p.hash = text(part_attr::scene_hash);
    p.options = text(part_attr::options);
    p.tonemap = text(part_attr::tonemap);
    if (!tonemap_of_name(p.tonemap))
        throw InputError(name + ": not a glanz part: unknown " + part_attr::tonemap + " \"" + p.tonemap + "\"");
    p.exposure_text = text(part_attr::exposure);
    char* end = nullptr;
    p.exposure = std::strtof(p.exposure_text.c_str(), &end);
    if (p.exposure_text.empty() || *end != '\0' || !(std::fabs(p.exposure) <= 64))
        throw InputError(name + ": not a glanz part: " + part_attr::exposure + " \"" + p.exposure_text +
                         "\" is not a number of stops in [-64, 64]");
    p.encoding_text = text(part_attr::encoding);
    const auto* e = std::find(std::begin(encoding_names), std::end(encoding_names), p.encoding_text);
    if (e == std::end(encoding_names))
        throw InputError(name + ": not a glanz part: unknown " + part_attr::encoding + " \"" + p.encoding_text + "\"");
    p.encoding = Encoding(e - std::begin(encoding_names));
    p.bits_text = text(part_attr::bits);
    if (p.bits_text != "8" && p.bits_text != "16")
        throw InputError(name + ": not a glanz part: " + part_attr::bits + " \"" + p.bits_text + "\" is neither 8 nor 16");
    p.bits = p.bits_text == "16" ? 16 : 8;
    p.stats = nlohmann::ordered_json::parse(text(part_attr::stats), nullptr, false);
    if (!p.stats.is_object()) throw InputError(name + ": not a glanz part: its " + part_attr::stats + " is not a JSON object");
    if (spec.deep || spec.full_x != 0 || spec.full_y != 0 || spec.x < 0 || spec.y < 0 ||
        spec.x + spec.width > spec.full_width || spec.y + spec.height > spec.full_height || spec.z != 0 || spec.depth != 1)
        throw InputError(name + ": not a glanz part: its data window " + std::to_string(spec.x) + "," +
                         std::to_string(spec.y) + "," + std::to_string(spec.x + spec.width) + "," +
                         std::to_string(spec.y + spec.height) + " is not within a display window from 0,0");
    p.data = {spec.x, spec.y, spec.x + spec.width, spec.y + spec.height};
    p.full_width = spec.full_width;
    p.full_height = spec.full_height;
    p.channels = spec.channel_names;
    return p;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
}

// Refuses a part that is not of the first part's render.
void check_compatible(const Part& a, const Part& b) {
    const std::string both = a.path.string() + " and " + b.path.string();
    if (a.hash != b.hash)
        throw InputError(both + ": parts of different scenes (scene hash " + a.hash + " vs " + b.hash + ")");
    if (a.options != b.options)
        throw InputError(both + ": parts rendered with different options (" + a.options + " vs " + b.options + ")");
    if (a.full_width != b.full_width || a.full_height != b.full_height)
        throw InputError(both + ": parts of different image sizes (display window " + std::to_string(a.full_width) +
                         "x" + std::to_string(a.full_height) + " vs " + std::to_string(b.full_width) + "x" +
                         std::to_string(b.full_height) + ")");
    if (a.channels != b.channels)
        throw InputError(both + ": parts with different channels (" + joined(a.channels) + " vs " + joined(b.channels) +
                         ")");
}

// The largest rectangle of pixels in no part that starts at the first such
// pixel (in reading order), to name in the message; none when all are covered.
std::optional<PixelWindow> first_gap(const std::vector<int>& owner, int w, int h) {
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (owner[std::size_t(y) * w + x] >= 0) continue;
            PixelWindow r{x, y, x + 1, y + 1};
            while (r.x1 < w && owner[std::size_t(y) * w + r.x1] < 0) ++r.x1;
            const auto row_free = [&](int yy) {
                for (int xx = r.x0; xx < r.x1; ++xx)
                    if (owner[std::size_t(yy) * w + xx] >= 0) return false;
                return true;
            };
            while (r.y1 < h && row_free(r.y1)) ++r.y1;
            return r;
        }
    return std::nullopt;
}

// The merged channels as a film, layer by layer as write_image names them
// (render/film.h, for_each_layer), so that it writes them back the same.
Film film_of(const Part& p, const std::vector<float>& px) {
    Film f;
    f.width = p.full_width;
    f.height = p.full_height;
    const std::size_t n = std::size_t(f.width) * std::size_t(f.height), nc = p.channels.size();
    std::map<std::string, std::size_t> index;
    for (std::size_t c = 0; c < nc; ++c) index[p.channels[c]] = c;
    while (index.count("light" + std::to_string(f.lights.size()) + ".R")) f.lights.emplace_back();
    std::size_t used = 0;
    // A layer is read when all of its channels are there.
    for_each_layer(f, [&](const std::string&, const std::string& prefix, auto channels, auto& layer) {
        std::vector<std::size_t> at;
        for (const char* c : channels) {
            const auto it = index.find(prefix + c);
            if (it == index.end()) return;
            at.push_back(it->second);
        }
        used += at.size();
        layer.resize(n);
        float* dst = reinterpret_cast<float*>(layer.data());
        for (std::size_t k = 0; k < n; ++k)
            for (std::size_t c = 0; c < at.size(); ++c) dst[k * at.size() + c] = px[k * nc + at[c]];
    });
    if (f.color.empty()) throw InputError(p.path.string() + ": not a glanz part: no R, G and B channels");
    if (used != nc)
        throw InputError(p.path.string() + ": not a glanz part: channels glanz does not write (" + joined(p.channels) + ")");
    return f;
}

// The parts' stats: counts and times summed, the rate of the sums; what
// describes the image from the first part.
nlohmann::ordered_json summed_stats(const std::vector<Part>& parts) {
    using P = nlohmann::ordered_json::json_pointer;
    nlohmann::ordered_json j = parts[0].stats;
    const auto sum = [&](const P& at, auto zero) {
        decltype(zero) s = zero;
        for (const Part& p : parts) {
            if (!p.stats.contains(at) || !p.stats[at].is_number())
                throw InputError(p.path.string() + ": not a glanz part: its stats have no number at " + at.to_string());
            s += p.stats[at].template get<decltype(zero)>();
        }
        j[at] = s;
    };
    for (const char* k : {"load", "bvh", "render", "write", "total"}) sum(P(std::string("/time/") + k), 0.0);
    for (const char* k : {"/rays/primary", "/rays/shadow", "/vertex_evaluations", "/highlights", "/film_bytes"})
        sum(P(k), std::uint64_t(0));
    const double render = j["time"]["render"].get<double>();
    const double rays = double(j["rays"]["primary"].get<std::uint64_t>() + j["rays"]["shadow"].get<std::uint64_t>());
    j["mrays_per_s"] = render > 0 ? rays / render * 1e-6 : 0.0;
    j["parts"] = parts.size();
    return j;
}

}  // namespace

void run_merge(const MergeConfig& c) {
    check_output_path(c.output);  // fail before reading, not after
    if (c.parts.empty()) throw InputError("merge: no parts given");
    std::vector<CommandFile> writes{{c.output, "the -o image " + c.output.string(), "-o " + c.output.string()}};
    if (c.stats && *c.stats != "-") {
        (void)resolve_output_target(*c.stats);
        writes.push_back({*c.stats, "the --stats file " + c.stats->string(), "--stats " + c.stats->string()});
    }
    std::vector<CommandFile> reads;
    for (const std::filesystem::path& p : c.parts) reads.push_back({p, "the part " + p.string(), ""});
    check_writes(writes, reads);
    std::vector<Part> parts;
    for (const std::filesystem::path& path : c.parts) {
        parts.push_back(read_header(path));
        check_compatible(parts[0], parts.back());
    }
    const Part& first = parts[0];
    const int w = first.full_width, h = first.full_height;
    const std::size_t nc = first.channels.size();
    std::vector<float> image(std::size_t(w) * std::size_t(h) * nc);
    std::vector<int> owner(std::size_t(w) * std::size_t(h), -1);
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const Part& p = parts[i];
        const int pw = p.data.width(), ph = p.data.height();
        ImageIn read;
        std::string why;
        if (!image_plugin().read(p.path, true, read, why))
            throw InputError(p.path.string() + ": cannot read its pixels: " + why);
        // The file may have changed since its header was read.
        if (read.width != pw || read.height != ph || std::size_t(read.channels) != nc)
            throw InputError(p.path.string() + ": cannot read its pixels: the file changed while merging");
        const std::vector<float>& px = read.pixels;
        for (int y = 0; y < ph; ++y)
            for (int x = 0; x < pw; ++x) {
                const std::size_t k = std::size_t(p.data.y0 + y) * w + std::size_t(p.data.x0 + x);
                const float* src = &px[(std::size_t(y) * pw + x) * nc];
                float* dst = &image[k * nc];
                if (owner[k] < 0) {
                    std::memcpy(dst, src, nc * sizeof(float));
                    owner[k] = int(i);
                    continue;
                }
                // Parts may overlap where they agree, bit for bit.
                for (std::size_t ch = 0; ch < nc; ++ch)
                    if (std::memcmp(&dst[ch], &src[ch], sizeof(float)) != 0)
                        throw InputError(parts[owner[k]].path.string() + " and " + p.path.string() +
                                         ": overlapping parts differ at pixel " + std::to_string(p.data.x0 + x) + "," +
                                         std::to_string(p.data.y0 + y) + " in channel " + first.channels[ch] + " (" +
                                         std::to_string(dst[ch]) + " vs " + std::to_string(src[ch]) + ")");
            }
    }
    if (const std::optional<PixelWindow> gap = first_gap(owner, w, h)) {
        std::size_t missing = 0;
        for (const int o : owner) missing += o < 0;
        std::string names;
        for (const Part& p : parts) names += (names.empty() ? "" : ", ") + p.path.string();
        throw InputError("merge of " + names + ": " + std::to_string(missing) + " pixels of the " + std::to_string(w) +
                         "x" + std::to_string(h) + " image are in no part, among them the region " + window_text(*gap) +
                         " (x0,y0,x1,y1 as for --region)");
    }

    // Its display layer is for 8-bit outputs; a merged EXR is the whole render's.
    const Film film = film_of(first, image);
    Scene scene;  // write_image reads the tonemap from it
    scene.output.tonemap = *tonemap_of_name(first.tonemap);
    scene.output.exposure = first.exposure;
    scene.output.encoding = first.encoding;
    scene.output.bits = first.bits;
    nlohmann::ordered_json stats = summed_stats(parts);
    // A part's error estimate is of its own pixels: the whole image's comes
    // from the merged error layer.
    stats.erase("batches");
    if (stats.contains("error")) {
        if (film.error.empty()) stats.erase("error");
        else stats["error"] = error_json(estimate_error(film));
    }
    ImageMetadata meta;
    meta.attributes = {{"glanz:scene", first.scene},
                       {"glanz:settings", first.settings},
                       {part_attr::scene_hash, first.hash},
                       {part_attr::options, first.options},
                       {part_attr::tonemap, first.tonemap},
                       {part_attr::exposure, first.exposure_text},
                       {part_attr::encoding, first.encoding_text},
                       {part_attr::bits, first.bits_text},
                       {part_attr::stats, stats.dump()}};
    write_image(film, scene, c.output, meta);
    if (c.stats) write_stats_file(*c.stats, stats.dump(2) + "\n");
}

}  // namespace glanz
