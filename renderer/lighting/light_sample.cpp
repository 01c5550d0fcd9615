#include "lighting/light_sample.h"

namespace glanz {

bool sample_light(const GoniometricLight& gl, const vec3& p, LightSample& out) {
    if (!direction_towards(gl.position, p, out.l, out.distance)) return false;
    const IesAngles a = ies_angles(gl.nadir, gl.c0, -out.l);
    const float cd = float(eval_ies(*gl.profile, a.gamma_deg, a.c_deg, gl.interpolation));
    if (!(cd > 0.f)) return false;
    out.factor = cd * eval_falloff(gl.falloff, out.distance);
    out.intensity = saturate_finite(gl.scale * out.factor);
    out.shadows = gl.shadows;
    return true;
}

}  // namespace glanz
