// docs/spectral/tcs_delta_e.md, written by tools/spectral/tcs_chart: its
// table of CIEDE2000 between the RGB and the spectral render of the CIE test
// colour samples, recomputed here as the tool computes it (the same chart,
// patch means, CIELAB relative to the illuminant's white), so that the
// document cannot drift from what the renderer does.
#include "core/color_space.h"
#include "spectral_util.h"
#include "test_util.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace glanz {
namespace {

// The tool's chart: 14 quads of 40 x 40 pixels, 8 apart, in 2 rows of 7,
// material "tcs" i, head-on under a directional light of the illuminant
// with Y = 1, seen by an orthographic camera at 1 world unit per pixel.
constexpr int patch = 40, gap = 8, cols = 7, rows = 2;
constexpr int width = cols * (patch + gap) + gap, height = rows * (patch + gap) + gap;

int patch_x(int i) { return gap + (i % cols) * (patch + gap); }
int patch_y(int i) { return gap + (i / cols) * (patch + gap); }

std::string chart(const std::string& color, const std::string& illuminant) {
    std::ostringstream j;
    j << R"({"color": )" << color << R"(, "camera": {"type": "orthographic", "eye": [)" << width / 2.0 << ", "
      << -height / 2.0 << R"(, 10], "target": [)" << width / 2.0 << ", " << -height / 2.0 << R"(, 0], "height": )"
      << height << R"(}, "image": {"width": )" << width << R"(, "height": )" << height
      << R"(, "background": 0.05}, "materials": {)";
    for (int i = 1; i <= 14; ++i)
        j << (i > 1 ? ", " : "") << "\"tcs" << i << R"(": {"diffuse": {"tcs": )" << i << R"(}, "ambient": 0})";
    j << R"(}, "objects": [)";
    for (int i = 0; i < 14; ++i)
        j << (i ? ", " : "") << R"({"shape": "quad", "corner": [)" << patch_x(i) << ", " << -(patch_y(i) + patch)
          << R"(, 0], "edge1": [)" << patch << R"(, 0, 0], "edge2": [0, )" << patch << R"(, 0], "material": "tcs)"
          << i + 1 << "\"}";
    j << R"(], "lights": [{"type": "directional", "direction": [0, 0, -1], "shadows": false, "intensity": )"
      << R"({"illuminant": ")" << illuminant << R"("}}]})";
    return j.str();
}

// Mean linear sRGB of the inner 32 x 32 pixels of patch i.
glm::dvec3 patch_mean(const Film& f, int i) {
    glm::dvec3 sum(0);
    for (int y = patch_y(i) + 4; y < patch_y(i) + patch - 4; ++y)
        for (int x = patch_x(i) + 4; x < patch_x(i) + patch - 4; ++x) {
            const Color c = f.color[f.index(x, y)];
            sum += glm::dvec3(c.r, c.g, c.b);
        }
    return sum / double((patch - 8) * (patch - 8));
}

// The cells of a markdown table row "| a | b | ... |", "**" removed.
std::vector<std::string> cells(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string cell;
    std::getline(in, cell, '|');  // before the first bar
    while (std::getline(in, cell, '|')) {
        cell.erase(std::remove(cell.begin(), cell.end(), '*'), cell.end());
        cell.erase(0, cell.find_first_not_of(' '));
        cell.erase(cell.find_last_not_of(' ') + 1);
        if (!cell.empty()) out.push_back(cell);
    }
    return out;
}

TEST(TcsChartDoc, DeltaETableMatchesTheRenderer) {
    std::istringstream doc(test::read_bytes(std::string(GLANZ_SOURCE_DIR) + "/docs/spectral/tcs_delta_e.md"));
    // The first table: header "| TCS | D65 | A | F2 | F11 |", a rule, the
    // rows 1 ... 14, then mean and max.
    std::string line;
    std::getline(doc, line);
    const std::vector<std::string> header = cells(line);
    ASSERT_EQ(header.size(), 5u) << line;
    ASSERT_EQ(header[0], "TCS");
    std::getline(doc, line);
    std::vector<std::vector<std::string>> table;
    for (int r = 0; r < 16 && std::getline(doc, line); ++r) table.push_back(cells(line));
    ASSERT_EQ(table.size(), 16u);
    ASSERT_EQ(table[14][0], "mean");
    ASSERT_EQ(table[15][0], "max");

    const SpectralBins bins = make_spectral_bins(5);
    for (std::size_t k = 1; k < header.size(); ++k) {
        const std::string& il = header[k];
        SCOPED_TRACE(il);
        const Film rgb = test::render_scene(test::scene_from_json(chart(R"("rgb")", il)));
        const Film spectral = test::render_spectral_scene(test::scene_from_json(
            chart(R"({"mode": "spectral", "wavelengths": {"bins": 5}})", il))).rgb;
        // The white reflector under the illuminant, Y = 1.
        const glm::dvec3 white = spectrum_to_xyz(normalize_luminance(make_cie_illuminant(il), bins), bins);
        double mean = 0, max = 0;
        for (int i = 0; i < 14; ++i) {
            const glm::dvec3 a = xyz_to_lab(rgb_to_xyz(srgb_color_space(), patch_mean(rgb, i)), white);
            const glm::dvec3 b = xyz_to_lab(rgb_to_xyz(srgb_color_space(), patch_mean(spectral, i)), white);
            const double de = delta_e_2000(a, b);
            // Printed with 2 decimals: within half a unit of the last digit
            // (and a hair more for the float sums of the patch means).
            ASSERT_EQ(table[i].size(), header.size());
            EXPECT_NEAR(de, std::stod(table[i][k]), 0.005 + 1e-6) << "TCS " << i + 1;
            mean += de / 14;
            max = std::max(max, de);
        }
        EXPECT_NEAR(mean, std::stod(table[14][k]), 0.005 + 1e-6) << "mean";
        EXPECT_NEAR(max, std::stod(table[15][k]), 0.005 + 1e-6) << "max";
    }
}

}  // namespace
}  // namespace glanz
