// Spectra, the CIE tables and wavelength sampling.
#include "core/spectrum.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/cie_data.h"
#include "core/color_space.h"
#include "core/error.h"

using namespace glanz;

namespace {

// The InputError message of f(), or "" if it does not throw one.
template <typename F>
std::string input_error(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// CIE 1960 UCS u, v.
glm::dvec2 uv_of(glm::dvec3 xyz) {
    const double d = xyz.x + 15 * xyz.y + 3 * xyz.z;
    return {4 * xyz.x / d, 6 * xyz.y / d};
}

// The colour rendering index of CIE 13.3 (1995), computed here step by step:
// R1 ... R14 of a test source, and its correlated colour temperature.
struct Rendering {
    double cct = 0;
    std::array<double, 14> r{};
    double ra() const {
        double sum = 0;
        for (int i = 0; i < 8; ++i) sum += r[i];
        return sum / 8;
    }
};

Rendering colour_rendering(const Spectrum& source) {
    const SpectralBins bins = make_spectral_bins(5);
    const Spectrum white = make_constant_spectrum(1);
    const glm::dvec2 uv_k = uv_of(reflectance_to_xyz(white, source, bins));
    // CCT: the black body nearest in uv, by golden-section search in mired.
    auto distance = [&](double mired) {
        return glm::length(uv_of(reflectance_to_xyz(white, make_blackbody_spectrum(1e6 / mired), bins)) - uv_k);
    };
    double lo = 1e6 / 25000, hi = 1e6 / 1000;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 80; ++i) {
        const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (distance(m1) < distance(m2)) hi = m2;
        else lo = m1;
    }
    Rendering out;
    out.cct = 2e6 / (lo + hi);
    // The reference: a black body below 5000 K, CIE daylight from 5000 K.
    const Spectrum ref = out.cct < 5000 ? make_blackbody_spectrum(out.cct) : make_daylight_spectrum(out.cct);
    const glm::dvec2 uv_r = uv_of(reflectance_to_xyz(white, ref, bins));
    auto cd = [](glm::dvec2 uv) {
        return glm::dvec2((4 - uv.x - 10 * uv.y) / uv.y, (1.708 * uv.y + 0.404 - 1.481 * uv.x) / uv.y);
    };
    const glm::dvec2 cd_k = cd(uv_k), cd_r = cd(uv_r);
    // CIE 1964 U*, V*, W* relative to the reference white.
    auto uvw = [&](double y, glm::dvec2 uv) {
        const double w = 25 * std::cbrt(100 * y) - 17;
        return glm::dvec3(13 * w * (uv.x - uv_r.x), 13 * w * (uv.y - uv_r.y), w);
    };
    for (int i = 0; i < 14; ++i) {
        const Spectrum tcs = make_tcs_spectrum(i + 1);
        const glm::dvec3 k = reflectance_to_xyz(tcs, source, bins), r = reflectance_to_xyz(tcs, ref, bins);
        // Von Kries adaptation of the sample under the test source (in c, d).
        const glm::dvec2 ci = cd(uv_of(k));
        const double c = cd_r.x / cd_k.x * ci.x, d = cd_r.y / cd_k.y * ci.y;
        const double den = 16.518 + 1.481 * c - d;
        const glm::dvec2 adapted((10.872 + 0.404 * c - 4 * d) / den, 5.520 / den);
        out.r[i] = 100 - 4.6 * glm::length(uvw(k.y, adapted) - uvw(r.y, uv_of(r)));
    }
    return out;
}

}  // namespace

TEST(Spectrum, InterpolatesLinearlyAndIsZeroOutside) {
    Spectrum s{{400, 500, 600}, {1, 3, 2}};
    EXPECT_DOUBLE_EQ(eval_spectrum(s, 400), 1);
    EXPECT_DOUBLE_EQ(eval_spectrum(s, 450), 2);
    EXPECT_DOUBLE_EQ(eval_spectrum(s, 525), 2.75);
    EXPECT_DOUBLE_EQ(eval_spectrum(s, 600), 2);
    EXPECT_EQ(eval_spectrum(s, 399.999), 0);
    EXPECT_EQ(eval_spectrum(s, 600.001), 0);
    EXPECT_EQ(eval_spectrum(Spectrum{}, 500), 0);
    EXPECT_DOUBLE_EQ(eval_spectrum(make_constant_spectrum(0.25), 777.7), 0.25);
}

