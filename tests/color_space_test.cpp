// Colorimetry and RGB upsampling against published values and identities.
#include "core/color_space.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "core/cie_data.h"
#include "core/error.h"
#include "core/rgb_to_spectrum.h"

using namespace glanz;

namespace {

const SpectralBins& bins5() {
    static const SpectralBins b = make_spectral_bins(5);
    return b;
}

glm::dvec2 xy_of(const Spectrum& emitter) { return xyz_to_xy(spectrum_to_xyz(emitter, bins5())); }

// A portable uniform [0, 1) sequence (SplitMix64), so the statistics below
// are the same on every standard library.
struct SplitMix {
    uint64_t s;
    double next() {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return double(z >> 11) * 0x1.0p-53;
    }
};

// The CIE 1931 2-degree observer straight from colord-data's file, read here
// rather than through cie_data.cpp: x, y, z at 360, 365, ..., 830 nm.
using ObserverTable = std::array<std::vector<double>, 3>;
ObserverTable read_observer_file() {
    std::ifstream in(cie_data_dir() + "/cmf/CIE1931-2deg-XYZ.cmf");
    std::string token;
    while (in >> token && token != "BEGIN_DATA") {
    }
    ObserverTable o;
    for (auto& row : o)
        for (int i = 0; i < 95 && in >> token; ++i) row.push_back(std::stod(token));
    return o;
}

// xy of Planck's law (c2 in m K) over [360, 830] nm: trapezoid rule at
// 0.1 nm on the linearly interpolated 5 nm observer, whose own quadrature
// error is ~1e-9 in xy here (1/2500 of that of 5 nm steps).
glm::dvec2 planck_xy(double kelvin, const ObserverTable& o, double c2 = 1.438776877e-2) {
    const int n = 4700;
    glm::dvec3 sum(0);
    for (int i = 0; i <= n; ++i) {
        const double l = 360 + 470.0 * i / n, t = (l - 360) / 5;
        const int k = std::min(int(t), 93);
        const double f = t - k, m = l * 1e-9;
        const double w = (i == 0 || i == n ? 0.5 : 1.0) / (m * m * m * m * m * std::expm1(c2 / (m * kelvin)));
        for (int c = 0; c < 3; ++c) sum[c] += w * ((1 - f) * o[c][k] + f * o[c][k + 1]);
    }
    return xyz_to_xy(sum);
}

}  // namespace

TEST(Colorimetry, EqualEnergyOnWhiteIsWhitePointE) {
    glm::dvec3 xyz = reflectance_to_xyz(make_constant_spectrum(1), make_cie_illuminant("E"), bins5());
    EXPECT_DOUBLE_EQ(xyz.y, 1.0);
    glm::dvec2 xy = xyz_to_xy(xyz);
    EXPECT_NEAR(xy.x, 1.0 / 3, 1e-4);
    EXPECT_NEAR(xy.y, 1.0 / 3, 1e-4);
    // A flat emitter of 1 has Y = 1 by the normalisation of spectrum_to_xyz.
    EXPECT_NEAR(spectrum_to_xyz(make_constant_spectrum(1), bins5()).y, 1.0, 1e-12);
}

TEST(Colorimetry, D65OnWhiteIsSrgbWhite) {
    const ColorSpace& cs = srgb_color_space();
    glm::dvec3 xyz = reflectance_to_xyz(make_constant_spectrum(1), cs.illuminant, bins5());
    glm::dvec3 rgb = xyz_to_rgb(cs, xyz);
    // The D65 table's white (0.31271, 0.32902 over 5 nm bins) is not the
    // standard's rounded (0.3127, 0.3290), and the 4-digit matrix is not
    // exact: together 9.3e-5 off 1 (in r), computed by hand from the same
    // tables. 2e-4 leaves room for that and no more.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rgb[k], xyz.y, 2e-4);
}

