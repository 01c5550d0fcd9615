// `glanz info`'s memory estimate against the peak resident size of a real
// render of the same scene, in a child process.
#include "render/plan.h"
#include "scene/load_scene.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

extern char** environ;

namespace glanz::test {
namespace {

// ru_maxrss of `glanz render scene -o out.exr`, in bytes (wait4 gives this
// child's own figure, not the largest of every child the tests started).
long peak_rss_of_render(const fs::path& scene, const fs::path& out) {
    std::string exe = GLANZ_EXE, cmd = "render", s = scene.string(), o = "-o", os = out.string(), q = "--quiet";
    char* argv[] = {exe.data(), cmd.data(), s.data(), o.data(), os.data(), q.data(), nullptr};
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv, environ) != 0) return -1;
    int status = 0;
    rusage usage{};
    if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
    return usage.ru_maxrss * 1024L;
}

// Scenes of 300 to 600 MB, each dominated by one term of the estimate:
// Embree's BVH of a tessellated sphere, the watertight test's BVH, the film
// with every AOV. The bound is the 25 % the estimate promises.
TEST(MemoryEstimate, AgreesWithThePeakResidentSizeOfARender) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine change the resident size";
#endif
    const std::string light = R"("lights": [{"type": "point", "position": [2, 3, 4]}, {"type": "ambient", "intensity": 0.1}])";
    const std::string camera = R"("camera": {"eye": [0, 0, 4], "target": [0, 0, 0]})";
    const std::string scenes[] = {
        R"({"image": {"width": 64, "height": 64}, )" + camera + R"(, "objects": [{"shape": "sphere", "segments": [1024, 1024]}], )" + light + "}",
        R"({"image": {"width": 64, "height": 64}, "triangles": "watertight", )" + camera +
            R"(, "objects": [{"shape": "sphere", "segments": [1024, 768]}], )" + light + "}",
        R"({"image": {"width": 1536, "height": 1536}, "output": {"aovs": ["depth", "normal", "position", "albedo", "object", "lights"]}, )" +
            camera + R"(, "objects": [{"shape": "sphere", "segments": [64, 32]}], )" + light + "}",
    };
    // The renders first: a child's ru_maxrss includes the resident size of
    // this process at the spawn (Linux keeps the high-water mark across
    // exec), which a scene loaded here would raise.
    TempDir dir;
    double peaks[std::size(scenes)];
    for (std::size_t k = 0; k < std::size(scenes); ++k) {
        write_text(dir / "s.json", scenes[k]);
        peaks[k] = double(peak_rss_of_render(dir / "s.json", dir / "out.exr"));
    }
    for (std::size_t k = 0; k < std::size(scenes); ++k) {
        const std::string& text = scenes[k];
        write_text(dir / "s.json", text);
        const Scene scene = load_scene(dir / "s.json");
        const double estimate = double(make_plan(scene).memory_bytes);
        const double peak = peaks[k];
        ASSERT_GT(peak, 0) << text;
        testing::Test::RecordProperty("estimate_over_peak", std::to_string(estimate / peak));
        EXPECT_LE(std::abs(estimate - peak), 0.25 * peak) << "estimate " << estimate / (1 << 20) << " MiB, peak "
                                                           << peak / (1 << 20) << " MiB: " << text;
        std::printf("estimate %.0f MiB, peak %.0f MiB (%.3f)\n", estimate / (1 << 20), peak / (1 << 20), estimate / peak);
    }
}

}  // namespace
}  // namespace glanz::test
