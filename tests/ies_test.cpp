// IES LM-63 parser, interpolation, lamp frame, flux and plot.
#include "scene/ies.h"
#include "render/ies_plot.h"

#include "core/error.h"

#include <OpenImageIO/imagebuf.h>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace glanz;

namespace {

constexpr double pi_d = 3.14159265358979323846;

struct Spec {
    std::string header = "IESNA:LM-63-2002";  // "" for a 1986 file
    std::string tilt = "TILT=NONE";
    std::string tilt_block;                   // values after TILT=INCLUDE
    std::string lamps = "1 1000 1";           // lamps, lumens, multiplier
    std::string factors = "1 1 50";           // ballast, ballast-lamp, watts
    std::vector<double> v, h, cd;             // cd horizontal-major
};

std::string num(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

// Line layout (with a header): 1 header, 2 [TEST], 3 [MANUFAC], 4 TILT,
// then the tilt block if any, then the lamp line, the factor line, one line of
// vertical angles, one of horizontal angles, one line per horizontal angle.
std::string make_ies(const Spec& s) {
    std::ostringstream o;
    if (!s.header.empty()) o << s.header << "\n";
    o << "[TEST] T-1\n[MANUFAC] Test Co\n" << s.tilt << "\n";
    if (!s.tilt_block.empty()) o << s.tilt_block << "\n";
    o << s.lamps << " " << s.v.size() << " " << s.h.size() << " 1 2 0.1 0.2 0\n" << s.factors << "\n";
    for (double a : s.v) o << num(a) << " ";
    o << "\n";
    for (double a : s.h) o << num(a) << " ";
    o << "\n";
    for (size_t i = 0; i < s.h.size(); ++i) {
        for (size_t j = 0; j < s.v.size(); ++j) o << num(s.cd[i * s.v.size() + j]) << " ";
        o << "\n";
    }
    return o.str();
}

Spec constant_spec(std::vector<double> v, std::vector<double> h, double value) {
    Spec s;
    s.v = std::move(v);
    s.h = std::move(h);
    s.cd.assign(s.v.size() * s.h.size(), value);
    return s;
}

std::vector<double> range(double a, double b, double step) {
    std::vector<double> out;
    for (int i = 0; a + i * step <= b + 1e-9; ++i) out.push_back(a + i * step);
    return out;
}

// A table with distinct, irregular values: f(h, v) > 0.
Spec varied_spec(std::vector<double> v, std::vector<double> h) {
    Spec s;
    s.v = std::move(v);
    s.h = std::move(h);
    for (size_t i = 0; i < s.h.size(); ++i)
        for (size_t j = 0; j < s.v.size(); ++j) s.cd.push_back(100 + 37 * double((i * 7 + j * 13) % 11) + 0.5 * i);
    return s;
}

IesProfile parse(const Spec& s) { return parse_ies(make_ies(s), "test.ies"); }

// The message of the InputError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
    try {
        parse_ies(text, "bad.ies");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

const std::vector<double> h_single = {0}, h_quadrant = {0, 30, 60, 90}, h_half = {0, 45, 90, 135, 180},
                          h_half90 = {90, 150, 210, 270}, h_full = {0, 90, 180, 270, 360},
                          h_full_gap = {0, 120, 240};

}  // namespace

// ---------------------------------------------------------------- headers

TEST(IesParse, EachRevisionHeader) {
    struct Case {
        std::string header;
        IesVersion version;
    };
    for (const Case& c : {Case{"", IesVersion::lm63_1986}, Case{"IESNA91", IesVersion::lm63_1991},
                          Case{"IESNA:LM-63-1995", IesVersion::lm63_1995},
                          Case{"IESNA:LM-63-2002", IesVersion::lm63_2002}}) {
        Spec s = constant_spec({0, 45, 90}, {0}, 250);
        s.header = c.header;
        const IesProfile p = parse(s);
        EXPECT_EQ(p.version, c.version) << c.header;
        ASSERT_EQ(p.keywords.size(), 2u);
        EXPECT_EQ(p.keywords[1].first, "MANUFAC");
        EXPECT_EQ(p.keywords[1].second, "Test Co");
        EXPECT_EQ(p.vertical_deg, (std::vector<double>{0, 45, 90}));
        EXPECT_EQ(eval_ies(p, 30, 0), 250);
    }
}

TEST(IesParse, Lm63_1986FreeTextLabels) {
    const std::string text =
        "ACME LIGHTING CO. TEST 1234\nDOWNLIGHT 100W A19, 2 x 45 deg\nTILT=NONE\n"
        "1 1750 1 2 1 1 1 0 0 0 1 1 100\n0 90\n0\n800 0\n";
    const IesProfile p = parse_ies(text, "old.ies");
    EXPECT_EQ(p.version, IesVersion::lm63_1986);
    EXPECT_TRUE(p.keywords.empty());
    EXPECT_EQ(p.units_type, 1);
    EXPECT_DOUBLE_EQ(eval_ies(p, 45, 123), 400);
}

TEST(IesParse, NumbersSpreadOverLinesWithCommas) {
    const std::string text =
        "IESNA:LM-63-2002\r\nTILT=NONE\r\n1,\r\n1000\r\n1\r\n3,2 1\r\n2 0 0 0\r\n1 1 0\r\n"
        "0\r\n45,90 0 180\r\n10,20\r\n30 40 50 60\r\n";
    const IesProfile p = parse_ies(text, "t.ies");
    EXPECT_EQ(p.horizontal_deg, (std::vector<double>{0, 180}));
    EXPECT_EQ(p.candela, (std::vector<double>{10, 20, 30, 40, 50, 60}));
    EXPECT_EQ(p.symmetry, IesSymmetry::half);
    EXPECT_EQ(p.units_type, 2);
}

TEST(IesParse, TiltIncludeIsReadAndNotApplied) {
    Spec s = constant_spec({0, 90}, {0}, 40);
    s.tilt = "TILT=INCLUDE";
    s.tilt_block = "1\n3\n0 45 90\n1.0 0.9 0.8";
    const IesProfile p = parse(s);
    EXPECT_TRUE(p.tilt_included);
    EXPECT_EQ(p.tilt_lamp_geometry, 1);
    EXPECT_EQ(p.tilt_angles, (std::vector<double>{0, 45, 90}));
    EXPECT_EQ(p.tilt_factors, (std::vector<double>{1.0, 0.9, 0.8}));
    EXPECT_EQ(eval_ies(p, 45, 0), 40);
}

TEST(IesParse, MultiplierAndBallastFactorsApplied) {
    Spec s = constant_spec({0, 90}, {0}, 100);
    s.lamps = "2 1500 2.5";
    s.factors = "0.8 0.9 60";
    const IesProfile p = parse(s);
    EXPECT_EQ(p.lamp_count, 2);
    EXPECT_EQ(stated_lumens(p), 3000);
    EXPECT_DOUBLE_EQ(eval_ies(p, 0, 0), 100 * 2.5 * 0.8 * 0.9);
    EXPECT_DOUBLE_EQ(eval_ies(p, 60, 0), 180);
    EXPECT_EQ(p.input_watts, 60);
}

TEST(IesParse, AbsolutePhotometryHasNoStatedLumens) {
    Spec s = constant_spec({0, 90}, {0}, 100);
    s.lamps = "1 -1 1";
    EXPECT_EQ(stated_lumens(parse(s)), -1);
}

// ---------------------------------------------------------------- evaluation

TEST(IesEval, ConstantTableEverySymmetryAndVerticalRange) {
    const double I = 123.25;
    struct VRange {
        std::vector<double> v;
        double lo, hi;
    };
    const std::vector<VRange> ranges = {{range(0, 90, 15), 0, 90}, {range(90, 180, 30), 90, 180},
                                        {{0, 10, 35, 90, 150, 180}, 0, 180}};
    for (const auto& hs : {h_single, h_quadrant, h_half, h_half90, h_full, h_full_gap}) {
        for (const VRange& r : ranges) {
            const IesProfile p = parse(constant_spec(r.v, hs, I));
            for (double g = 0; g <= 180; g += 7.5) {
                for (double c : {-725.0, -30.0, 0.0, 12.3, 89.0, 90.0, 179.9, 200.0, 299.0, 359.99, 360.0, 400.0}) {
                    const double expected = (g >= r.lo && g <= r.hi) ? I : 0;
                    EXPECT_EQ(eval_ies(p, g, c), expected) << g << " " << c;
                    EXPECT_EQ(eval_ies(p, g, c, IesInterpolation::catmull_rom), expected) << g << " " << c;
                }
            }
        }
    }
}

TEST(IesEval, SymmetryFromHorizontalAngles) {
    const std::vector<double> v = {0, 90};
    EXPECT_EQ(parse(constant_spec(v, h_single, 1)).symmetry, IesSymmetry::single_plane);
    EXPECT_EQ(parse(constant_spec(v, h_quadrant, 1)).symmetry, IesSymmetry::quadrant);
    EXPECT_EQ(parse(constant_spec(v, h_half, 1)).symmetry, IesSymmetry::half);
    EXPECT_EQ(parse(constant_spec(v, h_half90, 1)).symmetry, IesSymmetry::half_90_270);
    EXPECT_EQ(parse(constant_spec(v, h_full, 1)).symmetry, IesSymmetry::full);
    EXPECT_EQ(parse(constant_spec(v, h_full_gap, 1)).symmetry, IesSymmetry::full);
}

TEST(IesEval, TableAnglesGiveTheEntryExactly) {
    const std::vector<double> v = {0, 2.5, 7, 15.3, 40, 90, 123.7, 180};
    for (const auto& hs : {h_single, h_quadrant, h_half, h_half90, h_full, h_full_gap}) {
        const IesProfile p = parse(varied_spec(v, hs));
        for (size_t i = 0; i < hs.size(); ++i) {
            for (size_t j = 0; j < v.size(); ++j) {
                const double entry = p.candela[i * v.size() + j];
                if (hs[i] == 360) continue;  // C 360 is evaluated as C 0
                EXPECT_EQ(eval_ies(p, v[j], hs[i]), entry) << hs[i] << " " << v[j];
                EXPECT_EQ(eval_ies(p, v[j], hs[i], IesInterpolation::catmull_rom), entry) << hs[i] << " " << v[j];
                EXPECT_EQ(eval_ies(p, v[j], hs[i] + 720), entry);
            }
        }
    }
}

TEST(IesEval, BilinearBetweenEntriesMatchesHandComputation) {
    Spec s;
    s.v = {0, 10, 20};
    s.h = {0, 90, 180};
    s.cd = {100, 200, 220,   // C 0
            300, 500, 540,   // C 90
            50, 60, 70};     // C 180
    const IesProfile p = parse(s);
    // γ 2.5 is 1/4 of the way to 10: 125 at C 0, 350 at C 90; C 45 is halfway.
    EXPECT_DOUBLE_EQ(eval_ies(p, 2.5, 45), 237.5);
    // The half symmetry mirrors C 315 onto C 45.
    EXPECT_DOUBLE_EQ(eval_ies(p, 2.5, 315), 237.5);
    // γ 15, C 135: 520 at C 90, 65 at C 180, halfway: 292.5.
    EXPECT_DOUBLE_EQ(eval_ies(p, 15, 135), 292.5);
    EXPECT_DOUBLE_EQ(eval_ies(p, 15, 225), 292.5);
}

TEST(IesEval, FullTableWrapsBetweenLastAngleAndThreeSixty) {
    Spec s;
    s.v = {0, 90};
    s.h = {0, 90, 180, 270};
    s.cd = {100, 100, 200, 200, 300, 300, 500, 500};
    const IesProfile p = parse(s);
    // Between C 270 (500) and C 360 = C 0 (100).
    EXPECT_DOUBLE_EQ(eval_ies(p, 30, 315), 300);
    EXPECT_DOUBLE_EQ(eval_ies(p, 30, 337.5), 200);
    EXPECT_DOUBLE_EQ(eval_ies(p, 30, -22.5), 200);
}

TEST(IesEval, QuadrantUnfolding) {
    const IesProfile p = parse(varied_spec(range(0, 180, 10), {0, 22.5, 45, 67.5, 90}));
    for (auto interp : {IesInterpolation::bilinear, IesInterpolation::catmull_rom}) {
        for (double g : {3.0, 27.0, 88.0, 131.0}) {
            for (double c : {0.0, 11.0, 33.3, 45.0, 71.0, 90.0}) {
                const double ref = eval_ies(p, g, c, interp);
                EXPECT_NEAR(eval_ies(p, g, 180 - c, interp), ref, 1e-9 * ref);
                EXPECT_NEAR(eval_ies(p, g, 180 + c, interp), ref, 1e-9 * ref);
                EXPECT_NEAR(eval_ies(p, g, 360 - c, interp), ref, 1e-9 * ref);
            }
        }
    }
}

TEST(IesEval, HalfUnfoldingAboutEachPlane) {
    const IesProfile half = parse(varied_spec(range(0, 90, 10), h_half));
    const IesProfile half90 = parse(varied_spec(range(0, 90, 10), h_half90));
    for (double g : {5.0, 44.0}) {
        for (double c : {10.0, 75.0, 100.0, 170.0}) {
            EXPECT_NEAR(eval_ies(half, g, 360 - c), eval_ies(half, g, c), 1e-9);
            EXPECT_NEAR(eval_ies(half90, g, 180 - c), eval_ies(half90, g, c), 1e-9);
        }
    }
    // The 0-180 plane is not a mirror of the half_90_270 table: C 100 and C 260 differ.
    EXPECT_NE(eval_ies(half90, 5, 100), eval_ies(half90, 5, 260));
}

TEST(IesEval, CatmullRomReproducesLinearDataOnUnevenGrid) {
    Spec s;
    s.v = {0, 3, 10, 12, 30, 55, 90};
    s.h = {0};
    for (double g : s.v) s.cd.push_back(10 + 3 * g);
    const IesProfile p = parse(s);
    for (double g = 0; g <= 90; g += 0.7)
        EXPECT_NEAR(eval_ies(p, g, 0, IesInterpolation::catmull_rom), 10 + 3 * g, 1e-9);
}

TEST(IesEval, CatmullRomAcrossTheWrapUsesWrappedNeighbours) {
    // I = 100 + 50 cos(C): a smooth periodic function sampled every 30 degrees.
    Spec s;
    s.v = {0, 90};
    s.h = range(0, 330, 30);
    for (double c : s.h) s.cd.insert(s.cd.end(), 2, 100 + 50 * std::cos(c * pi_d / 180));
    const IesProfile p = parse(s);
    // The cubic at C 345 (between 330 and 360) sees C 300 and C 30 as neighbours
    // and so is symmetric to C 15.
    EXPECT_NEAR(eval_ies(p, 10, 345, IesInterpolation::catmull_rom),
                eval_ies(p, 10, 15, IesInterpolation::catmull_rom), 1e-9);
    // And closer to the true cosine than the chord.
    const double truth = 100 + 50 * std::cos(15 * pi_d / 180);
    EXPECT_LT(std::abs(eval_ies(p, 10, 15, IesInterpolation::catmull_rom) - truth),
              std::abs(eval_ies(p, 10, 15) - truth));
}

TEST(IesEval, CatmullRomClampsAtZero) {
    Spec s;
    s.v = {0, 10, 20, 30, 40, 50, 90};
    s.h = {0};
    s.cd = {0, 0, 0, 1000, 1000, 0, 0};
    const IesProfile p = parse(s);
    // Between γ 10 and 20 the cubic undershoots (tangent 0 at 10, 50 cd/deg
    // at 20): clamped to exactly 0.
    EXPECT_EQ(eval_ies(p, 15, 0, IesInterpolation::catmull_rom), 0.0);
    for (double g = 0; g <= 90; g += 0.25) EXPECT_GE(eval_ies(p, g, 0, IesInterpolation::catmull_rom), 0.0);
    // Bilinear there is 0 too, and 500 halfway up the edge.
    EXPECT_EQ(eval_ies(p, 25, 0), 500);
}

TEST(IesEval, NonFiniteAnglesGiveFiniteValues) {
    const IesProfile p = parse(constant_spec({0, 90}, h_half, 7));
    EXPECT_EQ(eval_ies(p, std::nan(""), 0), 0);
    EXPECT_EQ(eval_ies(p, 10, std::nan("")), 7);
}

// ---------------------------------------------------------------- lamp frame

namespace {

dvec3 rotate(const dvec3& v, dvec3 axis, double deg) {
    axis = glm::normalize(axis);
    const double a = deg * pi_d / 180;
    return v * std::cos(a) + glm::cross(axis, v) * std::sin(a) + axis * glm::dot(axis, v) * (1 - std::cos(a));
}

}  // namespace

TEST(IesAnglesTest, ConventionCounterClockwiseSeenFromAbove) {
    const dvec3 nadir(0, -1, 0), c0(1, 0, 0);
    IesAngles a = ies_angles(nadir, c0, dvec3(0, -1, 0));
    EXPECT_NEAR(a.gamma_deg, 0, 1e-12);
    a = ies_angles(nadir, c0, dvec3(0, 1, 0));
    EXPECT_NEAR(a.gamma_deg, 180, 1e-12);
    a = ies_angles(nadir, c0, dvec3(2, 0, 0));
    EXPECT_NEAR(a.gamma_deg, 90, 1e-12);
    EXPECT_NEAR(a.c_deg, 0, 1e-12);
    // Seen from above (+y, looking down), x to the right, -z is up the page:
    // a quarter turn counter-clockwise from +x.
    a = ies_angles(nadir, c0, dvec3(0, 0, -1));
    EXPECT_NEAR(a.c_deg, 90, 1e-12);
    a = ies_angles(nadir, c0, dvec3(0, 0, 1));
    EXPECT_NEAR(a.c_deg, 270, 1e-12);
    a = ies_angles(nadir, c0, dvec3(1, -1, 1));  // 45 below the horizon, C 315
    EXPECT_NEAR(a.gamma_deg, std::acos(1 / std::sqrt(3.0)) * 180 / pi_d, 1e-12);
    EXPECT_NEAR(a.c_deg, 315, 1e-12);
    // A right-handed turn about "up" (-nadir) is counter-clockwise from above
    // and adds to C.
    const dvec3 d0(1, -0.3, 0.2);
    const double base = ies_angles(nadir, c0, d0).c_deg;
    EXPECT_NEAR(ies_angles(nadir, c0, rotate(d0, -nadir, 40)).c_deg, std::fmod(base + 40, 360.0), 1e-9);
    EXPECT_GT(base, 320);  // the turn crosses C 360 = C 0
}

TEST(IesAnglesTest, C0IsOrthogonalised) {
    const dvec3 nadir(0, -2, 0);
    for (dvec3 d : {dvec3(1, -1, 0.3), dvec3(-0.2, 0.5, -1), dvec3(0.7, 0.1, 0.7)}) {
        const IesAngles a = ies_angles(nadir, dvec3(1, 0, 0), d);
        const IesAngles b = ies_angles(nadir, dvec3(3, 1.5, 0), d);  // tilted towards -nadir
        EXPECT_NEAR(a.gamma_deg, b.gamma_deg, 1e-12);
        EXPECT_NEAR(a.c_deg, b.c_deg, 1e-12);
    }
    EXPECT_TRUE(ies_frame_valid(nadir, dvec3(3, 1.5, 0)));
    EXPECT_FALSE(ies_frame_valid(nadir, dvec3(0, 5, 0)));
    EXPECT_FALSE(ies_frame_valid(dvec3(0), dvec3(1, 0, 0)));
    // A parallel c0 still gives finite angles.
    const IesAngles c = ies_angles(nadir, dvec3(0, 1, 0), dvec3(1, 0, 0));
    EXPECT_NEAR(c.gamma_deg, 90, 1e-12);
    EXPECT_TRUE(std::isfinite(c.c_deg));
}

TEST(IesAnglesTest, RotatingTheLampRotatesThePattern) {
    const dvec3 nadir(0, -1, 0), c0(1, 0, 0);
    const std::vector<dvec3> dirs = {dvec3(0.3, -1, 0.2), dvec3(-1, 0.2, 0.5), dvec3(0, 1, 0.01),
                                     dvec3(0.5, -0.5, -0.7)};
    struct Turn {
        dvec3 axis;
        double deg;
    };
    for (const Turn& t : {Turn{{1, 2, 3}, 37}, Turn{{0, 1, 0}, 90}, Turn{{-1, 0, 0.4}, 160}}) {
        const dvec3 n2 = rotate(nadir, t.axis, t.deg), c2 = rotate(c0, t.axis, t.deg);
        for (const dvec3& d : dirs) {
            const IesAngles a = ies_angles(nadir, c0, d);
            const IesAngles b = ies_angles(n2, c2, rotate(d, t.axis, t.deg));
            EXPECT_NEAR(a.gamma_deg, b.gamma_deg, 1e-9);
            EXPECT_NEAR(a.c_deg, b.c_deg, 1e-9);
        }
    }
    // And the intensity seen along a rotated direction follows the lamp.
    const IesProfile p = parse(varied_spec(range(0, 180, 10), h_full));
    const dvec3 n2 = rotate(nadir, {1, 1, 0}, 70), c2 = rotate(c0, {1, 1, 0}, 70);
    for (const dvec3& d : dirs) {
        const IesAngles a = ies_angles(nadir, c0, d), b = ies_angles(n2, c2, rotate(d, {1, 1, 0}, 70));
        EXPECT_NEAR(eval_ies(p, a.gamma_deg, a.c_deg), eval_ies(p, b.gamma_deg, b.c_deg), 1e-6);
    }
}

// ---------------------------------------------------------------- flux

TEST(IesFlux, ConstantOverTheSphereIsFourPiI) {
    const double I = 250;
    for (const auto& hs : {h_single, h_quadrant, h_half, h_half90, h_full, h_full_gap}) {
        const IesProfile p = parse(constant_spec({0, 20, 45, 90, 130, 180}, hs, I));
        EXPECT_NEAR(total_lumens(p), 4 * pi_d * I, 1e-9 * 4 * pi_d * I);
        EXPECT_NEAR(total_lumens(p, IesInterpolation::catmull_rom), 4 * pi_d * I, 1e-9 * 4 * pi_d * I);
    }
    // A lower or upper hemisphere only: 2πI.
    EXPECT_NEAR(total_lumens(parse(constant_spec({0, 90}, h_half, I))), 2 * pi_d * I, 1e-9 * I);
    EXPECT_NEAR(total_lumens(parse(constant_spec({90, 180}, h_half, I))), 2 * pi_d * I, 1e-9 * I);
}

TEST(IesFlux, CosineDistributionIsPiI0) {
    // Linear interpolation of the concave cos lies below it by at most
    // h²/8·I0 with h = 1° = 0.01745 rad: 3.8e-5 relative.
    const double I0 = 1000;
    Spec s;
    s.v = range(0, 90, 1);
    s.h = {0};
    for (double g : s.v) s.cd.push_back(I0 * std::cos(g * pi_d / 180));
    s.cd.back() = 0;
    const double flux = total_lumens(parse(s));
    EXPECT_NEAR(flux, pi_d * I0, 3.8e-5 * pi_d * I0);
    EXPECT_LT(flux, pi_d * I0);
}

TEST(IesFlux, OnePanelLinearRampIsExact) {
    // I(γ) = I0 (1 - γ/(π/2)) between the only two angles 0 and 90:
    // 2π I0 ∫ (1 - 2γ/π) sin γ dγ = 2π I0 (1 - 2/π) = (2π - 4) I0.
    Spec s;
    s.v = {0, 90};
    s.h = {0};
    s.cd = {1000, 0};
    EXPECT_NEAR(total_lumens(parse(s)), (2 * pi_d - 4) * 1000, 1e-11 * 1000);
}

TEST(IesFlux, LinearInCIsIntegratedExactly) {
    // Half table, constant in γ over 0..180, a at C 0 and b at C 180,
    // linear between and mirrored: flux = 2 · π(a + b)/2 · 2 = 2π(a + b).
    const double a = 100, b = 400;
    Spec s;
    s.v = {0, 180};
    s.h = {0, 180};
    s.cd = {a, a, b, b};
    EXPECT_NEAR(total_lumens(parse(s)), 2 * pi_d * (a + b), 1e-11 * (a + b));
}

TEST(IesFlux, QuadrantAndTheSameTableUnfoldedAgree) {
    const std::vector<double> v = range(0, 90, 15);
    const Spec quad = varied_spec(v, {0, 45, 90});
    // The same distribution written out over 0..360.
    Spec full;
    full.v = v;
    full.h = range(0, 360, 45);
    const int fold[] = {0, 1, 2, 1, 0, 1, 2, 1, 0};
    for (int k : fold) full.cd.insert(full.cd.end(), quad.cd.begin() + k * v.size(), quad.cd.begin() + (k + 1) * v.size());
    EXPECT_NEAR(total_lumens(parse(quad)), total_lumens(parse(full)), 1e-9 * total_lumens(parse(full)));
}

TEST(IesFlux, SummaryNamesTheFacts) {
    Spec s = constant_spec({0, 45, 90}, h_quadrant, 200);
    s.cd[2 * 3 + 1] = 900;  // C 60, γ 45
    const std::string text = ies_summary(parse(s));
    EXPECT_NE(text.find("quadrant"), std::string::npos) << text;
    EXPECT_NE(text.find("900 cd at gamma 45 deg, C 60 deg"), std::string::npos) << text;
    EXPECT_NE(text.find("1000"), std::string::npos) << text;  // stated lumens
    EXPECT_NE(text.find("LM-63-2002"), std::string::npos) << text;
}

// ---------------------------------------------------------------- errors

namespace {

Spec good_spec() { return varied_spec({0, 45, 90}, {0, 90}); }

// Lines of make_ies(good_spec()): 1 header, 2-3 keywords, 4 TILT, 5 lamps,
// 6 factors, 7 vertical, 8 horizontal, 9-10 candela.
void expect_error_at(const std::string& text, int line, const std::string& part) {
    const std::string msg = error_of(text);
    EXPECT_EQ(msg.rfind("bad.ies:" + std::to_string(line) + ": ", 0), 0u) << "message: " << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << "message: " << msg;
}

std::string replace_line(const std::string& text, int line, const std::string& with) {
    std::istringstream in(text);
    std::string out, l;
    for (int i = 1; std::getline(in, l); ++i) out += (i == line ? with : l) + "\n";
    return out;
}

}  // namespace

TEST(IesErrors, GoodSpecParses) { EXPECT_EQ(error_of(make_ies(good_spec())), ""); }

TEST(IesErrors, Truncated) {
    std::string text = make_ies(good_spec());
    text = replace_line(text, 10, "100 200");  // one candela short
    expect_error_at(text, 10, "file ends early");
    expect_error_at("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3\n", 3, "file ends early");
}

TEST(IesErrors, WrongCounts) {
    Spec s = good_spec();
    std::string text = make_ies(s);
    expect_error_at(replace_line(text, 5, "1 1000 1 0 2 1 2 0.1 0.2 0"), 5, "number of vertical angles");
    expect_error_at(replace_line(text, 5, "1 1000 1 3 2.5 1 2 0.1 0.2 0"), 5, "number of horizontal angles");
    // One candela too many in the last plane.
    expect_error_at(replace_line(text, 10, "1 2 3 4"), 10, "unexpected value '4'");
    // Counts that say more vertical angles than given: the values shift and the
    // angle list stops increasing.
    expect_error_at(replace_line(text, 5, "1 1000 1 4 2 1 2 0.1 0.2 0"), 8, "must increase");
}

TEST(IesErrors, NonNumericToken) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 9, "100 12x 300"), 9, "got '12x'");
    expect_error_at(replace_line(text, 6, "1 abc 50"), 6, "ballast-lamp");
}

