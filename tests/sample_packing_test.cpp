// How the render loop packs pixel samples into camera-ray packets: a tile's
// samples queue up and go out packet_width at a time, so a frame traces
// ⌈n / packet_width⌉ packets for the n samples of each tile, also where the
// image border cuts its blocks.
#include "test_util.h"

#include <xmmintrin.h>

namespace glanz {
namespace {

using namespace test;

constexpr int tile = 16;  // render.cpp's tile size

// A 40 × 24 image: 3 × 2 tiles, the last column and row of tiles partial,
// with blocks cut by the image border.
Scene plane_scene(int spp) {
    return scene_from_json(R"({
  "camera": { "eye": [0, 0, 3], "target": [0, 0, 0], "fovy": 50 },
  "image": { "width": 40, "height": 24, "spp": )" + std::to_string(spp) + R"( },
  "materials": { "m": { "diffuse": 0.8, "specular": 0.2, "shininess": 8 } },
  "objects": [ { "shape": "quad", "corner": [-5, -5, 0], "edge1": [10, 0, 0], "edge2": [0, 10, 0], "material": "m" } ],
  "lights": [ { "type": "point", "position": [1, 1, 2], "intensity": 4 } ]
})");
}

RenderStats render_stats(const Scene& scene) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    RenderStats stats;
    render(scene, accel, make_plan(scene), RenderOptions{}, stats);
    _mm_setcsr(mxcsr);
    return stats;
}

// The packets a frame needs: ⌈n / packet_width⌉ per tile for the tile's n samples.
std::uint64_t full_packets(const Scene& s, int spp, std::uint64_t& samples) {
    const int w = s.image.width, h = s.image.height;
    std::uint64_t packets = 0;
    samples = 0;
    for (int ty = 0; ty < h; ty += tile)
        for (int tx = 0; tx < w; tx += tile) {
            const std::uint64_t n =
                std::uint64_t(std::min(ty + tile, h) - ty) * std::uint64_t(std::min(tx + tile, w) - tx) * std::uint64_t(spp);
            packets += (n + packet_width - 1) / packet_width;
            samples += n;
        }
    return packets;
}

TEST(SamplePacking, AllSamplesGoOutInFullPackets) {
    for (int spp : {1, 4}) {
        const Scene s = plane_scene(spp);
        std::uint64_t samples = 0;
        const std::uint64_t want = full_packets(s, spp, samples);
        const RenderStats st = render_stats(s);
        EXPECT_EQ(st.primary_rays, 40u * 24 * spp);
        EXPECT_EQ(st.primary_rays, samples);
        EXPECT_EQ(st.primary_packets, want) << "spp " << spp;
    }
}

}  // namespace
}  // namespace glanz