TEST(SpectrumFile, ParsesColumnsAndComments) {
    Spectrum s = parse_spectrum_text("# measured\n400 0.5\n\n  500,0.75  # comma too\n600\t1e-1\n",
                                     "m.txt");
    ASSERT_EQ(s.wavelengths.size(), 3u);
    EXPECT_EQ(s.wavelengths[1], 500);
    EXPECT_EQ(s.values[1], 0.75);
    EXPECT_EQ(s.values[2], 0.1);
}

TEST(SpectrumFile, ErrorsNameFileAndLine) {
    auto parse = [](const char* text) {
        return input_error([&] { parse_spectrum_text(text, "m.txt"); });
    };
    EXPECT_NE(parse("400 1\n500 x\n").find("m.txt:2: not a number: 'x'"), std::string::npos);
    EXPECT_NE(parse("400 1\n# c\n500 1 2\n").find("m.txt:3: expected two columns"),
              std::string::npos);
    EXPECT_NE(parse("400 1\n400 2\n").find("m.txt:2: wavelengths must increase"),
              std::string::npos);
    EXPECT_NE(parse("400 1\n500 -2\n").find("m.txt:2: value must be in [0, 3e38], got -2"), std::string::npos);
    // A value a float cannot hold (the colour bound, 3e38) would render black.
    EXPECT_NE(parse("400 1\n500 1e308\n").find("m.txt:2: value must be in [0, 3e38], got 1e308"), std::string::npos);
    EXPECT_NE(parse("400 1\n500 3.1e38\n").find("m.txt:2: value must be in [0, 3e38]"), std::string::npos);
    EXPECT_EQ(parse_spectrum_text("400 1\n500 3e38\n", "m.txt").values[1], 3e38);
    EXPECT_NE(parse("# only\n400 1\n").find("m.txt: needs at least two samples"),
              std::string::npos);
    EXPECT_NE(input_error([] { load_spectrum_file("/nonexistent/s.txt"); })
                  .find("/nonexistent/s.txt: spectrum file not found"),
              std::string::npos);
}

TEST(CieData, ParsesCgatsTable) {
    const char* text =
        "SPECT\nDISPLAY\t\"test\"\nSPECTRAL_START_NM\t400\nSPECTRAL_END_NM\t500\n"
        "SPECTRAL_BANDS\t3\nNUMBER_OF_FIELDS\t4\nNUMBER_OF_SETS\t2\n"
        "BEGIN_DATA_FORMAT\nSAMPLE_ID\tSPEC_400\tSPEC_450\tSPEC_500\nEND_DATA_FORMAT\n"
        "BEGIN_DATA\nS1 0.1 0.2 0.3\nS2 1 2 3\nEND_DATA\n";
    CieTable t = parse_cie_table(text, "t.sp");
    ASSERT_EQ(t.wavelengths.size(), 3u);
    EXPECT_EQ(t.wavelengths[1], 450);
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(t.ids[1], "S2");
    EXPECT_EQ(t.rows[1][2], 3);
    std::string bad = text;
    bad.replace(bad.find("S2 1 2 3"), 8, "S2 1 2");
    EXPECT_NE(input_error([&] { parse_cie_table(bad, "t.sp"); }).find("t.sp:13: expected 2 sets"),
              std::string::npos);
}

TEST(CieData, MissingDirectoryNamesThePackage) {
    const char* old = std::getenv("GLANZ_CIE_DIR");
    std::string saved = old ? old : "";
    setenv("GLANZ_CIE_DIR", "/nonexistent/colord", 1);
    std::string msg = input_error([] { load_cie_table("illuminant/CIE-F3.sp"); });
    if (old) setenv("GLANZ_CIE_DIR", saved.c_str(), 1);
    else unsetenv("GLANZ_CIE_DIR");
    EXPECT_EQ(msg, "CIE data not found: /nonexistent/colord/illuminant/CIE-F3.sp: install "
                   "Debian's colord-data (or set GLANZ_CIE_DIR)");
    if (!old) {
        EXPECT_EQ(cie_data_dir(), "/usr/share/colord");
    }
}

TEST(CieData, ObserverCoversTheVisibleRange) {
    const CieObserver& o = cie_1931_observer();
    EXPECT_EQ(o.y.wavelengths.front(), 360);
    EXPECT_EQ(o.y.wavelengths.back(), 830);
    EXPECT_EQ(o.y.wavelengths.size(), 95u);
    // y-bar peaks at 555 nm with the value 1 by definition of the observer.
    EXPECT_EQ(eval_spectrum(o.y, 555), 1.0);
    // The 1931 functions are built to have equal integrals (within 0.05 %),
    // so that E is the white point; about 106.86 nm.
    EXPECT_NEAR(o.y_integral, 106.86, 0.01);
}