// The file's text in a message has its control characters and bytes past
// ASCII as \xNN, and at most 60 bytes of it: a binary file does not write
// its bytes to the terminal.
TEST(IesErrors, QuotedTextIsPrintable) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 9, std::string("100 1\x01\xff 300")), 9, "got '1\\x01\\xff'");
    const std::string long_word = "1" + std::string(100, 'x');
    expect_error_at(replace_line(text, 9, "100 " + long_word + " 300"), 9, "got '" + long_word.substr(0, 60) + "...'");
    expect_error_at("IESNA:LM-63-2002\n[MANUF\x1b[31m\nTILT=NONE\n", 2, "without a closing ']': '[MANUF\\x1b[31m'");
}

TEST(IesErrors, NegativeCandela) {
    expect_error_at(replace_line(make_ies(good_spec()), 10, "5 -3 7"), 10, "negative");
}

// A candela value must be a float intensity once the factors are applied
// (3e38, the colour bound): beyond it the lamp would render as Inf, which
// no measured table means.
TEST(IesErrors, CandelaBeyondTheFloatRangeIsRejectedWithTheBound) {
    const std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 10, "5 1e39 7"), 10, "candela value 1e+39 at horizontal angle 90, vertical angle 45 exceeds 3e38");
    // The lamp line's multiplier (1e300) times 1e10 overflows even a double.
    const std::string overflow = replace_line(replace_line(text, 5, "1 1000 1e300 3 2 1 2 0.1 0.2 0"), 9, "1e10 0 0");
    expect_error_at(overflow, 9, "candela value 1e+10 at horizontal angle 0, vertical angle 0 times the factors 1e+300 exceeds 3e38");
    // Ballast factors take part too: 2e38 · 2 is past the bound, 3e38 · 1 is not.
    expect_error_at(replace_line(replace_line(text, 6, "2 1 50"), 9, "2e38 1 1"), 9, "times the factors 2 exceeds 3e38");
    EXPECT_EQ(error_of(replace_line(text, 9, "3e38 1 1")), "");
}

