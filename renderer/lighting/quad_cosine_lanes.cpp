#include "lighting/quad_cosine_lanes.h"

#include "core/atan2_lanes.h"
#include "lighting/emitter_shapes.h"

#include <cmath>
#include <cstdint>

namespace glanz {
namespace {

constexpr int W = packet_width;

// Per lane: whether it takes the lane loops (a flag as wide as a double,
// which keeps the loop that sets it in vectors of doubles), and its quad's
// four edges as sin Θ, cos Θ and n·Γ (polygon_integral.cpp's Edge), with
// n·Γ 0 for an edge without an arc, which lambert_sum skips.
struct Edges {
    double fast[W];  // 1 or 0
    double sin_t[4][W], cos_t[4][W], weight[4][W];
};

// Every step below is polygon_integral.cpp's for a polygon that needs no
// clip, written out per coordinate in glm's order of operations (dot:
// (x + y) + z; cross as glm::cross), with FMA contraction off as
// everywhere in glanz: each value has exactly its bits there.
void edges(const QuadEmitter& q, const double (&px)[W], const double (&py)[W], const double (&pz)[W],
           const double (&nx)[W], const double (&ny)[W], const double (&nz)[W], Edges& out) {
    const glm::dvec3 c0 = q.corner, e1 = q.edge1, e2 = q.edge2;
    for (int i = 0; i < W; ++i) {
        // The vertices relative to the point, as for_each_polygon forms them.
        const double cx = c0.x - px[i], cy = c0.y - py[i], cz = c0.z - pz[i];
        const double x[4] = {cx, cx + e1.x, (cx + e1.x) + e2.x, cx + e2.x};
        const double y[4] = {cy, cy + e1.y, (cy + e1.y) + e2.y, cy + e2.y};
        const double z[4] = {cz, cz + e1.z, (cz + e1.z) + e2.z, cz + e2.z};

        // degenerate_from_origin: Newell's normal and the largest |v|².
        double gx = 0.0, gy = 0.0, gz = 0.0, size2 = 0.0, len2[4];
        double lowest = 0.0;  // the lowest vertex over the tangent plane: ≥ 0, and clip keeps the polygon
        #pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
            const int j = (k + 1) & 3;
            const double dx = x[j] - x[k], dy = y[j] - y[k], dz = z[j] - z[k];
            gx += y[k] * dz - dy * z[k];
            gy += z[k] * dx - dz * x[k];
            gz += x[k] * dy - dx * y[k];
            len2[k] = (x[k] * x[k] + y[k] * y[k]) + z[k] * z[k];
            size2 = size2 < len2[k] ? len2[k] : size2;
            const double h = (nx[i] * x[k] + ny[i] * y[k]) + nz[i] * z[k];
            lowest = k == 0 || h < lowest ? h : lowest;
        }
        const double glen = std::sqrt((gx * gx + gy * gy) + gz * gz);
        const double height = std::abs((gx / glen * x[0] + gy / glen * y[0]) + gz / glen * z[0]);
        const bool degenerate = glen == 0.0 || height <= 1e-12 * std::sqrt(size2);
        out.fast[i] = lowest >= 0.0 && !degenerate ? 1.0 : 0.0;

        // units(): each vertex divided by its length (zero stays zero).
        double ux[4], uy[4], uz[4];
        #pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
            const double len = std::sqrt(len2[k]);
            const bool unit = len > 0.0;
            ux[k] = unit ? x[k] / len : 0.0;
            uy[k] = unit ? y[k] / len : 0.0;
            uz[k] = unit ? z[k] / len : 0.0;
        }
        // make_edge from s = u_k to e = u_{k+1}: s × (e - s), its length
        // sin Θ, Γ = s × (e - s) / sin Θ, cos Θ = s·e.
        #pragma GCC unroll 4
        for (int k = 0; k < 4; ++k) {
            const int j = (k + 1) & 3;
            const double dx = ux[j] - ux[k], dy = uy[j] - uy[k], dz = uz[j] - uz[k];
            const double kx = uy[k] * dz - dy * uz[k];
            const double ky = uz[k] * dx - dz * ux[k];
            const double kz = ux[k] * dy - dx * uy[k];
            const double s = std::sqrt((kx * kx + ky * ky) + kz * kz);
            out.sin_t[k][i] = s;
            out.cos_t[k][i] = (ux[k] * ux[j] + uy[k] * uy[j]) + uz[k] * uz[j];
            out.weight[k][i] = s > 0.0 ? (nx[i] * (kx / s) + ny[i] * (ky / s)) + nz[i] * (kz / s) : 0.0;
        }
    }
}

}  // namespace

void exact_cosine_lanes(const QuadEmitter& q, bool two_sided, const glm::dvec3 (&p)[W], const glm::dvec3 (&n)[W],
                        const bool (&want)[W], double (&out)[W]) {
    // The lanes in arrays per coordinate; a lane not wanted computes on
    // zeros, and its result is dropped.
    double px[W], py[W], pz[W], nx[W], ny[W], nz[W];
    bool use[W];
    for (int i = 0; i < W; ++i) {
        use[i] = want[i] && (two_sided || faces(q, p[i]));
        const glm::dvec3 pi = use[i] ? p[i] : glm::dvec3(0.0), ni = use[i] ? n[i] : glm::dvec3(0.0);
        px[i] = pi.x, py[i] = pi.y, pz[i] = pi.z;
        nx[i] = ni.x, ny[i] = ni.y, nz[i] = ni.z;
    }
    Edges e;
    edges(q, px, py, pz, nx, ny, nz, e);
    double theta[4][W];
    atan2_lanes(&e.sin_t[0][0], &e.cos_t[0][0], &theta[0][0], 4 * W);
    for (int i = 0; i < W; ++i) {
        // lambert_sum: Σ Θ (n·Γ) over the edges in their order; an edge
        // without an arc adds a zero, which can change only the sign of a
        // zero sum, and the sum's sign goes. A lane not used sums zeros
        // (its n is 0, its n·Γ 0).
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) sum += theta[k][i] * e.weight[k][i];
        out[i] = 0.5 * std::abs(sum);
    }
    for (int i = 0; i < W; ++i)
        if (use[i] && e.fast[i] == 0.0) out[i] = exact_cosine(q, two_sided, p[i], n[i]);
}

}  // namespace glanz
