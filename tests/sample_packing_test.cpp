// How the render loop packs pixel samples into camera-ray packets: a tile's
// samples queue up and go out 16 at a time, so every pass traces
// ⌈n / 16⌉ packets for the n samples of a tile it renders, also when a
// sample set leaves only some pixels of each 4×4 block.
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

RenderStats render_set(const Scene& scene, int sets, int set, std::uint32_t seed, Film* film = nullptr) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    RenderOptions o;
    o.sample_sets = sets;
    o.sample_set = set;
    o.sample_set_seed = seed;
    RenderStats stats;
    Film f = render(scene, accel, make_plan(scene), o, stats);
    _mm_setcsr(mxcsr);
    if (film) *film = std::move(f);
    return stats;
}

// The packets a pass needs: ⌈n / 16⌉ per tile for the tile's n samples in `set`.
std::uint64_t full_packets(const Scene& s, int spp, int sets, int set, std::uint32_t seed, std::uint64_t& samples) {
    const int w = s.image.width, h = s.image.height;
    std::uint64_t packets = 0;
    samples = 0;
    for (int ty = 0; ty < h; ty += tile)
        for (int tx = 0; tx < w; tx += tile) {
            std::uint64_t n = 0;
            for (int y = ty; y < std::min(ty + tile, h); ++y)
                for (int x = tx; x < std::min(tx + tile, w); ++x)
                    for (int k = 0; k < spp; ++k)
                        n += sample_set_of(std::uint32_t(y * w + x), k, sets, seed) == set;
            packets += (n + packet_width - 1) / packet_width;
            samples += n;
        }
    return packets;
}

TEST(SamplePacking, AllSamplesGoOutInFullPackets) {
    for (int spp : {1, 4}) {
        const Scene s = plane_scene(spp);
        std::uint64_t samples = 0;
        const std::uint64_t want = full_packets(s, spp, 1, 0, 0, samples);
        const RenderStats st = render_set(s, 1, 0, 0);
        EXPECT_EQ(st.primary_rays, 40u * 24 * spp);
        EXPECT_EQ(st.primary_rays, samples);
        EXPECT_EQ(st.primary_packets, want) << "spp " << spp;
    }
}

TEST(SamplePacking, EachSetPacksItsScatteredSamples) {
    // At 1 spp a set holds about a quarter of each block's pixels; unpacked,
    // every block would cost a packet in every set.
    const int sets = 4;
    for (int spp : {1, 4, 9}) {
        const Scene s = plane_scene(spp);
        std::uint64_t total = 0, packets = 0;
        for (int g = 0; g < sets; ++g) {
            std::uint64_t samples = 0;
            const std::uint64_t want = full_packets(s, spp, sets, g, 77, samples);
            const RenderStats st = render_set(s, sets, g, 77);
            EXPECT_EQ(st.primary_rays, samples) << "spp " << spp << " set " << g;
            EXPECT_EQ(st.primary_packets, want) << "spp " << spp << " set " << g;
            total += st.primary_rays;
            packets += st.primary_packets;
        }
        EXPECT_EQ(total, 40u * 24 * spp);
        const std::uint64_t blocks = (40 / 4) * (24 / 4);
        if (spp == 1) {
            EXPECT_LT(packets, blocks * sets / 2) << "the sets' packets are not packed";
        }
    }
}

TEST(SamplePacking, SetsAddUpToTheWholeRender) {
    // Packing changes which lanes travel together, not what a sample sees:
    // the films of the sets sum to the full render at every pixel.
    for (int spp : {1, 4}) {
        const Scene s = plane_scene(spp);
        Film whole;
        render_set(s, 1, 0, 0, &whole);
        std::vector<Color> sum(whole.color.size(), Color(0.f));
        for (int g = 0; g < 4; ++g) {
            Film part;
            render_set(s, 4, g, 5, &part);
            for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += part.color[k];
        }
        for (std::size_t k = 0; k < sum.size(); ++k)
            for (float d : {sum[k].r - whole.color[k].r, sum[k].g - whole.color[k].g, sum[k].b - whole.color[k].b})
                ASSERT_LE(std::abs(d), 1e-6f * (1 + whole.color[k].r + whole.color[k].g + whole.color[k].b))
                    << "pixel " << k << " spp " << spp;
    }
}

}  // namespace
}  // namespace glanz
