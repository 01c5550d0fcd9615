#pragma once
// atan2 of many pairs at once. Where the build has AVX2, through glibc's
// vector math library (libmvec), about 13 times faster here than the scalar
// atan2 (1.4 against 19 ns a value) and within 4 ulp of the true angle
// (glibc's stated bound; 2.8e-16 relative to the scalar's, measured). Its
// AVX2 form is the only one called, so that builds with AVX-512 have the
// same bits; elsewhere the scalar std::atan2.
#include <cmath>

#if defined(__AVX2__)
#include <immintrin.h>
extern "C" __m256d _ZGVdN4vv_atan2(__m256d y, __m256d x);
#endif

namespace glanz {

// out[k] = atan2(y[k], x[k]) for k < n, n a multiple of 4.
inline void atan2_lanes(const double* y, const double* x, double* out, int n) {
#if defined(__AVX2__)
    for (int k = 0; k < n; k += 4) _mm256_storeu_pd(out + k, _ZGVdN4vv_atan2(_mm256_loadu_pd(y + k), _mm256_loadu_pd(x + k)));
#else
    for (int k = 0; k < n; ++k) out[k] = std::atan2(y[k], x[k]);
#endif
}

}  // namespace glanz
