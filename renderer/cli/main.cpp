// The glanz command line: argument parsing only; the work is in the library.
#include "core/atomic_file.h"
#include "core/error.h"
#include "scene/ies.h"
#include "render/compare.h"
#include "render/ies_plot.h"
#include "render/image_output.h"
#include "render/merge.h"
#include "render/run.h"
#include "scene/overrides.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <exception>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace {

// The options of render and info that change the scene.
constexpr const char* scene_options = R"(  --spp N               samples per pixel, a square number in [1, 4096]:
                        1 = pixel centre, n*n = n x n stratified samples,
                        box-filtered
  --shading ALG         flat, gouraud or phong, for every object (the
                        options in the scene's shading objects stay)
  --set KEY=VALUE       override a scene value by its JSON path, e.g.
                        --set 'lights[1].intensity=5' --set image.width=320
                        --set 'materials.red.diffuse=[1,0,0]'. A path is
                        written as error messages print it or with dots
                        (lights.1.intensity); index N of a list of N entries
                        appends to it. VALUE is JSON, or a plain string.
                        May be repeated; applied in order, before --spp and
                        --shading. An error in a value an option set names
                        the option
  --camera NAME|INDEX   the glTF camera to render, for a glTF file given as
                        the scene or a scene whose camera is {"gltf": FILE}:
                        an index into the file's cameras (all digits) or a
                        camera's or its node's name (default: the first
                        camera in node order)
  --seed N              image.seed: the seed of every random choice (pixel
                        jitter, light samples, wavelengths), an integer in
                        [0, 2^53]; another seed gives an independent image,
                        0 (default) the usual one
  --target-error E      image.target_error: render in rounds, adding
                        batches of samples where the estimated error is
                        largest, until the estimated relative RMSE of the
                        image is below E, in (0, 1]; spp and the area
                        lights' samples become upper bounds. Not with
                        --region
)";

constexpr const char* render_options = R"(  -o, --output FILE     the image to write (required). EXR is linear float
                        with all AOV layers; PNG, JPEG and TIFF are 8-bit sRGB
                        after the scene's exposure and tonemap.
                        {stem} is replaced by the scene file's name without
                        its extension; required with several scenes
  --threads N           render threads (default: all cores); the image is
                        bit-identical for every N
  --stats FILE.json     write timings and ray counts as JSON ('-': to
                        standard output); not the image or the scene file.
                        {stem} as for -o; required with several scenes
                        unless '-'
  --quiet               no progress bar and no warnings on stderr
  --region X0,Y0,X1,Y1  render only the pixels x0 <= x < x1, y0 <= y < y1 of
                        the image (EXR only): the file keeps the whole image
                        as its display window and the region as its
                        data window; each pixel equals the whole render's
)";

// How an option takes its value, with an example of the command's options.
std::string value_forms(const char* example, bool short_o = true) {
    return std::string("An option's value is the next argument or follows '=': ") + example + ".\n" +
           (short_o ? "-o also takes it attached: -oFILE.\n" : "") +
           "An option with a value is given once (but one that says it may be repeated),\nand its value is not empty.\n" +
           "'--' ends the options: every later argument is a file.\n";
}

constexpr const char* several_scenes = R"(Several scenes render one after another in one process, each with all the
options, e.g. glanz render a.json b.json -o 'out/{stem}.png'. A scene that
fails is reported and the next one still renders; the exit status is that
of the first failure.
)";

constexpr const char* outputs_and_status = R"(Outputs are written whole or not at all: an earlier file stays as it was
when a write fails. A symbolic link is written through; FIFOs and devices
are refused.

Exit status: 0 success, 2 bad input (scene, files, arguments) or an output
that cannot be written (a full disk, an unwritable place), 1 internal failure.
)";

constexpr const char* ies_description = R"(ies prints an IES LM-63 file's summary (version, symmetry, angles, peak
candela, total lumens by integration against the lumens the file states) and
writes its polar candela plot (C 0/180 red, C 90/270 blue, nadir down).
)";

constexpr const char* info_description = R"(info prints what the scene needs and what the renderer will therefore run:
geometry and light counts, the colour mode and its passes, each area light's
sampling, the tonemap, the camera and its framing, the scene's bounding box,
shadows, specular, supersampling, AOVs, memory. With -o OUT it first checks
that a render could write OUT (its format, bits and AOVs), exiting 2 if not.
--json prints the same as one JSON object (as Python's glanz.info).
)";

