#pragma once
// A polar candela plot of an IES profile, drawn the way lighting designers
// draw it: γ = 0 (the nadir) at the bottom, the C 0/180 plane in red (C 0 on
// the right half, C 180 on the left) and the C 90/270 plane in blue (C 90
// right, C 270 left), with grid circles at quarters of a round scale value and
// radial lines every 30 degrees. Labels are drawn when a font is found and
// left out otherwise.
#include "scene/ies.h"

#include <string>

namespace glanz {

struct IesPlotParams {
    int size = 512;  // width and height in pixels
    IesInterpolation interpolation = IesInterpolation::bilinear;
};

// Writes an 8-bit RGB image (format from the extension, e.g. .png) through a
// temporary file renamed at the end (core/atomic_file.h), so a failure
// leaves an older plot intact. A file that cannot be written (a full disk,
// an unwritable place, a special file) is an InputError naming the path.
void write_ies_polar_plot(const IesProfile& profile, const std::string& output_path,
                          const IesPlotParams& params = {});

}  // namespace glanz