TEST(Colorimetry, PublishedChromaticities) {
    // CIE 15:2004, tables 1 and T.8 (2-degree observer).
    glm::dvec2 a = xy_of(make_cie_illuminant("A"));
    EXPECT_NEAR(a.x, 0.44757, 1e-4);
    EXPECT_NEAR(a.y, 0.40745, 1e-4);
    glm::dvec2 d65 = xy_of(make_cie_illuminant("D65"));
    EXPECT_NEAR(d65.x, 0.31271, 1e-4);
    EXPECT_NEAR(d65.y, 0.32902, 1e-4);
    glm::dvec2 d50 = xy_of(make_cie_illuminant("D50"));
    EXPECT_NEAR(d50.x, 0.34567, 1e-4);
    EXPECT_NEAR(d50.y, 0.35850, 1e-4);
    // The fluorescent illuminants (CIE 15:2004, table T.8.2). colord's F
    // tables give x within 1.1e-4 of the published values and y lower by
    // 1.6e-4 to 2.2e-4 for eleven of the twelve (the tables' own rounding,
    // measured): x is held to 1.5e-4 and y to [−2.5e-4, 0] below it. F10's y
    // is 1.1e-3 low in colord-data (it is F8's y): that discrepancy is pinned
    // exactly, 0.358752 over 5 nm bins, so a change of the table shows.
    const std::array<std::array<double, 2>, 12> f = {{{0.31310, 0.33727}, {0.37208, 0.37529},
                                                      {0.40910, 0.39430}, {0.44018, 0.40329},
                                                      {0.31379, 0.34531}, {0.37790, 0.38835},
                                                      {0.31292, 0.32933}, {0.34588, 0.35875},
                                                      {0.37417, 0.37281}, {0.34609, 0.35986},
                                                      {0.38052, 0.37713}, {0.43695, 0.40441}}};
    for (int i = 0; i < 12; ++i) {
        std::string name = "F";  // built by append: GCC 12 warns falsely on "F" + std::string
        name += std::to_string(i + 1);
        glm::dvec2 xy = xy_of(make_cie_illuminant(name));
        EXPECT_NEAR(xy.x, f[i][0], 1.5e-4) << "F" << i + 1;
        if (i + 1 == 10) {
            EXPECT_NEAR(xy.y, 0.358752, 1e-6) << "F10";
        } else {
            EXPECT_LE(xy.y, f[i][1]) << "F" << i + 1;
            EXPECT_GE(xy.y, f[i][1] - 2.5e-4) << "F" << i + 1;
        }
    }
}

TEST(Colorimetry, PlanckianLocusAt6504K) {
    // Against Planck's law with the CODATA 2018 c2 = hc/k, integrated in the
    // test. The library's 5 nm bins differ from that by their trapezoid
    // error, 3.7e-6 in x and 4.0e-6 in y (measured); 2e-5 leaves 5x room.
    // The locus moves 9e-4 over 60 K here, and an older c2 = 1.4380e-2
    // shifts it by 5.4e-5: both fail the bound, while 1e-4 would pass the
    // second.
    const ObserverTable o = read_observer_file();
    ASSERT_EQ(o[2].size(), 95u);
    glm::dvec2 ref = planck_xy(6504, o);
    glm::dvec2 xy = xy_of(make_blackbody_spectrum(6504));
    EXPECT_NEAR(xy.x, ref.x, 2e-5);
    EXPECT_NEAR(xy.y, ref.y, 2e-5);
    // The reference itself: the published locus, (0.3135, 0.3236) at 6500 K
    // (CIE 15:2004, c2 = 1.4388e-2), to its rounding and that c2.
    glm::dvec2 published = planck_xy(6500, o, 1.4388e-2);
    EXPECT_NEAR(published.x, 0.3135, 6e-5);
    EXPECT_NEAR(published.y, 0.3236, 6e-5);
    // Lower temperatures are redder: x grows monotonically towards 2000 K.
    EXPECT_GT(xy_of(make_blackbody_spectrum(2000)).x, xy_of(make_blackbody_spectrum(3000)).x);
    EXPECT_GT(xy_of(make_blackbody_spectrum(3000)).x, xy.x);
}