constexpr const char* merge_description = R"(merge assembles the EXR parts of one render (from --region, any split, with
overlaps allowed where they agree) into the whole image with every layer,
written as render writes it (PNG, JPEG and TIFF after the scene's tonemap).
It refuses parts of different scenes or options, a pixel in no part, and
overlapping parts that differ. --stats writes the parts' stats summed.
)";

constexpr const char* compare_description = R"(compare prints, for two images of one size and one encoding (EXR or PNG),
the max, mean and RMSE of |A - B| per colour channel and the pixels whose
every channel is within T (default 1.5/255). --edges K leaves out pixels
within K px of a change in the object layer (of A, B or --edges-from FILE:
an EXR rendered with "aovs": ["object"]). --diff writes |A - B| (0 where
left out). With --fail, the exit status is 1 when more than PERCENT % of the
compared pixels lie outside T, else 0; bad input exits 2.
)";

std::string overview_usage() {
    return std::string(R"(glanz - a renderer for local illumination

Usage:
  glanz render SCENE.json... -o OUT.(exr|png|jpg|tif) [options]
                (a scene may also be a glTF 2.0 file, .gltf or .glb)
  glanz info SCENE.json [-o OUT] [--json] [--set KEY=VALUE]... [--shading ALG] [--spp N]
  glanz merge PART.exr... -o OUT.(exr|png|jpg|tif) [--stats FILE.json]
  glanz compare A B [--tolerance T] [--edges K [--edges-from FILE]]
                [--fail PERCENT] [--diff OUT]
  glanz ies FILE.ies [-o PLOT.png]   (default plot: NAME_polar.png here)
  glanz COMMAND --help                the usage of one command
  glanz --help | --version

render options:
)") + render_options + scene_options + "\n" + value_forms("--spp=4, --output=FILE") + "\n" + several_scenes + "\n" + merge_description + "\n" +
           compare_description + "\n" + ies_description + "\n" + info_description + "\n" + outputs_and_status;
}

std::string render_usage() {
    return std::string(R"(Usage: glanz render SCENE.json... -o OUT.(exr|png|jpg|tif) [options]

Renders each scene to an image.

Options:
)") + render_options + scene_options + "  -h, --help            this text\n\n" + value_forms("--spp=4, --output=FILE") + "\n" + several_scenes + "\n" +
           outputs_and_status;
}

std::string info_usage() {
    return std::string(R"(Usage: glanz info SCENE.json [options]

)") + info_description + "\nOptions:\n" +
           "  -o, --output FILE     check that a render could write FILE\n" +
           "      --json            the same as JSON\n" + scene_options +
           "  -h, --help            this text\n\n" +
           value_forms("--spp=4, --set=KEY=VALUE", false) + "\n" + "Exit status: 0 success, 2 bad input, 1 internal failure.\n";
}

std::string merge_usage() {
    return std::string("Usage: glanz merge PART.exr... -o OUT.(exr|png|jpg|tif) [--stats FILE.json]\n\n") +
           merge_description + "\n" + value_forms("--output=FILE") + "\n" + outputs_and_status;
}

std::string compare_usage() {
    return std::string(R"(Usage: glanz compare A B [--tolerance T] [--edges K [--edges-from FILE]]
                       [--fail PERCENT] [--diff OUT]

)") + compare_description + "\n" + value_forms("--tolerance=0.01", false);
}

std::string ies_usage() {
    return std::string(R"(Usage: glanz ies FILE.ies [-o PLOT.png]

)") + ies_description + R"(
Options:
  -o, --output PLOT.png the polar plot to write (default: NAME_polar.png in
                        the current directory)
  -h, --help            this text

)" + value_forms("--output=PLOT.png") + "\n" + outputs_and_status;
}

struct UsageError {
    std::string what;
    std::string command;  // the subcommand whose usage helps, if any
};

// The arguments after the subcommand, one at a time, with the forms of a
// value that GNU getopt_long accepts: "--spp 4", "--spp=4", and "-oFILE"
// for the short option.
class ArgReader {
public:
    ArgReader(int argc, char** argv, std::string command) : argc_(argc), argv_(argv), command_(std::move(command)) {}

