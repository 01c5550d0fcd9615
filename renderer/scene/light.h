#pragma once
// The light types: a closed set, so a variant of plain value types.
#include "core/color.h"
#include "core/math.h"
#include "scene/area_light.h"
#include "scene/ies.h"

#include <cmath>
#include <memory>
#include <optional>

#include <variant>

namespace glanz {

// f(d): 1/d² (inverse-square), 1 (none) or 1/(kc + kl·d + kq·d²) as in OpenGL.
struct Falloff {
    enum class Kind { inverse_square, none, polynomial } kind = Kind::inverse_square;
    float kc = 1, kl = 0, kq = 0;
};

struct AmbientLight {
    Color intensity{0.f};  // Ia
};

// `ambient` on point, directional and spot lights is the light's own ambient
// colour (OpenGL's GL_AMBIENT of a light): ra·ambient, scaled by the falloff
// and the spot factor as the intensity is, but lit from every side.
// `range` > 0 (KHR_lights_punctual's): the falloff times the window
// clamp(1 − (d/range)⁴, 0, 1), which is 0 from d = range on; 0 is no range.
// `specular`, where set, is the colour of the highlight (GL_SPECULAR), the
// intensity then lighting only the diffuse term (GL_DIFFUSE); unset, the
// intensity lights both.
struct PointLight {
    vec3 position{0.f};
    Color intensity{1.f};
    Falloff falloff;
    bool shadows = true;
    Color ambient{0.f};
    std::optional<Color> specular;
    float range = 0;  // last: aggregate initialisers of the older fields stay valid
};

struct DirectionalLight {
    vec3 direction{0, -1, 0};  // unit, the direction the light travels
    Color intensity{1.f};
    bool shadows = true;
    Color ambient{0.f};
    std::optional<Color> specular;
};

// The lecture's spot law: 0 where cos α < cos Θ, I·cosⁿα inside the cone.
// With `smooth_cone` it is also multiplied by KHR_lights_punctual's cone
// between an inner angle and Θ (the outer one): see spot_cone in
// lighting/light_sample.h. `range` as for PointLight.
// 1 − cos Θ for a cone of Θ degrees, as 2·sin²(Θ/2) in double: cos Θ in
// float is 1 for every Θ below 0.024°.
inline float spot_versine(double degrees) {
    const double s = std::sin(degrees * (3.14159265358979323846 / 360));
    return degrees == 90 ? 1.f : float(2 * s * s);
}

struct SpotLight {
    vec3 position{0.f};
    vec3 direction{0, -1, 0};  // unit cone axis
    float cutoff_versine = 1;  // 1 − cos Θ (spot_versine), which keeps a cone of 1e-5° apart from a ray
    float exponent = 0;        // n
    bool smooth_cone = false;
    float cos_inner = 1.f;     // cos of the inner angle, with smooth_cone
    Color intensity{1.f};
    Falloff falloff;
    bool shadows = true;
    Color ambient{0.f};
    std::optional<Color> specular;
    float range = 0;  // last: aggregate initialisers of the older fields stay valid
};

// A goniometric light: its intensity per direction comes from a measured
// table (IES LM-63), interpolated. `nadir` is the table's γ = 0 axis and `c0`
// (orthogonalised against it) the direction of the C = 0 half-plane. The
// table's candela times `scale` is the intensity in glanz's units, so with
// scale 1 a lamp of 100 cd lights like a point light of intensity 100.
struct GoniometricLight {
    vec3 position{0.f};
    vec3 nadir{0, -1, 0};
    vec3 c0{1, 0, 0};
    std::shared_ptr<const IesProfile> profile;  // immutable, shared by copies
    Color scale{1.f};
    IesInterpolation interpolation = IesInterpolation::bilinear;
    Falloff falloff;
    bool shadows = true;
};

// AreaLight (scene/area_light.h): an emitter shape (quad, disk, triangle or mesh) of constant radiance.
using Light = std::variant<AmbientLight, PointLight, DirectionalLight, SpotLight, GoniometricLight, AreaLight>;

inline bool casts_shadows(const Light& light) {
    return std::visit([](const auto& l) {
        if constexpr (requires { l.shadows; }) return l.shadows;
        else return false;
    }, light);
}

}  // namespace glanz