// The counts' message states both ends of the range that is checked.
TEST(IesErrors, CountsStateTheirRange) {
    const std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 5, "1 1000 1 2000000 2 1 2 0.1 0.2 0"), 5, "must be a whole number in [2, 1000000], got 2000000");
    expect_error_at(replace_line(text, 5, "1 1000 1 1 2 1 2 0.1 0.2 0"), 5, "must be a whole number in [2, 1000000], got 1");
}

TEST(IesErrors, NonMonotonicAngles) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 7, "0 50 45"), 7, "45 follows 50");
    expect_error_at(replace_line(text, 8, "90 0"), 8, "must increase");
}

TEST(IesErrors, AnglesOutOfRange) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 7, "0 45 190"), 7, "out of range");
    expect_error_at(replace_line(text, 8, "0 45"), 8, "last horizontal angle");
    expect_error_at(replace_line(text, 8, "10 90"), 8, "first horizontal angle");
}

TEST(IesErrors, MissingTiltLine) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 4, "[OTHER] no tilt"), 5, "missing TILT");
    expect_error_at("IESNA:LM-63-2002\n[TEST] x\n[MANUFAC] y\n", 3, "missing TILT");
}

TEST(IesErrors, TiltFileRejected) {
    expect_error_at(replace_line(make_ies(good_spec()), 4, "TILT=lamp.tlt"), 4, "external tilt file");
}