    // Moves to the next argument; false after the last.
    bool next() {
        if (++i_ >= argc_) return false;
        arg_ = argv_[i_];
        attached_.reset();
        if (!positional_ && arg_ == "--") {
            positional_ = true;
            return next();
        }
        return true;
    }
    std::string_view arg() const { return arg_; }
    // An argument that is not an option: a scene, a file.
    bool positional() const { return positional_ || arg_.empty() || arg_[0] != '-' || arg_ == "-"; }

    // Whether the argument is option `name` ("--spp", or a short "-o"), in any of its forms.
    bool is(std::string_view name) {
        if (positional()) return false;
        if (arg_ == name) return true;
        if (name.size() > 2 && arg_.size() > name.size() && arg_.substr(0, name.size()) == name && arg_[name.size()] == '=') {
            attached_ = arg_.substr(name.size() + 1);
            return true;
        }
        if (name.size() == 2 && arg_.size() > 2 && arg_.substr(0, 2) == name) {
            attached_ = arg_.substr(2);
            return true;
        }
        return false;
    }
    // An option without a value.
    bool flag(std::string_view name) {
        if (!is(name)) return false;
        if (attached_) fail(std::string(name) + " takes no value");
        return true;
    }
    // The value of the option just matched. Each option that takes a value
    // is given once (--output and -o are one), but --set, which adds up;
    // no value is empty (an empty -o or --camera would mean its default).
    std::string_view value() {
        const std::string_view shown = name();
        const std::string key(shown == "--output" ? "-o" : shown);
        if (key != "--set" && !seen_.insert(key).second) fail(std::string(shown) + " given twice");
        std::string_view v;
        if (attached_) v = *attached_;
        else if (i_ + 1 >= argc_) fail(std::string(arg_) + " needs a value");
        else v = argv_[++i_];
        if (v.empty()) fail(std::string(shown) + ": the value is empty");
        return v;
    }
    // The option's name as given, without an attached value.
    std::string_view name() const {
        return attached_ ? arg_.substr(0, arg_.size() - attached_->size() - (arg_[1] == '-' ? 1 : 0)) : arg_;
    }
    [[noreturn]] void fail(const std::string& what) const { throw UsageError{what, command_}; }
    [[noreturn]] void unknown() const {
        fail("unknown option \"" + std::string(arg_) + "\" for " + command_);
    }

private:
    int argc_;
    char** argv_;
    std::string command_;
    int i_ = 1;  // argv[1] is the subcommand
    std::string_view arg_;
    std::optional<std::string_view> attached_;
    bool positional_ = false;
    std::set<std::string> seen_;  // the options that took a value
};

int parse_int(const ArgReader& a, std::string_view flag, std::string_view v, int lo, int hi) {
    try {
        std::size_t used = 0;
        const long x = std::stol(std::string(v), &used);
        if (used != v.size() || x < lo || x > hi) throw 0;
        return int(x);
    } catch (...) {
        a.fail(std::string(flag) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got \"" + std::string(v) + "\"");
    }
}

