// The 14 CIE test colour samples under D65, A, F2 and F11, rendered in RGB
// mode (illuminant and reflectances converted to linear sRGB) and in the
// spectral mode; CIEDE2000 per patch and illuminant between the two, the
// time ratio spectral / RGB per wavelength sampling, and the same comparison
// for a shipped scene.
//
//     tcs_chart OUT_DIR
//
// writes OUT_DIR/tcs_delta_e.md, tcs_chart.png (rows D65, A, F2, F11; left
// RGB, right spectral), cornell_rgb_vs_spectral.png, and prints the tables.
#include "core/color_space.h"
#include "render/image_output.h"
#include "render/plan.h"
#include "render/spectral.h"
#include "scene/load_scene.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string_view>
#include <sstream>
#include <string>
#include <vector>

using namespace glanz;

namespace {

constexpr int patch = 40, gap = 8, cols = 7, rows = 2;
constexpr int width = cols * (patch + gap) + gap, height = rows * (patch + gap) + gap;

// The chart: patch i at column i % 7, row i / 7, each a quad of material
// tcs i + 1 facing the orthographic camera (1 world unit = 1 pixel), lit
// head-on by a directional light of the illuminant with Y = 1.
std::string chart_json(const std::string& color, const std::string& illuminant, int scale = 1) {
    std::ostringstream j;
    j << R"({"color": )" << color << R"(, "camera": {"type": "orthographic", "eye": [)" << width / 2.0 << ", "
      << -height / 2.0 << R"(, 10], "target": [)" << width / 2.0 << ", " << -height / 2.0 << R"(, 0], "height": )" << height
      << R"(}, "image": {"width": )" << width * scale << R"(, "height": )" << height * scale << R"(, "background": 0.05},
      "materials": {)";
    for (int i = 1; i <= 14; ++i) j << (i > 1 ? ", " : "") << "\"tcs" << i << R"(": {"diffuse": {"tcs": )" << i << "}, \"ambient\": 0}";
    j << R"(}, "objects": [)";
    for (int i = 0; i < 14; ++i) {
        const int x = gap + (i % cols) * (patch + gap), y = gap + (i / cols) * (patch + gap);
        j << (i ? ", " : "") << R"({"shape": "quad", "corner": [)" << x << ", " << -(y + patch) << R"(, 0], "edge1": [)" << patch
          << R"(, 0, 0], "edge2": [0, )" << patch << R"(, 0], "material": "tcs)" << i + 1 << "\"}";
    }
    j << R"(], "lights": [{"type": "directional", "direction": [0, 0, -1], "shadows": false, "intensity": {"illuminant": ")"
      << illuminant << R"("}}]})";
    return j.str();
}

Scene load(const std::string& text) { return load_scene_json(Json::parse(text), "chart.json", "."); }

struct Timed {
    Film film;
    double seconds = 0;
};