TEST(IesErrors, TypeAAndBRejected) {
    std::string text = make_ies(good_spec());
    expect_error_at(replace_line(text, 5, "1 1000 1 3 2 2 2 0.1 0.2 0"), 5, "type B (2) is not supported");
    expect_error_at(replace_line(text, 5, "1 1000 1 3 2 3 2 0.1 0.2 0"), 5, "type A (3) is not supported");
}

TEST(IesErrors, MissingFile) {
    EXPECT_THROW(load_ies("/nonexistent/dir/x.ies"), InputError);
}

// ---------------------------------------------------------------- shipped files

namespace {

const std::filesystem::path ies_dir = std::filesystem::path(GLANZ_SOURCE_DIR) / "scenes" / "ies";

// The flux of the bilinear interpolant of the table, integrated here in
// closed form. On a panel [C0, C1] × [γ0, γ1] the interpolant is linear in
// C, so the trapezoid rule in C is exact; in γ it is I0 + (I1 − I0)·t with
// t = (γ − γ0)/h, and ∫ sin γ dγ = cos γ0 − cos γ1,
// ∫ t sin γ dγ = (sin γ1 − sin γ0)/h − cos γ1.
double closed_form_lumens(const IesProfile& p) {
    const std::size_t nv = p.vertical_deg.size(), nh = p.horizontal_deg.size();
    const double rad = pi_d / 180;
    // ∫ I(γ) sin γ dγ over the vertical range for horizontal plane h.
    auto gamma_integral = [&](std::size_t h) {
        double sum = 0;
        for (std::size_t j = 0; j + 1 < nv; ++j) {
            const double g0 = p.vertical_deg[j] * rad, g1 = p.vertical_deg[j + 1] * rad, len = g1 - g0;
            const double w1 = (std::sin(g1) - std::sin(g0)) / len - std::cos(g1);
            const double w0 = std::cos(g0) - std::cos(g1) - w1;
            sum += w0 * p.candela[h * nv + j] + w1 * p.candela[h * nv + j + 1];
        }
        return sum;
    };
    if (nh == 1) return 2 * pi_d * gamma_integral(0);  // the same in every plane
    double over_c = 0;
    for (std::size_t i = 0; i + 1 < nh; ++i)
        over_c += 0.5 * (p.horizontal_deg[i + 1] - p.horizontal_deg[i]) * rad * (gamma_integral(i) + gamma_integral(i + 1));
    // The unfolding: a quadrant table (C 0..90) is mirrored into four, a
    // half table (0..180 or 90..270) into two; a full one that stops short
    // of 360 closes the gap towards C 0 linearly.
    switch (p.symmetry) {
        case IesSymmetry::quadrant: return 4 * over_c;
        case IesSymmetry::half:
        case IesSymmetry::half_90_270: return 2 * over_c;
        case IesSymmetry::full:
            return over_c + 0.5 * (360 - p.horizontal_deg.back()) * rad * (gamma_integral(nh - 1) + gamma_integral(0));
        case IesSymmetry::single_plane: break;
    }
    ADD_FAILURE() << "unexpected symmetry";
    return 0;
}

}  // namespace

