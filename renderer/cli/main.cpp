// The glanz command line: argument parsing only; the work is in the library.
#include "core/error.h"
#include "scene/ies.h"
#include "render/ies_plot.h"
#include "render/image_output.h"
#include "render/merge.h"
#include "render/run.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <exception>
#include <string>
#include <string_view>

namespace {

constexpr const char* usage = R"(glanz - a renderer for local illumination

Usage:
  glanz render SCENE.json -o OUT.(exr|png|jpg|tif) [options]
  glanz info SCENE.json [--set KEY=VALUE]... [--shading ALG] [--spp N]
  glanz merge PART.exr... -o OUT.(exr|png|jpg|tif) [--stats FILE.json]
  glanz ies FILE.ies [-o PLOT.png]   (default plot: NAME_polar.png here)
  glanz --help | --version

render options:
  -o, --output FILE     the image to write (required). EXR is linear float
                        with all AOV layers; PNG, JPEG and TIFF are 8-bit sRGB
                        after the scene's tonemap (clamp or preserve-hue)
  --spp N               samples per pixel, a square number in [1, 4096]:
                        1 = pixel centre, n*n = n x n stratified samples,
                        box-filtered
  --shading ALG         flat, gouraud or phong, for every object (the
                        options in the scene's shading objects stay)
  --set KEY=VALUE       override a scene value by its JSON path, e.g.
                        --set lights.1.intensity=5 --set image.width=320
                        --set 'materials.red.diffuse=[1,0,0]'. VALUE is JSON,
                        or a plain string. May be repeated; applied in order
  --seed N              the seed of every random choice (pixel jitter, light
                        samples, wavelengths): another seed gives an
                        independent image; 0 (default) the usual one
  --threads N           render threads (default: all cores); the image is
                        bit-identical for every N
  --stats FILE.json     write timings and ray counts as JSON ('-': to
                        standard output); not the image or the scene file
  --quiet               no progress bar and no warnings on stderr
  --region X0,Y0,X1,Y1  render only the pixels x0 <= x < x1, y0 <= y < y1 of
                        the image (EXR only): the file keeps the whole image
                        as its display window and the region as its data
                        window; every pixel equals that of the whole render

merge assembles the EXR parts of one render (from --region, any split, with
overlaps allowed where they agree) into the whole image with every layer,
written as render writes it (PNG, JPEG and TIFF after the scene's tonemap).
It refuses parts of different scenes or options, a pixel in no part, and
overlapping parts that differ. --stats writes the parts' stats summed.

ies prints an IES LM-63 file's summary (version, symmetry, angles, peak
candela, total lumens by integration against the lumens the file states) and
writes its polar candela plot (C 0/180 red, C 90/270 blue, nadir down).

info prints what the scene needs and what the renderer will therefore run:
geometry and light counts, shadows, specular, supersampling, AOVs, memory.

Outputs are written whole or not at all: an earlier file stays as it was
when a write fails. A symbolic link is written through; FIFOs and devices
are refused.

Exit status: 0 success, 2 bad input (scene, files, arguments) or an output
that cannot be written (a full disk, an unwritable place), 1 internal failure.
)";

struct UsageError {
    std::string what;
};

std::string_view take_value(int argc, char** argv, int& i) {
    if (i + 1 >= argc) throw UsageError{std::string(argv[i]) + " needs a value"};
    return argv[++i];
}

int parse_int(std::string_view flag, std::string_view v, int lo, int hi) {
    try {
        std::size_t used = 0;
        const long x = std::stol(std::string(v), &used);
        if (used != v.size() || x < lo || x > hi) throw 0;
        return int(x);
    } catch (...) {
        throw UsageError{std::string(flag) + ": expected an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got \"" + std::string(v) + "\""};
    }
}

int run_ies(int argc, char** argv) {
    std::string file, plot;
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "-o" || a == "--output") {
            if (!plot.empty()) throw UsageError{std::string(a) + " given twice"};
            plot = std::string(take_value(argc, argv, i));
        }
        else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option \"" + std::string(a) + "\" for ies"};
        else if (file.empty()) file = std::string(a);
        else throw UsageError{"unexpected argument \"" + std::string(a) + "\""};
    }
    if (file.empty()) throw UsageError{"missing FILE.ies"};
    // Without -o the plot goes to the current directory, not beside the
    // file, whose folder may not be writable (/usr/share/...).
    if (plot.empty()) plot = std::filesystem::path(file).stem().string() + "_polar.png";
    if (glanz::check_output_path(plot) != glanz::ImageFormat::png) throw UsageError{"the plot is written as PNG: " + plot};
    const glanz::IesProfile profile = glanz::load_ies(file);
    std::fputs(glanz::ies_summary(profile).c_str(), stdout);
    glanz::write_ies_polar_plot(profile, plot);
    std::printf("  polar plot: %s\n", plot.c_str());
    return 0;
}

