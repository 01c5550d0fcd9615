#include "oiio/oiio.h"

#include "core/error.h"
#include "oiio/image_file.h"
#include "scene/ies.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace glanz::oiio {
namespace {

using OIIO::ImageBuf;
namespace IBA = OIIO::ImageBufAlgo;

constexpr double pi_d = 3.14159265358979323846;
constexpr int supersample = 3;  // drawn large, box-filtered down: cheap antialiasing

// The smallest of 1, 2, 3, 4, 5, 6, 8 times a power of ten that is >= x.
double round_scale(double x) {
    if (!(x > 0)) return 1;
    const double k = std::pow(10.0, std::floor(std::log10(x)));
    for (double m : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
        if (m * k >= x * (1 - 1e-12)) return m * k;
    return 10 * k;
}

// OIIO's default font is often not installed; try common ones. An empty
// result means OIIO's default, which may fail too (then no labels).
std::string find_font() {
    for (const char* name : {"", "DejaVuSans", "LiberationSans-Regular", "FreeSans", "Arial"})
        if (IBA::text_size("0", 16, name).defined()) return name;
    (void)OIIO::geterror();  // the failed look-ups leave a global error message
    return "";
}

struct Canvas {
    ImageBuf& buf;
    double cx, cy, radius;  // centre and the pixel radius of the scale value

    void line(double x0, double y0, double x1, double y1, const float* rgb, int width) const {
        const int lo = -(width / 2), hi = lo + width - 1;
        for (int dy = lo; dy <= hi; ++dy)
            for (int dx = lo; dx <= hi; ++dx)
                IBA::render_line(buf, int(std::lround(x0)) + dx, int(std::lround(y0)) + dy,
                                 int(std::lround(x1)) + dx, int(std::lround(y1)) + dy, OIIO::cspan<float>(rgb, 3),
                                 false, {}, 1);
    }
    // The image point of intensity r (in scale units) at vertical angle γ on
    // the right (side +1) or left (side -1) half; γ = 0 points down.
    void point(double gamma_deg, double r, int side, double& x, double& y) const {
        const double g = gamma_deg * pi_d / 180;
        x = cx + side * radius * r * std::sin(g);
        y = cy + radius * r * std::cos(g);  // image y grows downwards
    }
};

}  // namespace

std::vector<unsigned char> ies_plot(const IesProfile& p, int size, const std::function<double(double, double)>& intensity,
                                    const std::filesystem::path& path) {
    const std::string output_path = path.string();
    const int big = size * supersample;
    ImageBuf buf(OIIO::ImageSpec(big, big, 3, OIIO::TypeDesc::FLOAT));
    const float white[3] = {1, 1, 1}, grid[3] = {0.78f, 0.78f, 0.78f}, axis[3] = {0.45f, 0.45f, 0.45f};
    const float red[3] = {0.85f, 0.1f, 0.1f}, blue[3] = {0.1f, 0.25f, 0.85f}, ink[3] = {0.2f, 0.2f, 0.2f};
    IBA::fill(buf, OIIO::cspan<float>(white, 3), {}, 1);

    const double peak = p.candela.empty() ? 0 : *std::max_element(p.candela.begin(), p.candela.end());
    const double scale = round_scale(peak);
    const Canvas cv{buf, 0.5 * big, 0.5 * big, 0.42 * big};

    // 1. Grid: circles at quarters of the scale, radial lines every 30 degrees.
    for (int q = 1; q <= 4; ++q) {
        const int steps = 360;
        for (int k = 0; k < steps; ++k) {
            double x0, y0, x1, y1;
            cv.point(360.0 * k / steps, q / 4.0, 1, x0, y0);
            cv.point(360.0 * (k + 1) / steps, q / 4.0, 1, x1, y1);
            cv.line(x0, y0, x1, y1, q == 4 ? axis : grid, supersample - 1);
        }
    }
    for (int a = 0; a < 360; a += 30) {
        double x, y;
        cv.point(a, 1, 1, x, y);
        cv.line(cv.cx, cv.cy, x, y, a % 90 == 0 ? axis : grid, supersample - 1);
    }

    // 2. The two planes, each as its two halves.
    const double g_lo = p.vertical_deg.empty() ? 0 : p.vertical_deg.front();
    const double g_hi = p.vertical_deg.empty() ? 0 : p.vertical_deg.back();
    struct Half {
        double c;
        int side;
        const float* rgb;
    };
    // Blue first, so that red stays visible where the planes agree.
    for (const Half& h : {Half{90, 1, blue}, Half{270, -1, blue}, Half{0, 1, red}, Half{180, -1, red}}) {
        const int steps = std::max(1, int(std::ceil((g_hi - g_lo) / 0.25)));
        double px = 0, py = 0;
        for (int k = 0; k <= steps; ++k) {
            const double g = k == steps ? g_hi : g_lo + (g_hi - g_lo) * k / steps;
            double x, y;
            cv.point(g, intensity(g, h.c) / scale, h.side, x, y);
            if (k > 0) cv.line(px, py, x, y, h.rgb, 2 * supersample - 1);
            px = x;
            py = y;
        }
    }

    // 3. Labels, when a font is available; render_text fails without one.
    const std::string font = find_font();
    auto text = [&](double x, double y, const std::string& s, const float* rgb, OIIO::ImageBufAlgo::TextAlignX ax) {
        const bool ok = IBA::render_text(buf, int(x), int(y), s, 13 * supersample, font, OIIO::cspan<float>(rgb, 3),
                                         ax, OIIO::ImageBufAlgo::TextAlignY::Center, 0, {}, 1);
        if (!ok) (void)buf.geterror();  // no font: the plot stays without labels
        return ok;
    };
    char label[64];
    bool fonts = true;
    for (int q = 1; q <= 4 && fonts; ++q) {
        double x, y;
        cv.point(180, q / 4.0, 1, x, y);
        std::snprintf(label, sizeof label, "%g cd", scale * q / 4);
        fonts = text(x + 4 * supersample, y + 8 * supersample, label, ink, OIIO::ImageBufAlgo::TextAlignX::Left);
    }
    if (fonts) {
        const double m = 14 * supersample;
        text(m, m, "C0 - C180", red, OIIO::ImageBufAlgo::TextAlignX::Left);
        text(m, 2.2 * m, "C90 - C270", blue, OIIO::ImageBufAlgo::TextAlignX::Left);
        text(big - m, m, "gamma 0 down", ink, OIIO::ImageBufAlgo::TextAlignX::Right);
    }

    // 4. Filter down and encode.
    ImageBuf out = IBA::resize(buf, "box", 1.0f, OIIO::ROI(0, size, 0, size, 0, 1, 0, 3), 1);
    if (out.has_error()) throw InputError(output_path + ": cannot make the plot: " + out.geterror());
    std::vector<unsigned char> pixels(std::size_t(size) * size * 3);
    if (!out.get_pixels(OIIO::ROI(0, size, 0, size, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, pixels.data()))
        throw InputError(output_path + ": cannot make the plot: " + out.geterror());
    return encode_image(path, OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::UINT8), OIIO::TypeDesc::UINT8,
                        pixels.data());
}

}  // namespace glanz::oiio
