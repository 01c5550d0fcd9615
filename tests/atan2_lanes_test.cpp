// atan2_lanes against the scalar std::atan2: within glibc's stated 4 ulp of
// the vector form (core/atan2_lanes.h), in every quadrant, over magnitudes
// from 1e-300 to 1e300, and on the axes.
#include "core/atan2_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace glanz {
namespace {

// |a - b| in units in the last place of b (b ≠ 0), or |a| over the smallest normal.
double ulps(double a, double b) {
    const double ulp = b != 0.0 ? std::nextafter(std::abs(b), INFINITY) - std::abs(b) : std::numeric_limits<double>::min();
    return std::abs(a - b) / ulp;
}

TEST(Atan2Lanes, WithinFourUlpOfTheScalarAtan2) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-300.0, 300.0);
    std::vector<double> y, x;
    for (int k = 0; k < 40000; ++k) {
        const double scale = std::pow(10.0, exponent(rng) / (k % 2 ? 1.0 : 100.0));
        y.push_back(unit(rng) * scale);
        x.push_back(unit(rng) * (k % 3 ? scale : std::pow(10.0, exponent(rng))));
    }
    for (double a : {0.0, -0.0, 1.0, -1.0, 1e-300, -1e300})
        for (double b : {0.0, -0.0, 1.0, -1.0, 1e-300, -1e300}) {
            y.push_back(a);
            x.push_back(b);
        }
    while (y.size() % 4) {
        y.push_back(1.0);
        x.push_back(1.0);
    }
    std::vector<double> out(y.size());
    atan2_lanes(y.data(), x.data(), out.data(), int(y.size()));
    double worst = 0.0;
    for (std::size_t k = 0; k < y.size(); ++k) {
        const double expected = std::atan2(y[k], x[k]);
        worst = std::max(worst, ulps(out[k], expected));
        ASSERT_LE(ulps(out[k], expected), 4.0) << "atan2(" << y[k] << ", " << x[k] << ") = " << out[k] << ", not "
                                                << expected;
    }
    RecordProperty("worst_ulps", std::to_string(worst));
}

}  // namespace
}  // namespace glanz