// --region X0,Y0,X1,Y1 of render; false for any other argument. The window's
// place in the image is checked once the scene's size is known.
bool parse_region_option(std::string_view a, int argc, char** argv, int& i, glanz::RunConfig& c) {
    if (a != "--region") return false;
    if (c.region) throw UsageError{"--region given twice"};
    const std::string v(take_value(argc, argv, i));
    int x[4];
    std::size_t at = 0;
    for (int k = 0; k < 4; ++k) {
        const std::size_t end = k < 3 ? v.find(',', at) : v.size();
        if (end == std::string::npos || v.find_first_not_of("0123456789", at) < end || end == at || end - at > 5)
            throw UsageError{"--region: expected X0,Y0,X1,Y1 (four integers in pixels), got \"" + v + "\""};
        x[k] = std::stoi(v.substr(at, end - at));
        at = end + 1;
    }
    if (x[0] >= x[2] || x[1] >= x[3])
        throw UsageError{"--region: expected x0 < x1 and y0 < y1, got \"" + v + "\""};
    c.region = glanz::PixelWindow{x[0], x[1], x[2], x[3]};
    return true;
}

// glanz merge PART.exr... -o OUT [--stats FILE]
int run_merge(int argc, char** argv) {
    glanz::MergeConfig c;
    bool have_output = false;
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "-o" || a == "--output") {
            if (have_output) throw UsageError{std::string(a) + " given twice"};
            c.output = std::string(take_value(argc, argv, i));
            have_output = true;
        } else if (a == "--stats") {
            if (c.stats) throw UsageError{"--stats given twice"};
            c.stats = std::string(take_value(argc, argv, i));
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError{"unknown option \"" + std::string(a) + "\" for merge"};
        } else {
            c.parts.emplace_back(a);
        }
    }
    if (c.parts.empty()) throw UsageError{"missing PART.exr"};
    if (!have_output) throw UsageError{"missing -o OUT"};
    glanz::run_merge(c);
    return 0;
}

