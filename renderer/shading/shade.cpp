#include "shading/shade.h"

#include "lighting/shade_lanes.h"
#include "shading/emitter.h"
#include "shading/flat.h"
#include "shading/gouraud.h"
#include "shading/phong.h"
#include "shading/surface.h"
#include "shading/vertex_lighting.h"

namespace glanz {

template <int N>
void prepare_packet(const ShadeFrame& f, const PacketHits& h, PacketGeometry<N>& out) {
    constexpr int W = packet_width;
    const RayHitPacket& rh = *h.rh;
    // The mesh hits first, all lanes at once.
    bool any_mesh = false;
    for (int i = 0; i < W; ++i) {
        const unsigned g = rh.hit.geomID[i];
        const Mesh* m = h.valid[i] && g != invalid_id ? f.mesh_of[g] : nullptr;
        out.hits[i] = {m, rh.hit.primID[i], m && (m->shading.algorithm != ShadingAlgorithm::phong || m->shading.normalize)};
        any_mesh |= m != nullptr;
    }
    // The mesh frames fill every lane's geometry, else it is cleared.
    if (any_mesh) make_mesh_lanes(out.hits, rh, out.lanes);
    else clear_lanes(out.lanes);
}

namespace {

// Whether lane i's material is textured; if so, `albedo` gets the texel
// at its hit.
template <int N>
bool texel_lane(const ShadeFrame& f, const Mesh& m, unsigned prim, const Material& material, const RayHitPacket& rh,
                int i, const ShadeLanesN<N>& lanes, Color& albedo) {
    const int mi = int(&material - f.scene->materials.data());
    if (!f.textures || !f.textures->textured(mi)) return false;
    albedo = f.textures->lookup(mi, m, prim, rh.hit.u[i], rh.hit.v[i], lanes.p[i], rh.ray.origin(i), rh.ray.direction(i));
    return true;
}

// The texel at lane i scales its rd (and its ra where that follows rd);
// `albedo` gets the texel.
template <int N>
void texture_lane(const ShadeFrame& f, const Mesh& m, unsigned prim, const Material& material, const RayHitPacket& rh,
                  int i, ShadeLanesN<N>& lanes, Color& albedo) {
    if (!texel_lane(f, m, prim, material, rh, i, lanes, albedo)) return;
    const int mi = int(&material - f.scene->materials.data());
    const float t[3] = {albedo.r, albedo.g, albedo.b};
    const bool ambient = f.textures->scales_ambient(mi);
    for (int k = 0; k < 3; ++k) {
        lanes.diffuse.c[k][i] *= t[k];
        if (ambient) lanes.ambient.c[k][i] *= t[k];
    }
}

}  // namespace

template <int N>
void shade(const ShadeFrame& f, const PacketHits& h, const MeshHit* hits, ShadeLanesN<N>& lanes,
           const LaneWavelengths<N>& wavelengths, ShadedSampleN<N>* res, Channels<N>* shares, LightingCounts& counts) {
    constexpr int W = packet_width;
    const Scene& scene = *f.scene;
    const RayHitPacket& rh = *h.rh;
    const bool specular = f.lighting.specular;
    // lanes[i] active: lit per pixel (Phong shading, spheres).
    if constexpr (N != 3) static_cast<LaneWavelengths<N>&>(lanes) = wavelengths;
    bool centroid[W] = {}, any_centroid = false;

    // Each lane to its algorithm; those that read the vertex cache or show
    // an emitter are done here, lane by lane.
    for (int i = 0; i < W; ++i) {
        res[i].color = Channels<N>(0.f);
        res[i].hit = false;
        if (f.aovs) clear_aovs(res[i]);
        if (!h.valid[i]) continue;
        if (rh.hit.geomID[i] == invalid_id) {
            res[i].color = light_channels(scene.image.background, background_source, 1.f, lanes, i);
            continue;
        }
        const vec3 d = rh.ray.direction(i);
        res[i].hit = true;
        if (f.aovs) res[i].depth = rh.ray.tfar[i] * glm::dot(d, f.camera.forward);
        const Material* material = nullptr;
        Color albedo(1.f);  // the texture's share of the albedo
        if (!hits[i].mesh) {
            const Sphere& s = scene.spheres[rh.hit.primID[i]];
            ShadePoint sp = shade_point_on_sphere(s, rh.ray.origin(i), d, rh.ray.tfar[i], scene.materials[s.material]);
            material = &scene.materials[side_material(s.material, s.back_material, s.two_sided, sp.back != 0)];
            sp.material = material;
            sp.pixel = h.pixel[i];
            sp.sample = h.sample[i];
            set_lane(lanes, i, sp, specular);
            if (f.aovs) res[i].object = float(s.object);
        } else {
            const Mesh& m = *hits[i].mesh;
            const int mi = int(&m - scene.meshes.data());
            material = &scene.materials[side_material(m.material, m.back_material, m.two_sided, lanes.back[i] != 0)];
            set_lane_material(lanes, i, *material, specular);
            lanes.pixel[i] = h.pixel[i];
            lanes.sample[i] = h.sample[i];
            if (f.aovs) res[i].object = float(m.object);
            const Shading& sh = m.shading;
            if (m.emitter >= 0) {
                shade_emitter(f, m, lanes.back[i] != 0, lanes, res[i], shares, i);
                material = nullptr;  // an emitter has no albedo
            } else if (sh.algorithm == ShadingAlgorithm::phong) {
                lanes.active[i] = 1;
                // Textures are RGB only (the loader refuses them in spectral mode).
                if constexpr (N == 3)
                    if (f.textures) texture_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
            } else if constexpr (N != 3) {
                // Flat at a vertex or Gouraud, at this sample's wavelengths.
                const uvec3 tri = m.triangles[hits[i].prim];
                if (sh.algorithm == ShadingAlgorithm::gouraud) {
                    const vec3 b = gouraud_weights(f, m, tri, rh.hit.u[i], rh.hit.v[i], h.pix[i]);
                    const unsigned v[3] = {tri.x, tri.y, tri.z};
                    const float w[3] = {b.x, b.y, b.z};
                    res[i].color = light_vertices(f, mi, v, w, 3, lanes.back[i] != 0, wavelengths, i, shares,
                                                  f.light_shares, counts);
                } else if (sh.flat_at == FlatAt::centroid) {
                    centroid[i] = any_centroid = true;
                } else {
                    const unsigned v = provoking_vertex(m, tri);
                    const float w = 1.f;
                    res[i].color = light_vertices(f, mi, &v, &w, 1, lanes.back[i] != 0, wavelengths, i, shares,
                                                  f.light_shares, counts);
                }
            } else if (sh.algorithm == ShadingAlgorithm::flat && sh.flat_at == FlatAt::centroid) {
                // Lit below, in a copy of the lanes, after the AOVs took the
                // hit's own geometry; a texel scales rd as under Phong, at
                // the hit's own point.
                centroid[i] = any_centroid = true;
                if (f.textures) texture_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
            } else {
                // The vertex colours from the cache; a texel modulates them
                // per pixel (GL_MODULATE).
                const bool textured = texel_lane(f, m, hits[i].prim, *material, rh, i, lanes, albedo);
                const Color* texel = textured ? &albedo : nullptr;
                if (sh.algorithm == ShadingAlgorithm::gouraud)
                    shade_gouraud(f, m, mi, hits[i].prim, rh.hit.u[i], rh.hit.v[i], h.pix[i], lanes.back[i] != 0,
                                  res[i], shares, i, texel);
                else
                    shade_flat_vertex(f, m, mi, hits[i].prim, lanes.back[i] != 0, res[i], shares, i, texel);
            }
        }
        if (f.aovs) {
            res[i].normal = lanes.n[i];
            res[i].position = lanes.p[i];
            res[i].albedo = material ? (f.textures ? material->diffuse * albedo : material->diffuse) : Color(0.f);
        }
    }

    bool any_lit = false;
    for (int i = 0; i < W; ++i) any_lit = any_lit || lanes.active[i];
    if (any_lit && f.per_pixel_lighting) shade_phong(f, lanes, f.shadows, res, shares, counts);
    if (any_centroid) shade_flat_centroid(f, lanes, hits, centroid, res, shares, counts);
}

#define GLANZ_INSTANTIATE(N)                                                                               \
    template void prepare_packet<N>(const ShadeFrame&, const PacketHits&, PacketGeometry<N>&);               \
    template void shade<N>(const ShadeFrame&, const PacketHits&, const MeshHit*, ShadeLanesN<N>&,            \
                           const LaneWavelengths<N>&, ShadedSampleN<N>*, Channels<N>*, LightingCounts&);
GLANZ_FOR_CHANNEL_COUNTS(GLANZ_INSTANTIATE)
#undef GLANZ_INSTANTIATE

}  // namespace glanz
