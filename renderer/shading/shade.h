#pragma once
// The shading algorithms' seam: where the lighting model is evaluated for a
// packet of camera-ray hits, and how its values reach the pixels.
//   Phong    per pixel, with the vertex normals interpolated (phong.h; also
//            exact spheres, which have no vertices)
//   Gouraud  at the vertices, with the colours interpolated (gouraud.h)
//   flat     once per triangle: at its provoking vertex or its centroid (flat.h)
//   emitter  the visible side of an area light shows its radiance (emitter.h)
// The per-vertex values come from the vertex cache (vertex_cache.h). The
// render loop (render/) makes the rays and the film; it calls shade() once
// per packet and knows nothing of the algorithms.
#include "core/packet.h"
#include "lighting/direct_lighting.h"
#include "lighting/spectral_colors.h"
#include "scene/camera.h"
#include "scene/scene.h"
#include "shading/packet_triangles.h"
#include "shading/surface.h"
#include "shading/texture.h"
#include "shading/vertex_cache.h"

#include <cstdint>
#include <span>

namespace glanz {

// What every algorithm reads, fixed for a frame.
struct ShadeFrame {
    const Scene* scene = nullptr;
    CameraFrame camera;
    LightingContext lighting;
    VertexCache* vertex_cache = nullptr;
    std::span<const Mesh* const> mesh_of;  // by Embree geometry id; null for the spheres
    // By Embree geometry id: whether a mesh may have a triangle that is wide
    // for the camera's rays (core/hit_point.h), so that its hits are tested.
    std::span<const std::uint8_t> may_be_wide;
    bool shadows = false;                 // the plan traces shadow rays at all
    bool per_pixel_lighting = false;      // some surface is Phong shaded or exact
    bool aovs = false;                    // any per-pixel AOV besides the lights layers
    std::size_t light_shares = 0;         // lights with a layer of their own (the `lights` AOV), else 0
    const DiffuseTextures* textures = nullptr;  // null: no material has a texture
};

// One packet of camera rays after intersection.
struct PacketHits {
    const RayHitPacket* rh = nullptr;
    const int* valid = nullptr;            // Embree's mask: -1 active, 0 not
    const vec2* pix = nullptr;             // the rays' image-plane points, in pixels
    const std::uint32_t* pixel = nullptr;  // pixel index and sample index: the seeds
    const std::uint32_t* sample = nullptr; // of everything stochastic
};

// What one camera sample gives, its colour in N channels (the AOVs in RGB).
// Only color and hit are always set; the AOV fields are written (and read)
// only when the frame has AOVs, so arrays of these need no zeroing.
template <int N>
struct ShadedSampleN {
    Channels<N> color;
    bool hit;
    float depth, object;
    vec3 normal, position;
    Color albedo;
};
using ShadedSample = ShadedSampleN<3>;

template <int N>
void clear_aovs(ShadedSampleN<N>& s) {
    s.depth = 0;
    s.object = -1;
    s.normal = s.position = vec3(0.f);
    s.albedo = Color(0.f);
}

// A packet's mesh hits and their geometry in the lanes (every lane written:
// the mesh frames, or zeros), computed once per packet: a spectral frame
// shades the same packet once per group of wavelengths.
template <int N>
struct PacketGeometry {
    MeshHit hits[packet_width];
    PacketTriangles triangles;  // where `few`: the hits' distinct triangles (find_triangles)
    bool few = false;
    ShadeLanesN<N> lanes;
    const PacketTriangles* few_triangles() const { return few ? &triangles : nullptr; }
};
template <int N>
void prepare_packet(const ShadeFrame& frame, const PacketHits& hits, PacketGeometry<N>& out);

// Shades the valid lanes of `hits` into out[i] (mesh_hits and few as
// prepare_packet left them), and light j's share into
// shares[j·packet_width + i] (for frame.light_shares lights; the caller
// zeroes them). `lanes` holds the packet's geometry (PacketGeometry::lanes,
// or a copy of it) and is used up: the lanes' materials and flags are
// written into it. Adds what the lighting model did to `counts`. In N
// channels: RGB (N = 3), or the wavelengths of a spectral frame, which
// `wavelengths` gives for every lane (empty for RGB). Instantiated for
// every GLANZ_FOR_CHANNEL_COUNTS.
template <int N>
void shade(const ShadeFrame& frame, const PacketHits& hits, const MeshHit* mesh_hits, const PacketTriangles* few,
           ShadeLanesN<N>& lanes, const LaneWavelengths<N>& wavelengths, ShadedSampleN<N>* out, Channels<N>* shares,
           LightingCounts& counts);

}  // namespace glanz