// --spp, --shading and --set, for render and info; false for any other argument.
bool parse_scene_option(ArgReader& a, glanz::LoadOptions& load) {
    if (a.is("--spp")) {
        // The range and the square of image.spp, stated for the option.
        const std::string_view v = a.value();
        const std::string expected = "--spp: expected a square number in [1, " + std::to_string(glanz::max_spp) +
                                     "] (n*n stratified samples), got \"" + std::string(v) + "\"";
        int spp = 0;
        try {
            spp = parse_int(a, "--spp", v, 1, glanz::max_spp);
        } catch (const UsageError&) {
            a.fail(expected);
        }
        int n = 1;
        while (n * n < spp) ++n;
        if (n * n != spp) a.fail(expected);
        load.spp = spp;
    } else if (a.is("--shading")) {
        const std::string_view v = a.value();
        if (v == "flat") load.shading = glanz::ShadingAlgorithm::flat;
        else if (v == "gouraud") load.shading = glanz::ShadingAlgorithm::gouraud;
        else if (v == "phong") load.shading = glanz::ShadingAlgorithm::phong;
        else a.fail("--shading: expected flat, gouraud or phong, got \"" + std::string(v) + "\"");
    } else if (a.is("--set")) {
        load.overrides.emplace_back(a.value());
    } else if (a.is("--target-error")) {
        const std::string v(a.value());
        double e = 0;
        std::size_t used = 0;
        try {
            e = std::stod(v, &used);
        } catch (...) {
            used = 0;
        }
        // !(e > 0) also catches NaN.
        if (used == 0 || used != v.size() || !(e > 0) || !(e <= 1))
            a.fail("--target-error: expected a relative error in (0, 1], got \"" + v + "\"");
        load.target_error = e;
    } else if (a.is("--camera")) {
        load.camera = std::string(a.value());
    } else if (a.is("--seed")) {
        // The value is image.seed's, so image.seed's own rule decides it (a
        // second rule here would differ at its edges); only the message is
        // the option's.
        const std::string v(a.value());
        try {
            const std::string no_file;
            (void)glanz::Field{glanz::override_value(v, "--seed"), "image.seed", no_file}.whole_number();
        } catch (const glanz::InputError&) {
            a.fail("--seed: expected an integer in [0, 9007199254740992], got \"" + v + "\"");
        }
        load.overrides.push_back("image.seed=" + v);
    } else {
        return false;
    }
    return true;
}

int run_ies(int argc, char** argv) {
    std::string file, plot;
    ArgReader a(argc, argv, "ies");
    while (a.next()) {
        if (a.flag("--help") || a.flag("-h")) {
            std::fputs(ies_usage().c_str(), stdout);
            return 0;
        }
        if (a.is("-o") || a.is("--output")) {
            plot = std::string(a.value());
        }
        else if (!a.positional()) a.unknown();
        else if (file.empty()) file = std::string(a.arg());
        else a.fail("unexpected argument \"" + std::string(a.arg()) + "\"");
    }
    if (file.empty()) a.fail("missing FILE.ies");
    // Without -o the plot goes to the current directory, not beside the
    // file, whose folder may not be writable (/usr/share/...).
    const std::string option = plot.empty() ? "the default plot" : "-o " + plot;
    if (plot.empty()) plot = std::filesystem::path(file).stem().string() + "_polar.png";
    if (glanz::check_output_path(plot) != glanz::ImageFormat::png) throw UsageError{"the plot is written as PNG: " + plot, "ies"};
    glanz::check_writes({{plot, "the plot " + plot, option}}, {{file, "the IES file " + file, ""}});
    const glanz::IesProfile profile = glanz::load_ies(file);
    std::fputs(glanz::ies_summary(profile).c_str(), stdout);
    glanz::write_ies_polar_plot(profile, plot);
    std::printf("  polar plot: %s\n", plot.c_str());
    return 0;
}

