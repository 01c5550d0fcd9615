#pragma once
// A spectral render for tests: the film and the XYZ layer, with the caller's
// floating-point mode restored afterwards (the render sets FTZ/DAZ).
#include "render/spectral.h"
#include "test_util.h"

#include <xmmintrin.h>

namespace glanz::test {

inline SpectralFilm render_spectral_scene(const Scene& scene, RenderStats* stats = nullptr) {
    const unsigned int mxcsr = _mm_getcsr();
    const Accel accel(scene, accel_options(scene));
    RenderStats rs;
    SpectralFilm f = render_spectral_film(scene, accel, make_plan(scene), RenderOptions{}, rs);
    _mm_setcsr(mxcsr);
    if (stats) *stats = rs;
    return f;
}

}  // namespace glanz::test