// The shipped profiles' flux against the closed form above. The library's
// Gauss-Legendre rule integrates sin γ over panels of at most 10° with an
// error below 1e-12 relative; 1e-9 leaves room for the summation order.
TEST(IesFiles, ShippedProfilesFluxMatchesTheClosedForm) {
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(ies_dir)) {
        if (e.path().extension() != ".ies") continue;
        ++files;
        const IesProfile p = load_ies(e.path().string());
        const double want = closed_form_lumens(p);
        EXPECT_GT(want, 0) << e.path().filename();
        EXPECT_NEAR(total_lumens(p), want, 1e-9 * want) << e.path().filename();
        testing::Test::RecordProperty(e.path().filename().string(), std::to_string(want));
    }
    EXPECT_EQ(files, 3);
}

// The closed form itself, on tables whose flux is known: a constant table
// over the whole sphere (4πI) in every symmetry, and the one-panel ramp.
TEST(IesFiles, ClosedFormOfKnownTables) {
    for (const auto& hs : {h_single, h_quadrant, h_half, h_half90, h_full, h_full_gap}) {
        const IesProfile p = parse(constant_spec({0, 20, 45, 90, 130, 180}, hs, 250));
        EXPECT_NEAR(closed_form_lumens(p), 4 * pi_d * 250, 1e-12 * 4 * pi_d * 250);
    }
    Spec ramp;
    ramp.v = {0, 90};
    ramp.h = {0, 90};
    ramp.cd = {1000, 0, 1000, 0};
    EXPECT_NEAR(closed_form_lumens(parse(ramp)), (2 * pi_d - 4) * 1000, 1e-12 * 1000);
}