TEST(ColorSpace, SrgbMatrixAndPrimaries) {
    const ColorSpace& cs = srgb_color_space();
    // IEC 61966-2-1 prints the inverse to 4 decimals.
    const double published[3][3] = {
        {3.2406, -1.5372, -0.4986}, {-0.9689, 1.8758, 0.0415}, {0.0557, -0.2040, 1.0570}};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(cs.xyz_to_rgb[c][r], published[r][c], 5e-5 + 1e-12);
    glm::dvec2 primaries[3] = {cs.red, cs.green, cs.blue};
    for (int k = 0; k < 3; ++k) {
        glm::dvec3 rgb(0);
        rgb[k] = 1;
        glm::dvec2 xy = xyz_to_xy(rgb_to_xyz(cs, rgb));
        EXPECT_NEAR(xy.x, primaries[k].x, 1e-4);
        EXPECT_NEAR(xy.y, primaries[k].y, 1e-4);
    }
    glm::dvec3 white = rgb_to_xyz(cs, glm::dvec3(1));
    EXPECT_NEAR(white.y, 1.0, 1e-12);
    EXPECT_NEAR(xyz_to_xy(white).x, 0.3127, 1e-4);
    EXPECT_NEAR(xyz_to_xy(white).y, 0.3290, 1e-4);
}

TEST(ColorSpace, XyRoundTrip) {
    glm::dvec3 xyz(0.3, 0.4, 0.5);
    glm::dvec3 back = xy_to_xyz(xyz_to_xy(xyz), 0.4);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], xyz[k], 1e-15);
}

TEST(Bradford, MapsSourceWhiteToDestinationWhite) {
    glm::dvec3 a = reflectance_to_xyz(make_constant_spectrum(1), make_cie_illuminant("A"), bins5());
    glm::dvec3 d65 = xy_to_xyz({0.3127, 0.3290});
    glm::dvec3 mapped = make_bradford_adaptation(a, d65) * a;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mapped[k], d65[k], 1e-14);
    // Same white: the identity.
    glm::dmat3 id = make_bradford_adaptation(d65, d65);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(id[c][r], r == c ? 1.0 : 0.0, 1e-14);
}

TEST(Bradford, WhiteBalanceMakesTheIlluminantNeutral) {
    const ColorSpace& cs = srgb_color_space();
    Spectrum a = make_cie_illuminant("A");
    glm::dvec3 white_under_a =
        xyz_to_rgb(cs, reflectance_to_xyz(make_constant_spectrum(1), a, bins5()));
    EXPECT_GT(white_under_a.r, 1.2);  // warm before balancing
    glm::dvec3 balanced = make_white_balance(cs, a, bins5()) * white_under_a;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(balanced[k], 1.0, 1e-12);
}

TEST(Lab, WhiteAndRoundTrip) {
    glm::dvec3 white = xy_to_xyz({0.3127, 0.3290});
    glm::dvec3 lab = xyz_to_lab(white, white);
    EXPECT_NEAR(lab.x, 100, 1e-12);
    EXPECT_NEAR(lab.y, 0, 1e-12);
    EXPECT_NEAR(lab.z, 0, 1e-12);
    // Y / Yn = 0.18: L* = 116 * 0.18^(1/3) - 16.
    EXPECT_NEAR(xyz_to_lab(0.18 * white, white).x, 116 * std::cbrt(0.18) - 16, 1e-12);
    // Both branches of f: bright and below (6/29)^3.
    for (glm::dvec3 xyz : {glm::dvec3(0.5, 0.3, 0.9), glm::dvec3(0.001, 0.002, 0.0005)}) {
        glm::dvec3 back = lab_to_xyz(xyz_to_lab(xyz, white), white);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], xyz[k], 1e-14);
    }
}

