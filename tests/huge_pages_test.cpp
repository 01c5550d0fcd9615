// The film's colour layers on huge pages: which sizes qualify, and that such
// a layer is on a 2 MB boundary and holds what is written to it.
#include "render/film.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace glanz {
namespace {

constexpr std::size_t MB2 = std::size_t(2) << 20;

TEST(HugePages, SizesThatQualify) {
    EXPECT_EQ(huge_page_bytes(0), 0u);
    EXPECT_EQ(huge_page_bytes(MB2 / 2 - 1), 0u);  // under a megabyte
    EXPECT_EQ(huge_page_bytes(MB2), MB2);
    EXPECT_EQ(huge_page_bytes(MB2 - 1), MB2);
    // 480 × 320 colours: 1 843 200 bytes, 13.8 % short of 2 MB.
    EXPECT_EQ(huge_page_bytes(480 * 320 * sizeof(Color)), MB2);
    // 1.5 MB would take a third more: ordinary.
    EXPECT_EQ(huge_page_bytes(3 * MB2 / 4), 0u);
    // A quarter more qualifies (bytes / 4 rounded down); a byte less of the
    // layer is more than a quarter short.
    EXPECT_EQ(huge_page_bytes(std::size_t(1677722)), MB2);
    EXPECT_EQ(huge_page_bytes(std::size_t(1677721)), 0u);
    // 1920 × 1080 colours: twelve huge pages.
    EXPECT_EQ(huge_page_bytes(1920 * 1080 * sizeof(Color)), 12 * MB2);
    // Just past 4 MB would need 6: ordinary.
    EXPECT_EQ(huge_page_bytes(2 * MB2 + 1), 0u);
    EXPECT_EQ(huge_page_bytes(std::size_t(-1)), 0u);
}

// A transient block (an 8-bit image on its way to a file) is on huge pages
// from 256 KiB on, however much of the last one it leaves unused.
TEST(HugePages, TransientSizesThatQualify) {
    constexpr std::size_t KiB = 1024;
    EXPECT_EQ(huge_page_bytes(256 * KiB - 1, HugeUse::transient), 0u);
    EXPECT_EQ(huge_page_bytes(256 * KiB, HugeUse::transient), MB2);
    EXPECT_EQ(huge_page_bytes(3 * MB2 / 4, HugeUse::transient), MB2);  // lasting: ordinary
    EXPECT_EQ(huge_page_bytes(2 * MB2 + 1, HugeUse::transient), 3 * MB2);
    EXPECT_EQ(huge_page_bytes(std::size_t(-1), HugeUse::transient), 0u);
    // A 400 × 400 RGB image of 8 bits: 480 000 bytes on one huge page, its
    // values as written.
    TransientBuffer<std::uint8_t> image(400 * 400 * 3);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(image.data()) % MB2, 0u);
    for (std::size_t k = 0; k < image.size(); ++k) image[k] = std::uint8_t(k * 7);
    for (std::size_t k = 0; k < image.size(); k += 4099) EXPECT_EQ(image[k], std::uint8_t(k * 7));
}

TEST(HugePages, AColourLayerSitsOnAHugePageAndHoldsItsPixels) {
    for (std::size_t n : {std::size_t(480 * 320), std::size_t(1920 * 1080), std::size_t(1000), std::size_t(100000)}) {
        ColorLayer layer;
        allocate_layer(layer, n);
        ASSERT_EQ(layer.size(), n);
        const bool huge = huge_page_bytes(n * sizeof(Color)) > 0;
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(layer.data()) % MB2 == 0, huge) << n;
        for (std::size_t k = 0; k < n; ++k) layer[k] = Color(float(k), 0.5f, -float(k));
        ColorLayer copy = layer;  // copies allocate the same way
        for (std::size_t k = 0; k < n; k += 997) EXPECT_EQ(copy[k].r, float(k));
        EXPECT_EQ(copy.back().b, -float(n - 1));
    }
}

// A freed block is the next one of its size: a second render's layers are
// the first one's pages, already faulted in.
TEST(HugePages, AFreedBlockIsReusedForItsSize) {
    const std::size_t bytes = 480 * 320 * sizeof(Color);
    void* a = allocate_huge(bytes);
    void* b = allocate_huge(bytes);
    EXPECT_NE(a, b);
    free_huge(a, bytes);
    EXPECT_EQ(allocate_huge(bytes), a);
    // Another size does not take it.
    free_huge(a, bytes);
    void* c = allocate_huge(3 * MB2);
    EXPECT_NE(c, a);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c) % MB2, 0u);
    EXPECT_EQ(allocate_huge(bytes), a);
    free_huge(c, 3 * MB2);
    free_huge(a, bytes);
    free_huge(b, bytes);
    // At most four are kept, and none over 64 MiB.
    std::vector<void*> blocks;
    for (int k = 0; k < 6; ++k) blocks.push_back(allocate_huge(bytes));
    for (void* p : blocks) free_huge(p, bytes);
    EXPECT_EQ(huge_blocks_kept(), 4u);
    const std::size_t big = 33 * MB2;
    free_huge(allocate_huge(big), big);
    EXPECT_EQ(huge_blocks_kept(), 4u);
    void* g = allocate_huge(bytes);
    EXPECT_EQ(g, blocks.back());
    EXPECT_EQ(huge_blocks_kept(), 3u);
    free_huge(g, bytes);
}

}  // namespace
}  // namespace glanz
