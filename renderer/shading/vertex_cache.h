#pragma once
// Per-vertex lighting for flat and Gouraud shading: the lighting model at a
// vertex (vertex position, vertex normal, view vector from that vertex),
// evaluated once per vertex and side per frame, and only for the vertices the
// image needs: the first packet of pixels that needs a vertex lights it, with
// the packet's other unlit vertices in one evaluation of the model; every
// other pixel reads the cache. Render threads fill the cache in parallel; the
// value depends on the vertex alone, not on its lane, packet or thread, so
// the image does not depend on which computed it.
#include "lighting/direct_lighting.h"
#include "scene/camera.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace glanz {

// What the frame asks of the cache (from the render's plan).
struct VertexCacheOptions {
    bool enabled = true;       // some mesh is flat or Gouraud shaded
    bool shadows = true;       // shadow rays may be traced at all
    bool light_shares = false; // keep each light's share (the `lights` AOV)
};

// The bytes a VertexCache of the frame allocates (enabled; light_shares as
// in VertexCacheOptions): per vertex and side of every mesh that needs
// vertex colours, its colour, its state byte and its lights' shares, twice
// on a side that keeps its secondary colour apart. For the plan's memory
// estimate.
std::size_t vertex_cache_bytes(const Scene& scene, bool light_shares);

// Vertex v of mesh `mesh` as a shade point: its position and normal
// (negated for the back side), viewed from the vertex; its shadow rays
// start at the mesh's shadow_starts where it has them.
ShadePoint vertex_point(const Scene& scene, const CameraFrame& camera, int mesh, unsigned v, bool back);

// Whether the vertices of m trace shadow rays in a frame that has them.
bool vertex_shadows(const Mesh& m, bool frame_shadows);

class VertexCache {
public:
    VertexCache(const Scene& scene, const LightingContext& ctx, const CameraFrame& camera, VertexCacheOptions options);

    // Vertex v of mesh `mesh` lit on its front (the vertex normal) or, for a
    // two-sided mesh seen from behind, its back (−normal, as OpenGL's
    // two-sided lighting). Thread-safe.
    const Color& color(int mesh, unsigned v, bool back) { return entry(mesh, v, back).color; }
    // Light j's share there (the `lights` AOV), after color() of that vertex.
    const Color& share(int mesh, unsigned v, bool back, std::size_t j) const;
    // A side whose material is textured and whose mesh sums the specular
    // colour apart keeps that secondary colour (the point-like lights'
    // highlights, clamped on its own) out of color(), which is then the
    // primary colour alone: OpenGL's texel multiplies the primary only
    // (GL_MODULATE, then the colour sum). The same split for light j's
    // share. 0 on every other side. After color() of that vertex.
    Color secondary(int mesh, unsigned v, bool back) const;
    Color secondary_share(int mesh, unsigned v, bool back, std::size_t j) const;

    // Vertices v[0 … count) of mesh `mesh` lit on the side color() would
    // take (repeats allowed). Those not lit yet are lit together, a packet's
    // width of vertices per evaluation of the model: each lane computes what
    // a lone vertex would, so the values do not depend on the batch.
    // Thread-safe; afterwards colors() holds them.
    void light_vertices(int mesh, const unsigned* v, int count, bool back);
    // The colours of that side, by vertex: entries are valid once lit.
    const Color* colors(int mesh, bool back) const {
        const MeshEntry& e = meshes_[mesh];
        return e.side[back && e.side[1].state ? 1 : 0].color.data();
    }

    std::uint64_t evaluations() const { return evaluations_; }
    std::uint64_t shadow_rays() const { return shadow_rays_; }
    std::uint64_t highlights() const { return highlights_; }

private:
    struct Side {
        std::vector<Color> color;
        std::vector<Color> shares;  // [v · lights + j]
        std::vector<Color> secondary, secondary_shares;  // as color and shares, where kept apart; else empty
        std::unique_ptr<std::atomic<std::uint8_t>[]> state;  // 0 unlit, 1 being lit, 2 lit
    };
    struct MeshEntry {
        Side side[2];
        bool shadows = false, clamp = true, separate_specular = false;
    };
    struct Ref {
        const Color& color;
    };
    Ref entry(int mesh, unsigned v, bool back);
    // Lights vertices v[0 … count) (count ≤ packet_width) of one side, in one packet.
    void light(int mesh, const unsigned* v, int count, int side);

    const Scene& scene_;
    const LightingContext& ctx_;
    const CameraFrame& camera_;
    std::size_t lights_ = 0;  // shares per vertex, 0 without the `lights` AOV
    // ctx_ without highlights, for the primary parts of split shares.
    std::optional<LightingContext> unspecular_;
    std::vector<MeshEntry> meshes_;
    std::atomic<std::uint64_t> evaluations_{0}, shadow_rays_{0}, highlights_{0};
};

}  // namespace glanz