int run(int argc, char** argv) {
    if (argc < 2) throw UsageError{"missing command"};
    const std::string_view cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::fputs(usage, stdout);
        return 0;
    }
    if (cmd == "--version") {
        std::puts("glanz 0.1");
        return 0;
    }
    if (cmd == "ies") return run_ies(argc, argv);
    if (cmd == "merge") return run_merge(argc, argv);
    if (cmd != "render" && cmd != "info") throw UsageError{"unknown command \"" + std::string(cmd) + "\""};

    glanz::RunConfig c;
    bool have_scene = false, have_output = false;
    for (int i = 2; i < argc; ++i) {
        const std::string_view a = argv[i];
        if ((a == "-o" || a == "--output") && cmd == "render") {
            if (have_output) throw UsageError{std::string(a) + " given twice"};
            c.output = std::string(take_value(argc, argv, i));
            have_output = true;
        } else if (a == "--spp") {
            // The range and the square of image.spp, stated for the option.
            const std::string_view v = take_value(argc, argv, i);
            const std::string expected = "--spp: expected a square number in [1, " + std::to_string(glanz::max_spp) +
                                         "] (n*n stratified samples), got \"" + std::string(v) + "\"";
            int spp = 0;
            try {
                spp = parse_int(a, v, 1, glanz::max_spp);
            } catch (const UsageError&) {
                throw UsageError{expected};
            }
            int n = 1;
            while (n * n < spp) ++n;
            if (n * n != spp) throw UsageError{expected};
            c.load.overrides.push_back("image.spp=" + std::to_string(spp));
        } else if (a == "--shading") {
            const std::string_view v = take_value(argc, argv, i);
            if (v == "flat") c.load.shading = glanz::ShadingAlgorithm::flat;
            else if (v == "gouraud") c.load.shading = glanz::ShadingAlgorithm::gouraud;
            else if (v == "phong") c.load.shading = glanz::ShadingAlgorithm::phong;
            else throw UsageError{"--shading: expected flat, gouraud or phong, got \"" + std::string(v) + "\""};
        } else if (a == "--seed") {
            // image.seed: any integer a JSON number holds exactly.
            const std::string_view v = take_value(argc, argv, i);
            const bool digits = !v.empty() && v.size() <= 16 &&
                                v.find_first_not_of("0123456789") == std::string_view::npos;
            if (!digits || std::stoull(std::string(v)) > (1ull << 53))
                throw UsageError{"--seed: expected an integer in [0, 9007199254740992], got \"" + std::string(v) + "\""};
            c.load.overrides.push_back("image.seed=" + std::string(v));
        } else if (a == "--set") {
            c.load.overrides.emplace_back(take_value(argc, argv, i));
        } else if (a == "--threads" && cmd == "render") {
            c.threads = parse_int(a, take_value(argc, argv, i), 1, 4096);
        } else if (a == "--stats" && cmd == "render") {
            if (c.stats) throw UsageError{"--stats given twice"};
            c.stats = std::string(take_value(argc, argv, i));
        } else if (a == "--quiet" && cmd == "render") {
            c.quiet = true;
        } else if (cmd == "render" && parse_region_option(a, argc, argv, i, c)) {
        } else if (!a.empty() && a[0] == '-') {
            throw UsageError{"unknown option \"" + std::string(a) + "\" for " + std::string(cmd)};
        } else if (!have_scene) {
            c.scene = std::string(a);
            have_scene = true;
        } else {
            throw UsageError{"unexpected argument \"" + std::string(a) + "\""};
        }
    }
    if (!have_scene) throw UsageError{"missing SCENE.json"};
    if (cmd == "info") {
        std::fputs(glanz::run_info(c.scene, c.load).c_str(), stdout);
        return 0;
    }
    if (!have_output) throw UsageError{"missing -o OUT"};
    glanz::run_render(c);
    return 0;
}

}  // namespace

// What was printed must have reached standard output (a full disk, a closed pipe).
int flush_standard_output(int status) {
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::string why = std::strerror(errno);
        why[0] = char(std::tolower((unsigned char)why[0]));
        if (status == 0) std::fprintf(stderr, "glanz: error: standard output: %s\n", why.c_str());
        return status == 0 ? 2 : status;
    }
    return status;
}

int main(int argc, char** argv) {
    try {
        return flush_standard_output(run(argc, argv));
    } catch (const UsageError& e) {
        std::fprintf(stderr, "glanz: %s\nRun 'glanz --help' for usage.\n", e.what.c_str());
        return 2;
    } catch (const glanz::InputError& e) {
        std::fprintf(stderr, "glanz: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "glanz: internal error: %s\n", e.what());
        return 1;
    } catch (...) {
        std::fprintf(stderr, "glanz: internal error\n");
        return 1;
    }
}