// Runs `f` and turns what it throws into the message and the exit status.
template <class F>
int exit_status_of(F&& f) {
    try {
        return f();
    } catch (const UsageError& e) {
        const std::string help = e.command.empty() ? "glanz --help" : "glanz " + e.command + " --help";
        std::fprintf(stderr, "glanz: %s\nRun '%s' for usage.\n", e.what.c_str(), help.c_str());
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

// X0,Y0,X1,Y1 of --region. Its place in the image is checked once the
// scene's size is known.
glanz::PixelWindow parse_region(const ArgReader& a, std::string_view value) {
    const std::string v(value);
    int x[4];
    std::size_t at = 0;
    for (int k = 0; k < 4; ++k) {
        const std::size_t end = k < 3 ? v.find(',', at) : v.size();
        if (end == std::string::npos || v.find_first_not_of("0123456789", at) < end || end == at || end - at > 5)
            a.fail("--region: expected X0,Y0,X1,Y1 (four integers in pixels), got \"" + v + "\"");
        x[k] = std::stoi(v.substr(at, end - at));
        at = end + 1;
    }
    if (x[0] >= x[2] || x[1] >= x[3]) a.fail("--region: expected x0 < x1 and y0 < y1, got \"" + v + "\"");
    return glanz::PixelWindow{x[0], x[1], x[2], x[3]};
}

double parse_number(const ArgReader& a, std::string_view flag, std::string_view v, double lo, double hi) {
    try {
        std::size_t used = 0;
        const double x = std::stod(std::string(v), &used);
        if (used != v.size() || !(x >= lo && x <= hi)) throw 0;
        return x;
    } catch (...) {
        a.fail(std::string(flag) + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got \"" + std::string(v) + "\"");
    }
}

// glanz merge PART.exr... -o OUT [--stats FILE]
int run_merge_command(int argc, char** argv) {
    glanz::MergeConfig c;
    bool have_output = false;
    ArgReader a(argc, argv, "merge");
    while (a.next()) {
        if (a.flag("--help") || a.flag("-h")) {
            std::fputs(merge_usage().c_str(), stdout);
            return 0;
        }
        if (a.is("-o") || a.is("--output")) {
            c.output = std::string(a.value());
            have_output = true;
        } else if (a.is("--stats")) {
            c.stats = std::string(a.value());
        } else if (!a.positional()) {
            a.unknown();
        } else {
            c.parts.emplace_back(a.arg());
        }
    }
    if (c.parts.empty()) a.fail("missing PART.exr");
    if (!have_output) a.fail("missing -o OUT");
    glanz::run_merge(c);
    return 0;
}

int run_compare_command(int argc, char** argv) {
    glanz::CompareOptions o;
    std::vector<std::string> files;
    ArgReader a(argc, argv, "compare");
    while (a.next()) {
        if (a.flag("--help") || a.flag("-h")) {
            std::fputs(compare_usage().c_str(), stdout);
            return 0;
        }
        if (a.is("--tolerance")) o.tolerance = parse_number(a, "--tolerance", a.value(), 0, 1e30);
        else if (a.is("--edges")) o.edge_pixels = parse_int(a, "--edges", a.value(), 0, 64);
        else if (a.is("--edges-from")) o.edges_from = std::string(a.value());
        else if (a.is("--fail")) o.fail_percent = parse_number(a, "--fail", a.value(), 0, 100);
        else if (a.is("--diff")) {
            o.difference = std::string(a.value());
            glanz::check_output_path(o.difference);
        } else if (!a.positional()) a.unknown();
        else files.emplace_back(a.arg());
    }
    if (files.size() != 2) a.fail("compare takes two images, got " + std::to_string(files.size()));
    if (!o.edges_from.empty() && o.edge_pixels == 0) a.fail("--edges-from needs --edges K");
    o.a = files[0];
    o.b = files[1];
    const glanz::CompareReport r = glanz::compare_images(o);
    std::fputs(glanz::format_report(o, r).c_str(), stdout);
    return r.failed ? 1 : 0;
}

struct RenderArgs {
    glanz::RunConfig config;  // all but the scene and its outputs
    std::vector<std::filesystem::path> scenes;
    bool help = false;
};

RenderArgs parse_render_args(int argc, char** argv) {
    RenderArgs r;
    glanz::RunConfig& c = r.config;
    bool have_output = false;
    ArgReader a(argc, argv, "render");
    while (a.next()) {
        if (a.flag("--help") || a.flag("-h")) {
            r.help = true;
            return r;
        }
        if (a.is("-o") || a.is("--output")) {
            c.output = std::string(a.value());
            have_output = true;
        } else if (parse_scene_option(a, c.load)) {
        } else if (a.is("--threads")) {
            c.threads = parse_int(a, "--threads", a.value(), 1, 4096);
        } else if (a.is("--stats")) {
            c.stats = std::string(a.value());
        } else if (a.flag("--quiet")) {
            c.quiet = true;
        } else if (a.is("--region")) {
            c.region = parse_region(a, a.value());
        } else if (!a.positional()) {
            a.unknown();
        } else {
            r.scenes.emplace_back(a.arg());
        }
    }
    if (r.scenes.empty()) a.fail("missing SCENE.json");
    if (!have_output) a.fail("missing -o OUT");
    if (r.scenes.size() > 1) {
        const std::string n = std::to_string(r.scenes.size());
        if (c.output.string().find("{stem}") == std::string::npos)
            a.fail("-o " + c.output.string() + ": with " + n + " scenes the name must contain {stem}");
        if (c.stats && *c.stats != "-" && c.stats->string().find("{stem}") == std::string::npos)
            a.fail("--stats " + c.stats->string() + ": with " + n + " scenes the name must contain {stem} (or be '-')");
    }
    return r;
}

// `pattern` with every {stem} replaced by the scene file's name without its extension.
std::filesystem::path with_stem(const std::filesystem::path& pattern, const std::filesystem::path& scene) {
    std::string s = pattern.string();
    const std::string stem = scene.stem().string();
    for (auto k = s.find("{stem}"); k != std::string::npos; k = s.find("{stem}", k + stem.size())) s.replace(k, 6, stem);
    return s;
}

int run_render_command(int argc, char** argv) {
    const RenderArgs r = parse_render_args(argc, argv);
    if (r.help) {
        std::fputs(render_usage().c_str(), stdout);
        return 0;
    }
    // The outputs of the scenes against each other's; each run checks its
    // own against the files it reads (glanz::run_render).
    auto written = [](const glanz::RunConfig& run) {
        std::vector<std::filesystem::path> w{run.output};
        if (run.stats && *run.stats != "-") w.push_back(*run.stats);
        return w;
    };
    std::vector<glanz::RunConfig> runs;
    for (const std::filesystem::path& scene : r.scenes) {
        glanz::RunConfig c = r.config;
        c.scene = scene;
        c.output = with_stem(r.config.output, scene);
        if (c.stats) c.stats = with_stem(*c.stats, scene);
        for (const glanz::RunConfig& earlier : runs)
            for (const std::filesystem::path& mine : written(c))
                for (const std::filesystem::path& theirs : written(earlier))
                    if (glanz::same_file(mine, theirs))
                        throw UsageError{earlier.scene.string() + " and " + scene.string() + " would both write " +
                                             mine.string() + " (-o " + r.config.output.string() +
                                             (r.config.stats ? ", --stats " + r.config.stats->string() : "") + ")",
                                         "render"};
        for (const std::filesystem::path& other : r.scenes)
            if (!glanz::same_file(other, scene)) c.other_scenes.push_back(other);
        runs.push_back(std::move(c));
    }
    // Each scene renders even when an earlier one failed; the first failure is the status.
    int status = 0;
    for (const glanz::RunConfig& c : runs) {
        const int s = exit_status_of([&] {
            glanz::run_render(c);
            return 0;
        });
        if (status == 0) status = s;
    }
    return status;
}

int run_info_command(int argc, char** argv) {
    glanz::LoadOptions load;
    std::optional<std::filesystem::path> scene, output;
    bool json = false;
    ArgReader a(argc, argv, "info");
    while (a.next()) {
        if (a.flag("--help") || a.flag("-h")) {
            std::fputs(info_usage().c_str(), stdout);
            return 0;
        }
        if (a.flag("--json")) {
            json = true;
            continue;
        }
        if (a.is("-o") || a.is("--output")) {
            output = std::string(a.value());
            continue;
        }
        if (parse_scene_option(a, load)) continue;
        if (!a.positional()) a.unknown();
        if (scene) a.fail("unexpected argument \"" + std::string(a.arg()) + "\"");
        scene = std::string(a.arg());
    }
    if (!scene) a.fail("missing SCENE.json");
    std::fputs(glanz::run_info(*scene, load, output, json).c_str(), stdout);
    return 0;
}

int run(int argc, char** argv) {
    if (argc < 2) throw UsageError{"missing command", ""};
    const std::string_view cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        const std::string_view topic = cmd == "help" && argc > 2 ? argv[2] : "";
        std::fputs((topic == "render" ? render_usage()
                    : topic == "info" ? info_usage()
                    : topic == "ies"  ? ies_usage()
                    : topic == "merge" ? merge_usage()
                    : topic == "compare" ? compare_usage()
                                      : overview_usage())
                       .c_str(),
                   stdout);
        return 0;
    }
    if (cmd == "--version") {
        std::puts("glanz 0.1");
        return 0;
    }
    if (cmd == "ies") return run_ies(argc, argv);
    if (cmd == "merge") return run_merge_command(argc, argv);
    if (cmd == "compare") return run_compare_command(argc, argv);
    if (cmd == "render") return run_render_command(argc, argv);
    if (cmd == "info") return run_info_command(argc, argv);
    throw UsageError{"unknown command \"" + std::string(cmd) + "\"", ""};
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
    return exit_status_of([&] { return flush_standard_output(run(argc, argv)); });
}