TEST(Illuminant, TableOfAMatchesItsFormula) {
    // CIE 15: S_A = 100 (560/l)^5 (e^(c2/(2848*560)) - 1) / (e^(c2/(2848 l)) - 1),
    // c2 = 1.435e7 nm K; the table is relative to 1 at 560 nm.
    Spectrum a = make_cie_illuminant(CieIlluminant::A);
    ASSERT_GT(a.wavelengths.size(), 500u);
    for (size_t i = 0; i < a.wavelengths.size(); ++i) {
        double l = a.wavelengths[i];
        double f = std::pow(560 / l, 5) * std::expm1(1.435e7 / (2848 * 560.0)) /
                   std::expm1(1.435e7 / (2848 * l));
        EXPECT_NEAR(a.values[i], f, 1e-5 * f) << l;
    }
}

TEST(Illuminant, DaylightFormulaReproducesD65Table) {
    Spectrum d65 = make_cie_illuminant("d65");
    Spectrum day = make_daylight_spectrum(6504);
    EXPECT_DOUBLE_EQ(eval_spectrum(day, 560), 1.0);
    for (size_t i = 0; i < d65.wavelengths.size(); ++i)
        EXPECT_NEAR(eval_spectrum(day, d65.wavelengths[i]), d65.values[i], 1e-3)
            << d65.wavelengths[i];
    EXPECT_THROW(make_daylight_spectrum(3000), InputError);
}

TEST(Illuminant, AllNamedOnesLoad) {
    for (const char* n : {"A", "D50", "D65", "E", "F1", "F2", "F3", "F4", "F5", "F6", "F7", "F8",
                          "F9", "F10", "F11", "F12"}) {
        Spectrum s = make_cie_illuminant(n);
        EXPECT_LE(s.wavelengths.front(), 380) << n;
        EXPECT_GE(s.wavelengths.back(), 780) << n;
        EXPECT_EQ(s.wavelengths.size(), s.values.size()) << n;
    }
    EXPECT_NE(input_error([] { make_cie_illuminant("F13"); }).find("unknown CIE illuminant 'F13'"),
              std::string::npos);
}

TEST(Blackbody, NormalisedAt560AndPeaksAtWien) {
    Spectrum b = make_blackbody_spectrum(5000);
    EXPECT_DOUBLE_EQ(eval_spectrum(b, 560), 1.0);
    // Wien's displacement law: the peak of the radiance per wavelength is at
    // b / T with b = 2.897771955e-3 m K; find it by golden-section search.
    double lo = 400, hi = 800, g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 100; ++i) {
        double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
        if (eval_blackbody(5000, m1) > eval_blackbody(5000, m2)) hi = m2;
        else lo = m1;
    }
    EXPECT_NEAR(0.5 * (lo + hi), 2.897771955e6 / 5000, 1e-3);
    EXPECT_THROW(make_blackbody_spectrum(0), InputError);
}

TEST(Tcs, FifteenSamplesAreReflectances) {
    for (int i = 1; i <= 15; ++i) {
        Spectrum s = make_tcs_spectrum(i);
        EXPECT_EQ(s.wavelengths.front(), 360);
        EXPECT_EQ(s.wavelengths.back(), 830);
        for (double v : s.values) {
            EXPECT_GE(v, 0);
            EXPECT_LE(v, 1);
        }
    }
    EXPECT_THROW(make_tcs_spectrum(16), InputError);
}

TEST(Tcs, GeneralColourRenderingIndexOfTheFluorescentIlluminants) {
    // CIE 15:2004, table T.8.2: CCT and Ra (CIE 13.3, rounded to integers)
    // of F1 ... F12. Ra depends on TCS01 ... TCS08 only (their order not at
    // all: MunsellNotationsOfCie133 checks that); reading each sample's
    // neighbour instead moves Ra by 0.6 ... 13 here. colord-data gives the
    // samples to 2 decimals where CIE 13.3 has 3: Ra here is 0.05 ... 0.45
    // off the printed integers (F8 the most), within their rounding of 0.5.
    const std::array<std::array<double, 2>, 12> published = {{{6430, 76}, {4230, 64}, {3450, 57}, {2940, 51},
                                                               {6350, 72}, {4150, 59}, {6500, 90}, {5000, 95},
                                                               {4150, 90}, {5000, 81}, {4000, 83}, {3000, 83}}};
    for (int i = 0; i < 12; ++i) {
        std::string name = "F";
        name += std::to_string(i + 1);
        const Rendering r = colour_rendering(make_cie_illuminant(name));
        // The table rounds CCT to 10 K (F8 and F10 are near 4990 K).
        EXPECT_NEAR(r.cct, published[i][0], 15) << name;
        EXPECT_NEAR(r.ra(), published[i][1], 0.5) << name;
    }
}