// The film and the best of `repeats` render times (the machine is shared).
Timed render_timed(const Scene& scene, int repeats = 1) {
    const Accel accel(scene, accel_options(scene));
    const Plan plan = make_plan(scene);
    Timed t;
    t.seconds = 1e30;
    for (int r = 0; r < repeats; ++r) {
        RenderStats rs;
        const auto t0 = std::chrono::steady_clock::now();
        t.film = scene.spectral ? render_spectral(scene, accel, plan, {}, rs) : render(scene, accel, plan, {}, rs);
        t.seconds = std::min(t.seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return t;
}

// The mean linear sRGB of patch i (its inner 32 x 32 pixels).
glm::dvec3 patch_mean(const Film& f, int i, int scale = 1) {
    const int x0 = (gap + (i % cols) * (patch + gap) + 4) * scale, y0 = (gap + (i / cols) * (patch + gap) + 4) * scale;
    glm::dvec3 sum(0);
    int n = 0;
    for (int y = y0; y < y0 + (patch - 8) * scale; ++y)
        for (int x = x0; x < x0 + (patch - 8) * scale; ++x, ++n) {
            const Color c = f.color[f.index(x, y)];
            sum += glm::dvec3(c.r, c.g, c.b);
        }
    return sum / double(n);
}

glm::dvec3 lab_of_rgb(const glm::dvec3& rgb, const glm::dvec3& white) {
    return xyz_to_lab(rgb_to_xyz(srgb_color_space(), rgb), white);
}

// Films side by side into one, `gap_px` apart, rows of two.
Film mosaic(const std::vector<std::pair<const Film*, const Film*>>& rows_of, int gap_px) {
    const Film& a = *rows_of[0].first;
    Film out;
    out.width = 2 * a.width + 3 * gap_px;
    out.height = int(rows_of.size()) * (a.height + gap_px) + gap_px;
    out.color.assign(std::size_t(out.width) * out.height, Color(1.f));
    for (std::size_t r = 0; r < rows_of.size(); ++r)
        for (int side = 0; side < 2; ++side) {
            const Film& f = side ? *rows_of[r].second : *rows_of[r].first;
            const int ox = gap_px + side * (f.width + gap_px), oy = gap_px + int(r) * (f.height + gap_px);
            for (int y = 0; y < f.height; ++y)
                for (int x = 0; x < f.width; ++x) out.color[out.index(ox + x, oy + y)] = f.color[f.index(x, y)];
        }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    const char* usage = "usage: tcs_chart OUT_DIR\n";
    if (argc == 2 && (std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h")) {
        std::printf("%s\nRenders the 14 CIE test colour samples under D65, A, F2 and F11 in RGB and in the\n"
                    "spectral mode and writes OUT_DIR/tcs_delta_e.md (CIEDE2000 per patch and the time\n"
                    "ratios), tcs_chart.png and cornell_rgb_vs_spectral.png.\n", usage);
        return 0;
    }
    if (argc != 2 || argv[1][0] == '-') {
        std::fprintf(stderr, "%s", usage);
        return 2;
    }
    const std::string out_dir = argv[1];
    const SpectralBins bins = make_spectral_bins(5.0);
    const char* bins5 = R"({"mode": "spectral", "wavelengths": {"bins": 5}})";
    std::ostringstream md;
    try {
        // ---- ΔE2000 per patch and illuminant -------------------------------
        const std::vector<std::string> illuminants = {"D65", "A", "F2", "F11"};
        std::vector<Film> rgb_films, spectral_films;
        md << "| TCS | " ;
        for (const std::string& il : illuminants) md << il << " | ";
        md << "\n|---|";
        for (std::size_t k = 0; k < illuminants.size(); ++k) md << "---|";
        md << "\n";
        std::vector<std::vector<double>> de(14, std::vector<double>(illuminants.size()));
        std::vector<double> worst_truth(illuminants.size(), 0.0);
        for (std::size_t k = 0; k < illuminants.size(); ++k) {
            const Scene rgb = load(chart_json("\"rgb\"", illuminants[k]));
            const Scene spec = load(chart_json(bins5, illuminants[k]));
            rgb_films.push_back(render_timed(rgb).film);
            spectral_films.push_back(render_timed(spec).film);
            const Spectrum illum = normalize_luminance(make_cie_illuminant(illuminants[k]), bins);
            const glm::dvec3 white = spectrum_to_xyz(illum, bins);  // the white reflector under it, Y = 1
            for (int i = 0; i < 14; ++i) {
                const glm::dvec3 lab_rgb = lab_of_rgb(patch_mean(rgb_films.back(), i), white);
                const glm::dvec3 lab_spec = lab_of_rgb(patch_mean(spectral_films.back(), i), white);
                de[i][k] = delta_e_2000(lab_rgb, lab_spec);
                // The spectral render against the CIE object colour: only
                // float and quadrature error.
                const glm::dvec3 truth = xyz_to_lab(reflectance_to_xyz(make_tcs_spectrum(i + 1), illum, bins), white);
                worst_truth[k] = std::max(worst_truth[k], delta_e_2000(truth, lab_spec));
            }
        }
        std::vector<double> mean(illuminants.size(), 0.0), worst(illuminants.size(), 0.0);
        for (int i = 0; i < 14; ++i) {
            md << "| " << i + 1 << " | ";
            for (std::size_t k = 0; k < illuminants.size(); ++k) {
                char buf[32];
                std::snprintf(buf, sizeof buf, "%.2f", de[i][k]);
                md << buf << " | ";
                mean[k] += de[i][k] / 14;
                worst[k] = std::max(worst[k], de[i][k]);
            }
            md << "\n";
        }
        char buf[512];
        md << "| **mean** | ";
        for (double m : mean) { std::snprintf(buf, sizeof buf, "**%.2f**", m); md << buf << " | "; }
        md << "\n| **max** | ";
        for (double m : worst) { std::snprintf(buf, sizeof buf, "**%.2f**", m); md << buf << " | "; }
        md << "\n\nSpectral render against the CIE object colour (reflectance_to_xyz), max ΔE2000 over the 14 patches: ";
        for (std::size_t k = 0; k < illuminants.size(); ++k) {
            std::snprintf(buf, sizeof buf, "%s %.1e%s", illuminants[k].c_str(), worst_truth[k], k + 1 < illuminants.size() ? ", " : ".\n");
            md << buf;
        }
        // Stratified wavelengths (seeds 0 ... 7) against the 5 nm bins. Each
        // pixel sample has its own hero wavelength, so a patch's mean averages
        // the 1600 different wavelength sets of its pixels.
        md << "\nStratified wavelengths against the 5 nm bins, ΔE2000 of the patch means over the 14 "
              "patches and 8 seeds (mean / max), 1 sample per pixel:\n\n| wavelengths per sample | ";
        for (const std::string& il : illuminants) md << il << " | ";
        md << "\n|---|---|---|---|---|\n";
        for (int count : {4, 8, 16}) {
            {
                md << "| " << count << " | ";
                for (std::size_t k = 0; k < illuminants.size(); ++k) {
                    const Spectrum illum = normalize_luminance(make_cie_illuminant(illuminants[k]), bins);
                    const glm::dvec3 white = spectrum_to_xyz(illum, bins);
                    double sum = 0, top = 0;
                    for (int seed = 0; seed < 8; ++seed) {
                        const std::string mode = R"({"mode": "spectral", "wavelengths": {"stratified": )" +
                                                 std::to_string(count) + R"(, "seed": )" + std::to_string(seed) + "}}";
                        const Film f = render_timed(load(chart_json(mode, illuminants[k]))).film;
                        for (int i = 0; i < 14; ++i) {
                            const double d = delta_e_2000(lab_of_rgb(patch_mean(f, i), white),
                                                          lab_of_rgb(patch_mean(spectral_films[k], i), white));
                            sum += d / (14 * 8);
                            top = std::max(top, d);
                        }
                    }
                    std::snprintf(buf, sizeof buf, "%.2f / %.2f | ", sum, top);
                    md << buf;
                }
                md << "\n";
            }
        }
        std::vector<std::pair<const Film*, const Film*>> pairs;
        for (std::size_t k = 0; k < illuminants.size(); ++k) pairs.push_back({&rgb_films[k], &spectral_films[k]});
        const Scene any = load(chart_json("\"rgb\"", "D65"));
        write_image(mosaic(pairs, 8), any, out_dir + "/tcs_chart.png", {});

        // ---- time ratio --------------------------------------------------
        md << "\n| wavelengths | passes | RGB ms | spectral ms | ratio | per pass / RGB |\n|---|---|---|---|---|---|\n";
        const int scale = 4;  // 1376 x 416 pixels, so that a frame takes measurable time
        const Scene rgb_scene = load(chart_json("\"rgb\"", "F11", scale));
        const std::vector<std::pair<std::string, std::string>> modes = {
            {"bins 10 nm", R"({"mode": "spectral", "wavelengths": {"bins": 10}})"},
            {"bins 5 nm", bins5},
            {"stratified 4", R"({"mode": "spectral", "wavelengths": {"stratified": 4}})"},
            {"stratified 8", R"({"mode": "spectral", "wavelengths": {"stratified": 8}})"},
            {"stratified 16", R"({"mode": "spectral", "wavelengths": {"stratified": 16}})"}};
        const auto time_row = [&](const std::string& name, const Scene& rgb, const Scene& s) {
            // The RGB frame is timed next to each spectral one: the machine's
            // load drifts between them otherwise.
            const double t_rgb = render_timed(rgb, 7).seconds;
            const double t = render_timed(s, 5).seconds;
            const int passes = spectral_pass_count(s.spectral->wavelengths);
            std::snprintf(buf, sizeof buf, "| %s | %d | %.1f | %.1f | %.2f | %.2f |\n", name.c_str(), passes,
                          t_rgb * 1e3, t * 1e3, t / t_rgb, t / t_rgb / double(passes));
            md << buf;
        };
        for (const auto& [name, mode] : modes)
            time_row("chart 1376 × 416, " + name, rgb_scene, load(chart_json(mode, "F11", scale)));
        // The shipped spectral Cornell box (a 2700 K black body, shadows, a
        // specular sphere) at 256 × 256 and 4 samples per pixel.
        const std::string blackbody = std::string(GLANZ_SOURCE_DIR) + "/scenes/spectral/cornell_blackbody.json";
        LoadOptions small;
        small.overrides = {"image.width=256", "image.height=256", "image.spp=4"};
        LoadOptions small_rgb = small;
        small_rgb.overrides.push_back("color=\"rgb\"");
        const Scene bb_rgb = load_scene(blackbody, small_rgb);
        for (const auto& [name, mode] : modes) {
            LoadOptions o = small;
            o.overrides.push_back("color=" + mode);
            // The scene's white balance stays A.
            o.overrides.push_back("color.white_balance=\"A\"");
            time_row("cornell_blackbody 256², spp 4, " + name, bb_rgb, load_scene(blackbody, o));
        }

        // ---- a shipped scene both ways ---------------------------------------
        LoadOptions rgb_opt, spec_opt;
        rgb_opt.overrides = {"image.width=320", "image.height=320"};
        spec_opt.overrides = rgb_opt.overrides;
        spec_opt.overrides.push_back(std::string("color=") + bins5);
        const std::string cornell = std::string(GLANZ_SOURCE_DIR) + "/scenes/cornell_point.json";
        const Scene c_rgb = load_scene(cornell, rgb_opt), c_spec = load_scene(cornell, spec_opt);
        const Timed a = render_timed(c_rgb, 3), b = render_timed(c_spec, 3);
        write_image(mosaic({{&a.film, &b.film}}, 8), c_rgb, out_dir + "/cornell_rgb_vs_spectral.png", {});
        const glm::dvec3 white = rgb_to_xyz(srgb_color_space(), glm::dvec3(1.0));
        double sum = 0, max_de = 0;
        for (std::size_t i = 0; i < a.film.color.size(); ++i) {
            const Color p = a.film.color[i], q = b.film.color[i];
            const double d = delta_e_2000(lab_of_rgb({p.r, p.g, p.b}, white), lab_of_rgb({q.r, q.g, q.b}, white));
            sum += d;
            max_de = std::max(max_de, d);
        }
        std::snprintf(buf, sizeof buf,
                      "\nscenes/cornell_point.json, 320 x 320, spp 4, RGB vs spectral (bins 5 nm): ΔE2000 mean %.3f, "
                      "max %.3f over the pixels (white: sRGB white, Y = 1); render %.0f ms vs %.0f ms (ratio %.1f).\n",
                      sum / double(a.film.color.size()), max_de, a.seconds * 1e3, b.seconds * 1e3, b.seconds / a.seconds);
        md << buf;
    } catch (const InputError& e) {
        std::fprintf(stderr, "tcs_chart: %s\n", e.what());
        return 2;
    }
    std::ofstream(out_dir + "/tcs_delta_e.md") << md.str();
    std::fputs(md.str().c_str(), stdout);
    return 0;
}
