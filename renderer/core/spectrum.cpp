#include "core/spectrum.h"

#include "core/color.h"
#include "core/text_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/cie_data.h"
#include "core/error.h"

namespace glanz {

double eval_spectrum(const Spectrum& s, double lambda) {
    const auto& w = s.wavelengths;
    if (w.empty() || lambda < w.front() || lambda > w.back()) return 0.0;
    size_t i = size_t(std::upper_bound(w.begin(), w.end(), lambda) - w.begin());
    if (i == w.size()) return s.values.back();  // lambda == last wavelength
    if (i == 0) return s.values.front();
    double t = (lambda - w[i - 1]) / (w[i] - w[i - 1]);
    return (1 - t) * s.values[i - 1] + t * s.values[i];
}

Spectrum make_constant_spectrum(double v) {
    return Spectrum{{lambda_min, lambda_max}, {v, v}};
}

Spectrum scale_spectrum(const Spectrum& s, double k) {
    Spectrum out = s;
    for (double& v : out.values) v *= k;
    return out;
}

double eval_blackbody(double kelvin, double lambda) {
    // CODATA 2018 (exact since the 2019 SI).
    constexpr double h = 6.62607015e-34, c = 299792458.0, kb = 1.380649e-23;
    if (kelvin <= 0) return 0.0;
    double l = lambda * 1e-9;  // m
    double radiance = 2 * h * c * c / (l * l * l * l * l) / std::expm1(h * c / (l * kb * kelvin));
    return radiance * 1e-9;    // per nm
}

Spectrum make_blackbody_spectrum(double kelvin) {
    if (!(kelvin > 0) || !std::isfinite(kelvin))
        throw InputError("blackbody temperature must be > 0 K, got " + std::to_string(kelvin));
    double norm = eval_blackbody(kelvin, 560.0);
    return make_sampled_spectrum([&](double l) { return eval_blackbody(kelvin, l) / norm; }, 1.0);
}

Spectrum make_cie_illuminant(CieIlluminant which) {
    static const char* files[] = {"A", "D50", "D65", "E", "F1", "F2", "F3", "F4",
                                  "F5", "F6", "F7", "F8", "F9", "F10", "F11", "F12"};
    if (which == CieIlluminant::E) return make_constant_spectrum(1.0);
    const CieTable& t =
        load_cie_table(std::string("illuminant/CIE-") + files[int(which)] + ".sp");
    if (t.rows.size() != 1) throw InputError(t.file + ": expected one set of values");
    return cie_table_spectrum(t, 0);
}

Spectrum make_cie_illuminant(std::string_view name) {
    static const std::pair<const char*, CieIlluminant> names[] = {
        {"A", CieIlluminant::A},     {"D50", CieIlluminant::D50}, {"D65", CieIlluminant::D65},
        {"E", CieIlluminant::E},     {"F1", CieIlluminant::F1},   {"F2", CieIlluminant::F2},
        {"F3", CieIlluminant::F3},   {"F4", CieIlluminant::F4},   {"F5", CieIlluminant::F5},
        {"F6", CieIlluminant::F6},   {"F7", CieIlluminant::F7},   {"F8", CieIlluminant::F8},
        {"F9", CieIlluminant::F9},   {"F10", CieIlluminant::F10}, {"F11", CieIlluminant::F11},
        {"F12", CieIlluminant::F12}};
    std::string upper(name);
    for (char& c : upper) c = char(std::toupper((unsigned char)c));
    for (const auto& [n, which] : names)
        if (upper == n) return make_cie_illuminant(which);
    throw InputError("unknown CIE illuminant '" + std::string(name) +
                     "': expected A, D50, D65, E or F1 ... F12");
}

Spectrum make_daylight_spectrum(double cct) {
    if (!(cct >= 4000 && cct <= 25000))
        throw InputError("daylight CCT must be in [4000, 25000] K, got " + std::to_string(cct));
    // Step 1: chromaticity of the daylight locus (CIE 15:2004, eq. 3.3-3.4).
    double t = cct, t2 = t * t, t3 = t2 * t;
    double x = cct <= 7000 ? -4.6070e9 / t3 + 2.9678e6 / t2 + 0.09911e3 / t + 0.244063
                           : -2.0064e9 / t3 + 1.9018e6 / t2 + 0.24748e3 / t + 0.237040;
    double y = -3.000 * x * x + 2.870 * x - 0.275;
    // Step 2: weights of the basis. CIE 15 rounds M1 and M2 to 3 decimals,
    // which is how the published D65 table was made.
    double m = 0.0241 + 0.2562 * x - 0.7341 * y;
    double m1 = std::round((-1.3515 - 1.7703 * x + 5.9114 * y) / m * 1000) / 1000;
    double m2 = std::round((0.0300 - 31.4424 * x + 30.0717 * y) / m * 1000) / 1000;
    // Step 3: S0 + M1 S1 + M2 S2; S0(560) = 100 and S1(560) = S2(560) = 0.
    const CieTable& basis = load_cie_table("ref/CIE-1986-daylight-SPD.cmf");
    if (basis.rows.size() != 3) throw InputError(basis.file + ": expected 3 sets (S0, S1, S2)");
    Spectrum s{basis.wavelengths, {}};
    for (size_t i = 0; i < s.wavelengths.size(); ++i)
        s.values.push_back(
            (basis.rows[0][i] + m1 * basis.rows[1][i] + m2 * basis.rows[2][i]) / 100.0);
    return s;
}

Spectrum make_tcs_spectrum(int index) {
    const CieTable& t = load_cie_table("ref/CIE-TCS.sp");
    char id[8];
    std::snprintf(id, sizeof id, "TCS%02d", index);
    for (size_t r = 0; r < t.rows.size(); ++r)
        if (t.ids[r] == id) return cie_table_spectrum(t, r);
    throw InputError(t.file + ": no test colour sample " + std::string(id));
}

Spectrum parse_spectrum_text(std::string_view text, const std::string& file_name) {
    Spectrum s;
    std::istringstream in{std::string(text)};
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        auto where = [&] { return file_name + ":" + std::to_string(number) + ": "; };
        line = line.substr(0, line.find('#'));
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream fields(line);
        std::vector<std::string> f;
        for (std::string w; fields >> w;) f.push_back(w);
        if (f.empty()) continue;
        if (f.size() != 2)
            throw InputError(where() + "expected two columns (wavelength value), got " +
                             std::to_string(f.size()));
        double v[2];
        for (int k = 0; k < 2; ++k) {
            char* end = nullptr;
            v[k] = std::strtod(f[k].c_str(), &end);
            if (end == f[k].c_str() || *end != '\0' || !std::isfinite(v[k]))
                throw InputError(where() + "not a number: '" + f[k] + "'");
        }
        if (!(v[0] > 0)) throw InputError(where() + "wavelength must be > 0 nm, got " + f[0]);
        if (!s.wavelengths.empty() && !(v[0] > s.wavelengths.back()))
            throw InputError(where() + "wavelengths must increase, got " + f[0] + " after " +
                             std::to_string(s.wavelengths.back()));
        if (!(v[1] >= 0 && v[1] <= max_color_channel))
            throw InputError(where() + "value must be in [0, 3e38], got " + f[1]);
        s.wavelengths.push_back(v[0]);
        s.values.push_back(v[1]);
    }
    if (s.wavelengths.size() < 2)
        throw InputError(file_name + ": needs at least two samples, got " +
                         std::to_string(s.wavelengths.size()));
    return s;
}

Spectrum load_spectrum_file(const std::string& path) {
    return parse_spectrum_text(read_text_file(path, "spectrum file"), path);
}

SpectralBins make_spectral_bins(double step) {
    double n = (lambda_max - lambda_min) / step;
    if (!(step > 0) || std::abs(n - std::round(n)) > 1e-9)
        throw InputError("spectral bin width must divide 470 nm, got " + std::to_string(step));
    SpectralBins b;
    b.step = step;
    int count = int(std::round(n));
    for (int i = 0; i <= count; ++i) {
        b.wavelengths.push_back(lambda_min + (lambda_max - lambda_min) * i / count);
        b.weights.push_back(i == 0 || i == count ? 0.5 * step : step);
    }
    return b;
}

SampledWavelengths sample_wavelengths(double u, int count) {
    SampledWavelengths s;
    s.count = std::clamp(count, 1, max_wavelengths);
    u = std::clamp(u, 0.0, std::nextafter(1.0, 0.0));
    double range = lambda_max - lambda_min;
    for (int i = 0; i < s.count; ++i) {
        s.lambda[i] = lambda_min + range * (u + i) / s.count;
        s.pdf[i] = 1.0 / range;
    }
    return s;
}

}  // namespace glanz