TEST(IesFiles, ShippedProfilesParse) {
    struct Case {
        const char* file;
        IesVersion version;
        IesSymmetry symmetry;
    };
    for (const Case& c : {Case{"narrow_downlight.ies", IesVersion::lm63_2002, IesSymmetry::single_plane},
                          Case{"batwing_wide.ies", IesVersion::lm63_1995, IesSymmetry::quadrant},
                          Case{"wall_washer_asym.ies", IesVersion::lm63_1991, IesSymmetry::half}}) {
        const IesProfile p = load_ies((ies_dir / c.file).string());
        EXPECT_EQ(p.version, c.version) << c.file;
        EXPECT_EQ(p.symmetry, c.symmetry) << c.file;
        // A luminaire gives out less than its lamps, and more than nothing.
        const double flux = total_lumens(p);
        EXPECT_GT(flux, 0.3 * stated_lumens(p)) << c.file;
        EXPECT_LT(flux, stated_lumens(p)) << c.file;
    }
    // The downlight peaks at the nadir; the wall washer throws towards C 0.
    const IesProfile down = load_ies((ies_dir / "narrow_downlight.ies").string());
    EXPECT_GT(eval_ies(down, 0, 0), 10 * eval_ies(down, 30, 0));
    const IesProfile wash = load_ies((ies_dir / "wall_washer_asym.ies").string());
    EXPECT_TRUE(wash.tilt_included);
    EXPECT_GT(eval_ies(wash, 50, 0), 5 * eval_ies(wash, 50, 180));
    EXPECT_DOUBLE_EQ(eval_ies(wash, 50, 30), eval_ies(wash, 50, 330));
}

