#include "render/ies_plot.h"

#include "core/atomic_file.h"
#include "core/image_plugin.h"

#include <algorithm>

namespace glanz {

// Drawn by OpenImageIO (oiio/ies_plot.cpp), written here.
void write_ies_polar_plot(const IesProfile& p, const std::string& output_path, const IesPlotParams& params) {
    const int size = std::clamp(params.size, 64, 8192);
    const auto intensity = [&](double gamma, double c) { return eval_ies(p, gamma, c, params.interpolation); };
    write_file_atomically(output_path, image_plugin().ies_plot(p, size, intensity, output_path));
}

}  // namespace glanz