TEST(Tcs, MunsellNotationsOfCie133) {
    // CIE 13.3 (1995), table 1, names each sample by its (approximate)
    // Munsell notation: TCS01 7.5 R 6/4, 02 5 Y 6/4, 03 5 GY 6/8, 04 2.5 G
    // 6/6, 05 10 BG 6/4, 06 5 PB 6/8, 07 2.5 P 6/8, 08 10 P 6/8, 09 4.5 R
    // 4/13, 10 5 Y 8/10, 11 4.5 G 5/8, 12 3 PB 3/11, 13 5 YR 8/4, 14 5 GY 4/4.
    // The value V from Y under D65 (ASTM D1535's polynomial for Y(V), in %)
    // is within 0.17 of the notation for all 14 (measured), so 0.25.
    const int value[14] = {6, 6, 6, 6, 6, 6, 6, 6, 4, 8, 5, 3, 8, 4};
    const SpectralBins bins = make_spectral_bins(5);
    const Spectrum d65 = make_cie_illuminant(CieIlluminant::D65);
    const glm::dvec3 white = reflectance_to_xyz(make_constant_spectrum(1), d65, bins);
    auto munsell_y = [](double v) {
        return v * (1.1914 + v * (-0.22533 + v * (0.23352 + v * (-0.020484 + v * 0.00081939))));
    };
    double last_hue = 0;
    for (int i = 0; i < 14; ++i) {
        const glm::dvec3 xyz = reflectance_to_xyz(make_tcs_spectrum(i + 1), d65, bins);
        double lo = 0, hi = 10;  // Y(V) increases on [0, 10]
        for (int k = 0; k < 60; ++k) (munsell_y(0.5 * (lo + hi)) < 100 * xyz.y ? lo : hi) = 0.5 * (lo + hi);
        EXPECT_NEAR(0.5 * (lo + hi), value[i], 0.25) << "TCS" << i + 1;
        // TCS01 ... TCS08 go once round the hue circle, from red through
        // yellow, green and blue to purple: their CIELAB hue angles increase.
        if (i < 8) {
            const glm::dvec3 lab = xyz_to_lab(xyz, white);
            double hue = std::atan2(lab.z, lab.y) * 180 / 3.14159265358979323846;
            if (hue < 0) hue += 360;
            EXPECT_GT(hue, last_hue) << "TCS" << i + 1;
            last_hue = hue;
        }
    }
}

TEST(Bins, TrapezoidWeightsSpanTheRange) {
    for (double step : {1.0, 5.0, 10.0}) {
        SpectralBins b = make_spectral_bins(step);
        double sum = 0, first_moment = 0;
        for (size_t i = 0; i < b.weights.size(); ++i) {
            sum += b.weights[i];
            first_moment += b.weights[i] * b.wavelengths[i];
        }
        EXPECT_NEAR(sum, 470, 1e-9);
        // The trapezoid rule is exact for linear functions: integral of l.
        EXPECT_NEAR(first_moment, 0.5 * (830.0 * 830 - 360.0 * 360), 1e-7);
        EXPECT_EQ(b.wavelengths.back(), 830);
    }
    EXPECT_THROW(make_spectral_bins(7), InputError);
}

TEST(SampledWavelengths, OnePerStratumSameOffset) {
    SampledWavelengths w = sample_wavelengths(0.25, 4);
    ASSERT_EQ(w.count, 4);
    for (int i = 0; i < 4; ++i) {
        EXPECT_DOUBLE_EQ(w.lambda[i], 360 + 117.5 * (i + 0.25));
        EXPECT_DOUBLE_EQ(w.pdf[i], 1.0 / 470);
    }
    EXPECT_EQ(sample_wavelengths(0.0, 1).lambda[0], 360);
    EXPECT_LE(sample_wavelengths(1.0, 3).lambda[2], 830);
    SampledWavelengths again = sample_wavelengths(0.25, 4);
    EXPECT_EQ(again.lambda, w.lambda);
}