TEST(DeltaE2000, SharmaWuDalalTestPairs) {
    // Table 1 of Sharma, Wu, Dalal (2005): L1 a1 b1 L2 a2 b2 dE00.
    const double pairs[34][7] = {
        {50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
        {50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615},
        {50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412},
        {50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000},
        {50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000},
        {50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000},
        {50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669},
        {50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669},
        {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792},
        {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792},
        {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195},
        {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195},
        {50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045},
        {50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045},
        {50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461},
        {50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065},
        {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
        {50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977},
        {50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030},
        {50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535},
        {50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000},
        {50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000},
        {50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000},
        {50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000},
        {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
        {63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630},
        {61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731},
        {35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645},
        {22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373},
        {36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146},
        {90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441},
        {90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381},
        {6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377},
        {2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082}};
    for (int i = 0; i < 34; ++i) {
        glm::dvec3 a(pairs[i][0], pairs[i][1], pairs[i][2]), b(pairs[i][3], pairs[i][4], pairs[i][5]);
        EXPECT_NEAR(delta_e_2000(a, b), pairs[i][6], 1e-4) << "pair " << i + 1;
        EXPECT_NEAR(delta_e_2000(b, a), pairs[i][6], 1e-4) << "pair " << i + 1 << " swapped";
    }
    EXPECT_EQ(delta_e_2000({40, 30, -20}, {40, 30, -20}), 0.0);
}

TEST(Bins, FiveNanometreAgreesWithOneForSmoothSpectra) {
    // Blackbodies and sigmoid reflectances under a blackbody: the 5 nm
    // trapezoid sum and the 1 nm sum (over the interpolated 5 nm CIE tables)
    // agree to 3e-4 in xy and 5e-4 relative in Y (observed: 1.3e-4 and
    // 2.5e-4; the difference is the trapezoid error of the 5 nm sum).
    SpectralBins b1 = make_spectral_bins(1);
    const ColorSpace& cs = srgb_color_space();
    Spectrum light = make_blackbody_spectrum(4000);
    std::vector<std::pair<Spectrum, Spectrum>> cases;  // (reflectance, illuminant)
    for (double t : {2000.0, 3000.0, 6504.0, 10000.0})
        cases.push_back({make_constant_spectrum(1), make_blackbody_spectrum(t)});
    for (glm::dvec3 rgb : {glm::dvec3(0.8, 0.3, 0.1), glm::dvec3(0.1, 0.6, 0.3),
                           glm::dvec3(0.2, 0.3, 0.9), glm::dvec3(0.5, 0.5, 0.5)})
        cases.push_back({make_rgb_reflectance_spectrum(rgb, cs), light});
    for (const auto& [r, e] : cases) {
        glm::dvec3 a = reflectance_to_xyz(r, e, bins5()), b = reflectance_to_xyz(r, e, b1);
        // Compare emitted light, so that Y is not normalised away.
        glm::dvec3 ea = spectrum_to_xyz(e, bins5()), eb = spectrum_to_xyz(e, b1);
        EXPECT_NEAR(xyz_to_xy(a).x, xyz_to_xy(b).x, 3e-4);
        EXPECT_NEAR(xyz_to_xy(a).y, xyz_to_xy(b).y, 3e-4);
        EXPECT_NEAR(a.y * ea.y, b.y * eb.y, 5e-4 * b.y * eb.y);
    }
}

TEST(SampledWavelengths, EstimateConvergesToBins) {
    // A smooth radiance: a 4000 K blackbody on a reddish sigmoid reflectance.
    const ColorSpace& cs = srgb_color_space();
    SigmoidPolynomial p = fit_rgb_reflectance({0.8, 0.3, 0.1}, cs);
    Spectrum light = make_blackbody_spectrum(4000);
    auto radiance = [&](double l) { return eval_spectrum(light, l) * eval_sigmoid_polynomial(p, l); };
    // The estimator is unbiased for the integral of the interpolated tables;
    // the 1 nm bins approximate that integral to ~2e-5 relative (1/25 of the
    // 5 nm error), below the standard error of this test (~1e-3 relative).
    glm::dvec3 reference = spectrum_to_xyz(make_sampled_spectrum(radiance, 1.0), make_spectral_bins(1));
    SplitMix rng{12345};
    const int n = 200000;
    glm::dvec3 sum(0), sum2(0);
    for (int i = 0; i < n; ++i) {
        SampledWavelengths wl = sample_wavelengths(rng.next(), 4);
        std::array<double, max_wavelengths> v{};
        for (int k = 0; k < wl.count; ++k) v[k] = radiance(wl.lambda[k]);
        glm::dvec3 e = sampled_to_xyz(wl, std::span<const double>(v.data(), wl.count));
        sum += e;
        sum2 += e * e;
    }
    glm::dvec3 mean = sum / double(n);
    glm::dvec3 se = glm::sqrt((sum2 / double(n) - mean * mean) / double(n - 1));
    for (int k = 0; k < 3; ++k) {
        // 4 standard errors: a false failure has probability ~6e-5 per channel.
        EXPECT_NEAR(mean[k], reference[k], 4 * se[k]) << "channel " << k;
        EXPECT_LT(se[k], 2e-3 * reference[k]);  // the test has power
    }
    // The 5 nm bins agree with the 1 nm reference to 1e-3 relative (observed
    // 3.8e-4 on Z); a long enough run of the estimator resolves that bias.
    glm::dvec3 coarse = spectrum_to_xyz(make_sampled_spectrum(radiance, 1.0), bins5());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(coarse[k], reference[k], 1e-3 * reference[k]);
}

TEST(RgbToSpectrum, SigmoidLimits) {
    EXPECT_EQ(eval_sigmoid(0), 0.5);
    EXPECT_EQ(eval_sigmoid(INFINITY), 1.0);
    EXPECT_EQ(eval_sigmoid(-INFINITY), 0.0);
    EXPECT_NEAR(eval_sigmoid(1e200), 1.0, 1e-15);
    EXPECT_NEAR(eval_sigmoid(1), 0.5 + 0.5 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(eval_sigmoid_polynomial({1e-4, -0.1, 20}, 500), eval_sigmoid(25 - 50 + 20), 1e-15);
}

TEST(RgbToSpectrum, ReflectanceRoundTripOnAGrid) {
    const ColorSpace& cs = srgb_color_space();
    const int n = 8;  // 9^3 colours including all faces, edges and corners
    double worst = 0;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            for (int k = 0; k <= n; ++k) {
                glm::dvec3 rgb(double(i) / n, double(j) / n, double(k) / n);
                Spectrum s = make_rgb_reflectance_spectrum(rgb, cs);
                for (double v : s.values) ASSERT_TRUE(v >= 0 && v <= 1);
                glm::dvec3 back = xyz_to_rgb(cs, reflectance_to_xyz(s, cs.illuminant, bins5()));
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(back[c], rgb[c], 1e-3) << rgb.r << " " << rgb.g << " " << rgb.b;
                    worst = std::max(worst, std::abs(back[c] - rgb[c]));
                }
            }
    RecordProperty("worst_error", std::to_string(worst));
}

TEST(RgbToSpectrum, GreyIsFlat) {
    const ColorSpace& cs = srgb_color_space();
    Spectrum s = make_rgb_reflectance_spectrum(glm::dvec3(0.5), cs);
    for (double v : s.values) EXPECT_NEAR(v, 0.5, 2e-3);
    EXPECT_THROW(fit_rgb_reflectance({1.2, 0.5, 0.5}, cs), InputError);
}

TEST(RgbToSpectrum, IlluminantRoundTrip) {
    const ColorSpace& cs = srgb_color_space();
    for (glm::dvec3 rgb : {glm::dvec3(1), glm::dvec3(3, 0.5, 0.1), glm::dvec3(0, 0, 20),
                           glm::dvec3(0.01, 0.02, 0.005)}) {
        glm::dvec3 back = xyz_to_rgb(cs, spectrum_to_xyz(make_rgb_illuminant_spectrum(rgb, cs), bins5()));
        double m = std::max({rgb.r, rgb.g, rgb.b});
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(back[c], rgb[c], 1e-3 * m);
    }
    // (1, 1, 1) is the colour space's illuminant normalised to Y = 1.
    Spectrum white = make_rgb_illuminant_spectrum(glm::dvec3(1), cs);
    double y = spectrum_to_xyz(cs.illuminant, bins5()).y;
    for (double l : {400.0, 555.0, 700.0})
        EXPECT_NEAR(eval_spectrum(white, l), eval_spectrum(cs.illuminant, l) / y, 1e-3);
    EXPECT_EQ(eval_spectrum(make_rgb_illuminant_spectrum(glm::dvec3(0), cs), 500), 0);
    EXPECT_THROW(make_rgb_illuminant_spectrum({-1, 0, 0}, cs), InputError);
}
