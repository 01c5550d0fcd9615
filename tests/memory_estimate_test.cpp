// `glanz info`'s memory estimate against the peak resident size of a real
// render of the same scene, in a child process.
#include "render/plan.h"
#include "scene/load_scene.h"
#include "test_util.h"

#include <gtest/gtest.h>
#include <fstream>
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

// The vertex cache's share: a two-sided, textured Gouraud grid lit by 8
// lights with the `lights` AOV, once with the highlights summed apart
// (separate_specular: every side keeps a secondary colour and shares) and
// once without. The scenes differ only in those arrays, so the difference
// of the peaks is theirs, which the estimate's difference must match to the
// same 25 %.
TEST(MemoryEstimate, VertexCacheAgreesWithThePeakResidentSize) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine change the resident size";
#endif
    TempDir dir;
    write_text(dir / "tex.ppm", "P3\n2 2\n255\n255 0 0 0 255 0 0 0 255 255 255 255\n");
    // A textured grid of n × n vertices in [-1, 1]², as a binary PLY.
    const int n = 725;
    {
        std::ofstream ply(dir / "grid.ply", std::ios::binary);
        ply << "ply\nformat binary_little_endian 1.0\nelement vertex " << n * n
            << "\nproperty float x\nproperty float y\nproperty float z\nproperty float u\nproperty float v\n"
            << "element face " << 2 * (n - 1) * (n - 1) << "\nproperty list uchar int vertex_indices\nend_header\n";
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float u = float(i) / (n - 1), v = float(j) / (n - 1), p[5] = {2 * u - 1, 2 * v - 1, 0, u, v};
                ply.write(reinterpret_cast<const char*>(p), sizeof p);
            }
        for (int j = 0; j + 1 < n; ++j)
            for (int i = 0; i + 1 < n; ++i) {
                const int a = j * n + i, tris[2][3] = {{a, a + 1, a + n + 1}, {a, a + n + 1, a + n}};
                for (const auto& t : tris) {
                    ply.put(3);
                    ply.write(reinterpret_cast<const char*>(t), sizeof t);
                }
            }
    }
    std::string lights = R"({"type": "ambient", "intensity": 0.1})";
    for (int i = 0; i < 7; ++i)
        lights += R"(, {"type": "point", "position": [)" + std::to_string(i - 3) + R"(, 3, 4], "intensity": 0.2})";
    auto scene = [&](bool separate) {
        return R"({"image": {"width": 64, "height": 64}, "output": {"aovs": ["lights"]},
                   "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
                   "materials": {"m": {"diffuse": 0.8, "specular": 0.5, "shininess": 20, "diffuse_texture": "tex.ppm"}},
                   "objects": [{"shape": "mesh", "file": "grid.ply", "material": "m", "two_sided": true,
                                "shading": {"algorithm": "gouraud", "separate_specular": )" +
               std::string(separate ? "true" : "false") + R"(}}], "lights": [)" + lights + "]}";
    };
    double peak[2], estimate[2];
    for (int k = 0; k < 2; ++k) {
        write_text(dir / "s.json", scene(k == 1));
        peak[k] = double(peak_rss_of_render(dir / "s.json", dir / "out.exr"));
        ASSERT_GT(peak[k], 0) << scene(k == 1);
    }
    for (int k = 0; k < 2; ++k) {
        write_text(dir / "s.json", scene(k == 1));
        estimate[k] = double(make_plan(load_scene(dir / "s.json")).memory_bytes);
    }
    const double peak_apart = peak[1] - peak[0], estimate_apart = estimate[1] - estimate[0];
    // 2 sides × 9 colours (the lit colour and 8 shares) × 12 bytes a vertex.
    ASSERT_GT(estimate_apart, 100e6);
    EXPECT_LE(std::abs(estimate_apart - peak_apart), 0.25 * estimate_apart)
        << "estimate " << estimate_apart / (1 << 20) << " MiB apart, peaks " << peak_apart / (1 << 20) << " MiB apart";
    std::printf("apart: estimate %.0f MiB, peaks %.0f MiB; totals: estimate %.0f / %.0f MiB, peak %.0f / %.0f MiB\n",
                estimate_apart / (1 << 20), peak_apart / (1 << 20), estimate[0] / (1 << 20), estimate[1] / (1 << 20),
                peak[0] / (1 << 20), peak[1] / (1 << 20));
}

}  // namespace
}  // namespace glanz::test
