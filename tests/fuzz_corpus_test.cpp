// The reproducers in tests/fuzz/corpus_scene/ of inputs that were accepted
// wrongly or rendered wrongly, read as fuzz_scene reads them (scene text,
// then overrides after NUL bytes; paths against scenes/), so that the
// ordinary suite keeps them fixed without a fuzzing build.
#include "test_util.h"

#include "scene/json_text.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace glanz;
using namespace glanz::test;

namespace {

const fs::path corpus = fs::path(GLANZ_SOURCE_DIR) / "tests/fuzz/corpus_scene";

// Loads a seed as fuzz_scene does: its first part as a scene file's text.
Scene load_seed(const std::string& name) {
    const std::string bytes = read_bytes(corpus / name);
    EXPECT_FALSE(bytes.empty()) << name;
    const std::string scene = bytes.substr(0, bytes.find('\0'));
    LoadOptions opt;
    opt.mesh_import.isolated = false;
    return load_scene_json(parse_json_text(scene, "fuzz.json"), "fuzz.json", fs::path(GLANZ_SOURCE_DIR) / "scenes", opt);
}

}  // namespace

// The whole seed, NUL and all, is not a scene file.
TEST(FuzzCorpus, SceneTextWithANulByteIsRejected) {
    const std::string bytes = read_bytes(corpus / "nul_then_garbage");
    ASSERT_NE(bytes.find('\0'), std::string::npos);
    const std::string msg = input_error_of([&] { (void)parse_json_text(bytes, "fuzz.json"); });
    EXPECT_NE(msg.find("fuzz.json: invalid JSON: line 2: a NUL byte"), std::string::npos) << msg;
}

// Values past the float range where no lamp or spectrum means them are
// input errors stating the bound.
TEST(FuzzCorpus, ExtremeValuesAreRejectedWithTheirBound) {
    const std::pair<const char*, const char*> cases[] = {
        {"rejected_candela_1e39.json", "candela value 1e+39 at horizontal angle 0, vertical angle 0 exceeds 3e38"},
        {"rejected_multiplier_overflow.json", "times the factors 1e+300 exceeds 3e38"},
        {"rejected_spectrum_1e308.json", "spectrum_1e308.csv:1: value must be in [0, 3e38], got 1e308"},
        {"rejected_colour_4e38.json", "lights[0].intensity: must be a colour in [0, 3e38], got 4e+38"},
    };
    for (const auto& [seed, part] : cases) {
        const std::string msg = input_error_of([&] { (void)load_seed(seed); });
        EXPECT_NE(msg.find(part), std::string::npos) << seed << ": " << msg;
    }
}

// Accepted extremes render with no NaN or Inf in the image and with every
// light lit: a light that overflows saturates, so each one's layer is
// non-zero somewhere (the layers are saturated when written; in the film a
// sum over samples may still be +Inf).
TEST(FuzzCorpus, AcceptedExtremesRenderLitAndFinite) {
    for (const char* seed : {"overflowing_lights.json", "huge_tessellated_sphere.json"}) {
        const Film f = render_scene(load_seed(seed));
        for (const Color& c : f.color) EXPECT_TRUE(is_finite(c) && min_channel(c) >= 0.f) << seed;
        for (std::size_t j = 0; j < f.lights.size(); ++j) {
            float brightest = 0;
            for (const Color& c : f.lights[j]) brightest = std::max(brightest, c.r);
            EXPECT_GT(brightest, 0.f) << seed << ": light " << j;
        }
    }
}
