#pragma once
// Two images compared as a rasterizer's test compares its frame with a
// reference (`glanz compare`): per-channel error, the share of pixels within a
// tolerance, pixels near silhouettes left out on request, a difference
// image. Built on OpenImageIO's ImageBufAlgo.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glanz {

struct CompareOptions {
    std::filesystem::path a, b;
    // A pixel is within when every compared channel differs by at most this
    // (default 1.5/255: half a step more than one 8-bit level).
    double tolerance = 1.5 / 255.0;
    // Leave out pixels within this many pixels of an edge of the `object`
    // layer (a change of object id, background included). 0: none left out.
    int edge_pixels = 0;
    // Where the object layer comes from; empty: whichever of a and b has one.
    std::filesystem::path edges_from;
    // The share of compared pixels (in %) that may lie outside the tolerance;
    // none: the comparison never fails.
    std::optional<double> fail_percent;
    std::filesystem::path difference;  // |a − b| of the compared pixels, 0 elsewhere; empty: none
};

struct ChannelError {
    std::string name;
    double max = 0, mean = 0, rmse = 0;
};

struct CompareReport {
    int width = 0, height = 0;
    std::vector<ChannelError> channels;
    long long compared = 0;  // pixels compared (not masked)
    long long masked = 0;    // pixels within edge_pixels of an edge
    long long outside = 0;   // compared pixels with a channel beyond the tolerance
    bool failed = false;     // outside exceeds fail_percent
};

// Reads both images, compares their colour channels (R, G, B and A when both
// have it) and writes the difference image. Bad input (unreadable files,
// different sizes, missing channels, one image sRGB-encoded and the other
// linear, a missing object layer) is an InputError naming the file.
CompareReport compare_images(const CompareOptions& options);

// The report as the command prints it.
std::string format_report(const CompareOptions& options, const CompareReport& report);

}  // namespace glanz