// ---------------------------------------------------------------- plot

TEST(IesPlot, WritesPngWithNadirAtTheBottom) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("glanz_ies_plot_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path png = dir / "down.png";
    const IesProfile p = load_ies((ies_dir / "narrow_downlight.ies").string());
    IesPlotParams params;
    params.size = 200;
    write_ies_polar_plot(p, png.string(), params);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temp file left

    OIIO::ImageBuf img(png.string());
    ASSERT_TRUE(img.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << img.geterror();
    ASSERT_EQ(img.spec().width, 200);
    ASSERT_EQ(img.spec().height, 200);
    ASSERT_EQ(img.spec().nchannels, 3);
    // The red curve (C 0/180) of a downlight lies below the centre, along the
    // vertical through it.
    int red = 0, above = 0;
    double sum_x = 0;
    for (int y = 0; y < 200; ++y) {
        for (int x = 0; x < 200; ++x) {
            float c[3];
            img.getpixel(x, y, c, 3);
            const bool in_circle = (x - 100) * (x - 100) + (y - 100) * (y - 100) < 80 * 80;  // not the legend
            if (in_circle && c[0] > 0.6f && c[1] < 0.35f && c[2] < 0.35f) {
                ++red;
                sum_x += x;
                if (y < 95) ++above;
            }
        }
    }
    EXPECT_GT(red, 50);
    EXPECT_EQ(above, 0);
    EXPECT_NEAR(sum_x / red, 100, 3);

    // An unwritable path is an InputError and leaves nothing behind.
    EXPECT_THROW(write_ies_polar_plot(p, (dir / "missing" / "x.png").string(), params), InputError);
    fs::remove_all(dir);
}

// Counts that promise more than the file holds, or a table beyond the limit,
// are input errors before the table is allocated (a 1e6 x 1e6 table would
// be 8 TB).
TEST(IesErrors, CountsCheckedBeforeAllocating) {
    const std::string text = make_ies(good_spec());
    // 1e6 x 1e6 (each count at its own maximum): the product is over the limit.
    expect_error_at(replace_line(text, 5, "1 1000 1 1000000 1000000 1 2 0.1 0.2 0"), 5,
                    "1000000 vertical x 1000000 horizontal angles = 1000000000000 candela values, more than the limit of 4194304");
    // 2048 x 2048 = 2^22 is at the limit: accepted by the limit, then short of values.
    expect_error_at(replace_line(text, 5, "1 1000 1 2048 2048 1 2 0.1 0.2 0"), 10,
                    "file ends early: the counts (line 5) say 2048 vertical and 2048 horizontal angles after 8 more fields, "
                    "but only 19 values follow");
    // 2049 x 2048 is one column over.
    expect_error_at(replace_line(text, 5, "1 1000 1 2049 2048 1 2 0.1 0.2 0"), 5, "more than the limit of 4194304");
    // Angles that are all there, the table short: 3 vertical angles x 2
    // horizontal promise 6 values, 5 follow.
    expect_error_at(replace_line(text, 10, "100 200"), 10,
                    "file ends early: the counts (line 5) say 3 vertical x 2 horizontal angles, 6 candela values, but only 5 values follow");
    // 1e6 x 1e6 with every angle there (16 MB of text): the table itself is
    // refused, before the angles are read (it was std::bad_alloc, 8 TB).
    {
        std::ostringstream big;
        big << "IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 1000000 1000000 1 2 0.1 0.2 0\n1 1 50\n";
        char buf[32];
        for (int i = 0; i < 1000000; ++i) big << (std::snprintf(buf, sizeof buf, "%.5f ", i * 0.00018), buf);
        big << "\n";
        for (int i = 0; i < 1000000; ++i) big << (std::snprintf(buf, sizeof buf, "%.5f ", i * 0.00036), buf);
        big << "\n1\n";
        expect_error_at(big.str(), 3, "= 1000000000000 candela values, more than the limit of 4194304");
    }
    // A TILT block with a count of 1e6 and two values.
    Spec s = good_spec();
    s.tilt = "TILT=INCLUDE";
    s.tilt_block = "1\n1000000\n0 1";
    expect_error_at(make_ies(s), 13, "file ends early: the number of TILT angles is 1000000, an angle and a factor each, but only 26 values follow");
}
