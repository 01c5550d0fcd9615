// The large blocks that the film and the image write reuse: which sizes have
// a class, that a block holds what is written to it, and that a freed block
// is the next one of its class.
#include "render/film.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace glanz {
namespace {

constexpr std::size_t MiB = std::size_t(1) << 20;
constexpr std::size_t KiB = std::size_t(1) << 10;

TEST(ReusedBlocks, SizesThatHaveAClass) {
    EXPECT_EQ(reused_block_bytes(0), 0u);
    EXPECT_EQ(reused_block_bytes(256 * KiB - 1), 0u);
    EXPECT_EQ(reused_block_bytes(256 * KiB), MiB);
    EXPECT_EQ(reused_block_bytes(MiB), MiB);
    EXPECT_EQ(reused_block_bytes(MiB + 1), 2 * MiB);
    // A 480 × 320 colour layer: 1 843 200 bytes.
    EXPECT_EQ(reused_block_bytes(480 * 320 * sizeof(Color)), 2 * MiB);
    // A 1920 × 1080 one: 24 883 200 bytes, 23.7 MiB.
    EXPECT_EQ(reused_block_bytes(1920 * 1080 * sizeof(Color)), 24 * MiB);
    // A 400 × 400 8-bit RGB image and its PNG scanlines (a filter byte a
    // row): one class, so that either finds the other's block.
    EXPECT_EQ(reused_block_bytes(400 * 400 * 3), reused_block_bytes(400 * (400 * 3 + 1)));
    EXPECT_EQ(reused_block_bytes(std::size_t(-1)), 0u);
    EXPECT_EQ(reused_block_bytes(std::size_t(-1) - MiB), std::size_t(-1) / MiB * MiB);
}

TEST(ReusedBlocks, ATransientBufferHoldsWhatIsWritten) {
    TransientBuffer<std::uint8_t> image(400 * 400 * 3);
    for (std::size_t k = 0; k < image.size(); ++k) image[k] = std::uint8_t(k * 7);
    for (std::size_t k = 0; k < image.size(); k += 4099) EXPECT_EQ(image[k], std::uint8_t(k * 7));
    EXPECT_EQ(image.back(), std::uint8_t((image.size() - 1) * 7));
}

TEST(ReusedBlocks, AColourLayerHoldsItsPixels) {
    for (std::size_t n : {std::size_t(480 * 320), std::size_t(1920 * 1080), std::size_t(1000), std::size_t(100000)}) {
        ColorLayer layer;
        allocate_layer(layer, n);
        ASSERT_EQ(layer.size(), n);
        for (std::size_t k = 0; k < n; ++k) layer[k] = Color(float(k), 0.5f, -float(k));
        ColorLayer copy = layer;  // copies allocate the same way
        for (std::size_t k = 0; k < n; k += 997) EXPECT_EQ(copy[k].r, float(k));
        EXPECT_EQ(copy.back().b, -float(n - 1));
    }
}

// A second render's layer is the first one's block, its pages already there.
TEST(ReusedBlocks, AFreedLayerIsTheNextLayerOfItsSize) {
    const std::size_t n = 480 * 320;
    const Color* first = nullptr;
    {
        ColorLayer layer;
        allocate_layer(layer, n);
        first = layer.data();
    }
    ColorLayer again;
    allocate_layer(again, n);
    EXPECT_EQ(again.data(), first);
}

// A freed block is the next one of its size: a second render's layers are
// the first one's pages, already faulted in.
TEST(ReusedBlocks, AFreedBlockIsReusedForItsSize) {
    const std::size_t bytes = 480 * 320 * sizeof(Color);
    void* a = allocate_block(bytes);
    void* b = allocate_block(bytes);
    EXPECT_NE(a, b);
    free_block(a, bytes);
    EXPECT_EQ(allocate_block(bytes), a);
    // Another class does not take it; one of the same class does.
    free_block(a, bytes);
    void* c = allocate_block(3 * MiB);
    EXPECT_NE(c, a);
    EXPECT_EQ(allocate_block(bytes - 1000), a);
    free_block(c, 3 * MiB);
    free_block(a, bytes);
    free_block(b, bytes);
    // At most four are kept, and none over 64 MiB.
    std::vector<void*> blocks;
    for (int k = 0; k < 6; ++k) blocks.push_back(allocate_block(bytes));
    for (void* p : blocks) free_block(p, bytes);
    EXPECT_EQ(blocks_kept(), 4u);
    const std::size_t big = 65 * MiB;
    free_block(allocate_block(big), big);
    EXPECT_EQ(blocks_kept(), 4u);
    void* g = allocate_block(bytes);
    EXPECT_EQ(g, blocks.back());
    EXPECT_EQ(blocks_kept(), 3u);
    free_block(g, bytes);
}

}  // namespace
}  // namespace glanz
