#pragma once
// IES LM-63 photometric files: the table of a goniometric light.
//
// Read: LM-63-1986 (no header line, free text up to TILT=), LM-63-1991
// ("IESNA91"), LM-63-1995 ("IESNA:LM-63-1995") and LM-63-2002
// ("IESNA:LM-63-2002"). A first line that is none of these is read as a 1986
// label line, so later revisions still load, without their keyword meaning.
//
// Decisions a user can see:
// - Only photometric type C (1) is read. Types A (3) and B (2) measure on
//   planes through a horizontal axis; converting them would resample the table
//   and change the values at the measured angles, so they are rejected with a
//   message that says so.
// - TILT=NONE is the common case. TILT=INCLUDE is read and checked (lamp
//   geometry, tilt angle count, angles, factors) and then not applied: the
//   factors describe how lamp output changes when the luminaire is tilted away
//   from its test position, and the table is used as measured. TILT=<file> is
//   rejected, since it names a file outside this one.
// - The candela multiplier, the ballast factor and the ballast-lamp
//   photometric factor (the field 2002 calls "future use", which must be 1
//   there) are multiplied into the stored candela values.
// - Horizontal symmetry follows from the horizontal angles: {0} single plane
//   (rotationally symmetric), 0..90 quadrant, 0..180 half (mirror about the
//   0-180 plane), 90..270 half (mirror about the 90-270 plane, as 1995
//   allows), and a last angle in (180, 360] no symmetry. The vertical angles
//   may cover any increasing part of [0, 180]; typical are 0..90, 90..180 and
//   0..180. Outside the vertical range the intensity is 0.
//
// Angles (LM-63-2002, section 3): the vertical angle γ is measured from the
// nadir (γ = 0 straight down); the horizontal angle C of type C photometry is
// measured counter-clockwise seen from above the luminaire, i.e. looking along
// the nadir towards the ground. See ies_angles().
//
// Errors are glanz::InputError with "<file>:<line>: <what is wrong>".
#include "core/math.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glanz {

enum class IesVersion { lm63_1986, lm63_1991, lm63_1995, lm63_2002 };

enum class IesSymmetry {
    single_plane,  // one horizontal angle (0): the same in every C plane
    quadrant,      // 0..90: mirrored about the 0-180 and the 90-270 plane
    half,          // 0..180: mirrored about the 0-180 plane
    half_90_270,   // 90..270: mirrored about the 90-270 plane
    full,          // last angle in (180, 360]: no symmetry, wraps at 360
};

enum class IesInterpolation {
    bilinear,     // linear in γ and in C
    catmull_rom,  // cubic Hermite with finite-difference tangents, clamped at 0
};

struct IesProfile {
    std::string source;  // file name, for messages
    IesVersion version = IesVersion::lm63_2002;
    // [KEYWORD] lines in file order, e.g. {"MANUFAC", "Acme"}; repeated
    // keywords ([MORE]) stay separate entries.
    std::vector<std::pair<std::string, std::string>> keywords;

    int lamp_count = 1;
    double lumens_per_lamp = -1;  // -1: absolute photometry, no lamp lumens
    double candela_multiplier = 1;
    double ballast_factor = 1;
    double ballast_lamp_factor = 1;  // "future use" in 2002
    double input_watts = 0;
    int photometric_type = 1;  // always 1 (type C) once loaded
    int units_type = 1;        // 1 feet, 2 metres
    double width = 0, length = 0, height = 0;

    bool tilt_included = false;  // TILT=INCLUDE was read (and not applied)
    int tilt_lamp_geometry = 0;
    std::vector<double> tilt_angles, tilt_factors;

    std::vector<double> vertical_deg;    // γ, strictly increasing, in [0, 180]
    std::vector<double> horizontal_deg;  // C, strictly increasing, see symmetry
    // Candela, horizontal-major as in the file: candela[h * nv + v] for
    // horizontal angle h and vertical angle v, with all factors applied.
    std::vector<double> candela;
    IesSymmetry symmetry = IesSymmetry::single_plane;
};

// The most candela values a table may hold (vertical x horizontal angles):
// 2^22, 32 MiB of doubles, 64 times a 1-degree grid over the sphere
// (181 x 361); more is an input error before anything is allocated.
constexpr std::size_t max_ies_values = std::size_t(1) << 22;

// Parses the text of an IES file; `name` is used in messages.
IesProfile parse_ies(std::string_view text, const std::string& name);
// Reads and parses a file; a file that cannot be read is an InputError too.
IesProfile load_ies(const std::string& path);

// Candela towards vertical angle gamma_deg and horizontal angle c_deg (any
// value; C wraps at 360, the symmetry of the file unfolds the rest). At the
// table's angles the result is the table entry, bit for bit. Outside the
// vertical range it is 0. Catmull-Rom uses the tangent (p[i+1]-p[i-1]) /
// (x[i+1]-x[i-1]) on the possibly uneven grid; across a C symmetry plane or
// the 360 wrap the neighbours are the mirrored / wrapped entries, at the ends
// of the vertical range the tangent is one-sided. A cubic may dip below 0
// next to a steep edge; it is clamped there, since an intensity is never
// negative.
double eval_ies(const IesProfile& profile, double gamma_deg, double c_deg,
                IesInterpolation interpolation = IesInterpolation::bilinear);

struct IesAngles {
    double gamma_deg = 0;  // [0, 180]
    double c_deg = 0;      // [0, 360)
};

// The photometric angles of the world direction `dir` leaving the lamp.
// `nadir` is the γ = 0 axis, `c0` points into the C = 0 half-plane; c0 is
// orthogonalised against nadir, so it need not be exactly perpendicular (the
// caller rejects a c0 parallel to nadir when loading the scene; here a
// parallel c0 falls back to an arbitrary perpendicular, never NaN).
// C = 90 lies counter-clockwise of C = 0 seen from above, looking along the
// nadir: its direction is c0 × nadir. With nadir = -y and c0 = +x (y up, right
// handed), C = 90 is -z. None of the vectors needs to be unit length.
IesAngles ies_angles(const dvec3& nadir, const dvec3& c0, const dvec3& dir);
inline IesAngles ies_angles(const vec3& nadir, const vec3& c0, const vec3& dir) {
    return ies_angles(dvec3(nadir), dvec3(c0), dvec3(dir));
}

// True when c0 has a direction perpendicular to nadir (not parallel, not zero).
bool ies_frame_valid(const dvec3& nadir, const dvec3& c0);

// Luminous flux in lumens of the interpolated distribution: ∫ I(γ, C) sin γ dγ dC
// over the sphere. Rule: composite Gauss-Legendre with 5 points per panel in
// γ and in C. The panels are bounded by the table angles, so every kink of the
// interpolant lies on a panel edge; γ panels wider than 10 degrees are split.
// The C integral covers the range the table spans, times the copies its
// symmetry makes (4 quadrant, 2 half, 2π rad for a single plane). The bilinear
// interpolant (linear × sin γ per panel) is integrated to about 1e-12
// relative; Catmull-Rom is cubic in C, so C is exact there too.
double total_lumens(const IesProfile& profile,
                    IesInterpolation interpolation = IesInterpolation::bilinear);

// Lamp lumens stated by the file (lamps × lumens per lamp), or -1 for
// absolute photometry.
double stated_lumens(const IesProfile& profile);

// Several lines for a log or `glanz --info`: version, type, symmetry, angle
// ranges and counts, peak candela and its direction, flux by integration
// against the lumens the file states.
std::string ies_summary(const IesProfile& profile);

const char* to_string(IesSymmetry symmetry);
const char* to_string(IesVersion version);

}  // namespace glanz
