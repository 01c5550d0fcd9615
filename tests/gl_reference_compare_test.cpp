// glanz's flat, Gouraud and Phong images against a real rasterizer: the same
// mesh scene rendered by tests/gl_reference (OpenGL through Mesa's OSMesa:
// fixed-function flat and Gouraud, a GLSL Blinn-Phong fragment shader) in the
// same conventions, both in 32-bit float and compared without clamping. A
// backdrop shows the camera its back side, so GL's two-sided lighting is
// compared too. Pixels next to a silhouette are left out, since coverage along
// edges is decided differently by a ray tracer and a rasterizer.
#include "ci_skip.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <iostream>

namespace glanz::test {
namespace {

constexpr int width = 200, height = 150;

// The numbers of the scene, written once and used for both renderers.
constexpr dvec3 eye{0, 2.5, 6}, target{0, 0.8, 0}, up{0, 1, 0};
constexpr double fovy = 40;
constexpr const char* light_position = "[2.5, 3, 2]", *light_color = "[6, 6, 6]";
constexpr const char* attenuation = "[0.4, 0.3, 0.25]";
constexpr const char* ambient = "[0.05, 0.05, 0.05]";
constexpr const char* ma = "[0.7, 0.5, 0.3]", *md = "[0.8, 0.5, 0.3]", *ms = "[0.5, 0.5, 0.5]";
constexpr double shininess = 32;
constexpr const char* background = "[0.1, 0.1, 0.15]";

std::string json3(const dvec3& v) {
    std::ostringstream s;
    s.precision(17);
    s << '[' << v.x << ", " << v.y << ", " << v.z << ']';
    return s.str();
}

// A ground square y = 0 over [−3, 3]², 4 × 4 quads, normal +y, wound
// counter-clockwise seen from above.
std::string ground_obj() {
    std::ostringstream s;
    for (int j = 0; j <= 4; ++j)
        for (int i = 0; i <= 4; ++i) s << "v " << -3 + 1.5 * i << " 0 " << 3 - 1.5 * j << "\n";
    s << "vn 0 1 0\n";
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int a = 1 + j * 5 + i, b = a + 1, c = a + 6, d = a + 5;
            s << "f " << a << "//1 " << b << "//1 " << c << "//1\nf " << a << "//1 " << c << "//1 " << d << "//1\n";
        }
    return s.str();
}

// Behind the sphere, a piece of a larger sphere about the same centre
// (radius 2.8, azimuth ±60° about −z, elevation −15° to 35°), 8 × 4 quads
// with smooth normals. Normals and winding face outward, away from the
// camera: what the camera sees is its back side, lit (two-sided) with the
// negated normal, and the light is on that side.
constexpr dvec3 backdrop_centre{0, 1, 0};
constexpr double backdrop_radius = 2.8;
// `scaled`: each normal multiplied by a length between 0.6 and 1.4 that
// varies over the vertices, for GL_NORMALIZE off.
std::string backdrop_obj(bool scaled = false) {
    constexpr int nu = 8, nv = 4;
    std::ostringstream s;
    s.precision(17);
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const double az = (-60 + 120.0 * i / nu) * M_PI / 180, el = (-15 + 50.0 * j / nv) * M_PI / 180;
            const dvec3 n{std::cos(el) * std::sin(az), std::sin(el), -std::cos(el) * std::cos(az)};
            const dvec3 p = backdrop_centre + backdrop_radius * n;
            const dvec3 vn = scaled ? (0.6 + 0.8 * std::fmod(0.37 * (i + 3 * j), 1.0)) * n : n;
            s << "v " << p.x << ' ' << p.y << ' ' << p.z << "\nvn " << vn.x << ' ' << vn.y << ' ' << vn.z << '\n';
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            // a → b is +azimuth, a → d +elevation; (d − a) × (c − a) points outward.
            const int a = 1 + j * (nu + 1) + i, b = a + 1, c = a + nu + 2, d = a + nu + 1;
            s << "f " << a << "//" << a << ' ' << d << "//" << d << ' ' << c << "//" << c << '\n';
            s << "f " << a << "//" << a << ' ' << c << "//" << c << ' ' << b << "//" << b << '\n';
        }
    return s.str();
}

// One OpenGL state as both renderers spell it: text added to glanz's camera,
// material and point light, and to gl_reference's camera, light, material
// and top level. Empty: the states of FlatGouraudPhongMatchOpenGL.
struct GlState {
    std::string name;
    std::string camera, material, light;             // glanz
    std::string gl_camera, gl_light, gl_material, gl_top;  // gl_reference
    double shininess = glanz::test::shininess;
    std::string falloff = attenuation;  // GL's kc, kl, kq
    std::vector<std::string> modes = {"gouraud", "phong"};
    std::string shading;    // glanz: options of the shading object
    std::string materials;  // glanz: more materials
    std::string objects;    // glanz: keys of every object
    std::string backdrop = R"(, "two_sided": true)";  // glanz: keys of the backdrop
    std::string backdrop_file = "backdrop.obj";
    std::string gl_flags = R"("two_sided": true, "clamp_vertex_colors": true)";  // gl_reference
};

std::string glanz_scene(const std::string& shading, const GlState& st = {}) {
    return std::string(R"({"camera": {"eye": )") + json3(eye) + R"(, "target": )" + json3(target) + R"(, "up": )" +
           json3(up) + R"(, "fovy": )" + std::to_string(fovy) + st.camera + R"(},
        "image": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
           R"(, "background": )" + background + R"(},
        "output": {"aovs": ["object"]}, "shading": {"algorithm": ")" + shading + "\"" + st.shading + R"(},
        "materials": {"m": {"ambient": )" + ma + R"(, "diffuse": )" + md + R"(, "specular": )" + ms +
           R"(, "shininess": )" + std::to_string(st.shininess) + R"(, "highlight": "blinn")" + st.material + R"(})" +
           st.materials + R"(},
        "objects": [{"shape": "sphere", "center": [0, 1, 0], "radius": 1, "segments": [24, 12], "material": "m")" +
           st.objects + R"(},
                    {"shape": "mesh", "file": "ground.obj", "material": "m")" + st.objects + R"(},
                    {"shape": "mesh", "file": ")" + st.backdrop_file + R"(", "material": "m")" + st.objects +
           st.backdrop + R"(}],
        "lights": [{"type": "ambient", "intensity": )" + ambient + R"(},
                   {"type": "point", "position": )" + light_position + R"(, "intensity": )" + light_color +
           R"(, "falloff": )" + st.falloff + R"(, "shadows": false)" + st.light + R"(}]})";
}
constexpr float backdrop_object = 2;  // its index in "objects"

// gl_reference's input: glanz's own meshes (after loading, so the vertex
// order, normals and triangle order are the ones glanz renders), one mesh.
// With texture coordinates where every mesh has them (glanz keeps them only
// where a texture is applied).
std::string gl_input(const Scene& s, const std::string& mode, const GlState& st = {}) {
    std::ostringstream pos, nor, idx, uvs;
    pos.precision(9);  // round-trips a float
    nor.precision(9);
    uvs.precision(9);
    bool textured = true;
    for (const Mesh& m : s.meshes) textured &= m.uvs.size() == m.positions.size();
    unsigned base = 0;
    auto sep = [](std::ostringstream& o) {
        if (o.tellp() > 0) o << ", ";
    };
    for (const Mesh& m : s.meshes) {
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            sep(pos);
            sep(nor);
            // In world coordinates, as the camera and the light below.
            const vec3 p = to_world(s, m.positions[i]);
            pos << '[' << p.x << ", " << p.y << ", " << p.z << ']';
            nor << '[' << m.normals[i].x << ", " << m.normals[i].y << ", " << m.normals[i].z << ']';
            if (textured) {
                sep(uvs);
                uvs << '[' << m.uvs[i].x << ", " << m.uvs[i].y << ']';
            }
        }
        for (const uvec3& t : m.triangles) {
            sep(idx);
            idx << '[' << base + t.x << ", " << base + t.y << ", " << base + t.z << ']';
        }
        base += unsigned(m.positions.size());
    }
    return std::string(R"({"width": )") + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
           R"(, "camera": {"eye": )" + json3(eye) + R"(, "target": )" + json3(target) + R"(, "up": )" + json3(up) + R"(, "fovy": )" +
           std::to_string(fovy) + R"(, "near": 0.1, "far": 100)" + st.gl_camera + R"(},
        "light": {"position": )" + light_position + R"(, "color": )" + light_color + R"(, "attenuation": )" +
           st.falloff + st.gl_light + R"(},
        "ambient": )" + ambient + R"(, "material": {"ambient": )" + ma + R"(, "diffuse": )" + md +
           R"(, "specular": )" + ms + R"(, "shininess": )" + std::to_string(st.shininess) + st.gl_material + R"(},)" +
           st.gl_top + R"(
        "mode": ")" + mode + R"(", "provoking": "last", )" + st.gl_flags + R"(,
        "background": )" + background + R"(,
        "mesh": {"positions": [)" + pos.str() + R"(], "normals": [)" + nor.str() + "]" +
           (textured ? R"(, "uvs": [)" + uvs.str() + "]" : std::string()) + R"(, "indices": [)" + idx.str() + "]}}";
}

// The image as stored: gl_reference writes OSMesa's 32-bit float buffer, and
// a file in any other format would hide the differences this test measures.
std::vector<float> read_rgb(const fs::path& file, int w, int h) {
    auto in = OIIO::ImageInput::open(file.string());
    EXPECT_TRUE(in) << "cannot open " << file;
    if (!in) return {};
    EXPECT_EQ(in->spec().width, w);
    EXPECT_EQ(in->spec().height, h);
    EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
    std::vector<float> px(std::size_t(w) * h * 3);
    EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, px.data()));
    return px;
}

// The window position (x right, y down, pixel centres at k + 0.5) of a world
// point, by gluLookAt and gluPerspective written out in double: the camera
// model both renderers are meant to share.
dvec3 to_window(const dvec3& p) {
    const dvec3 f = glm::normalize(target - eye), r = glm::normalize(glm::cross(f, up)), u = glm::cross(r, f);
    const dvec3 q = p - eye;
    const double depth = glm::dot(q, f), scale = 1 / std::tan(fovy * M_PI / 360);
    return {(1 + scale * double(height) / width * glm::dot(q, r) / depth) * width / 2,
            (1 - scale * glm::dot(q, u) / depth) * height / 2, depth};
}

// Pixels whose centre lies within `tol` pixels of some triangle's edge, in
// front of the camera or hidden. There, flat shading's colour jumps, and a ray
// tracer and a rasterizer may pick different sides of the edge.
std::vector<char> near_edges(const Scene& s, double tol) {
    std::vector<char> near(std::size_t(width) * height, 0);
    for (const Mesh& m : s.meshes)
        for (const uvec3& t : m.triangles)
            for (int e = 0; e < 3; ++e) {
                const dvec3 a = to_window(dvec3(to_world(s, m.positions[t[e]]))),
                            b = to_window(dvec3(to_world(s, m.positions[t[(e + 1) % 3]])));
                const glm::dvec2 ab(b.x - a.x, b.y - a.y);
                const int x0 = std::max(0, int(std::floor(std::min(a.x, b.x) - tol - 0.5)));
                const int x1 = std::min(width - 1, int(std::ceil(std::max(a.x, b.x) + tol)));
                const int y0 = std::max(0, int(std::floor(std::min(a.y, b.y) - tol - 0.5)));
                const int y1 = std::min(height - 1, int(std::ceil(std::max(a.y, b.y) + tol)));
                for (int y = y0; y <= y1; ++y)
                    for (int x = x0; x <= x1; ++x) {
                        const glm::dvec2 ap(x + 0.5 - a.x, y + 0.5 - a.y);
                        const double along = std::clamp(glm::dot(ap, ab) / glm::dot(ab, ab), 0.0, 1.0);
                        if (glm::length(ap - along * ab) <= tol) near[std::size_t(y) * width + x] = 1;
                    }
            }
    return near;
}

struct Agreement {
    int compared = 0, back = 0;  // interior pixels; of them, on the backdrop's back side
    int excused = 0;             // of them, next to an edge (flat only)
    int within = 0;              // of them, within 1.5/255 of OpenGL
    double max_diff = 0;         // over the compared pixels that are not excused
    double max_diff_excused = 0;
    double max_diff_back = 0;    // over the back-side pixels that are not excused
    int worst_x = -1, worst_y = -1;  // the pixel of max_diff
};

// The largest difference per channel between glanz's and GL's float values,
// unclamped, over interior pixels; pixels marked in `excuse` are counted apart.
// `back`: the object whose back side the camera sees.
Agreement compare(const Film& g, const std::vector<float>& ref, const Color& bg, const std::vector<char>& excuse,
                  float back = backdrop_object) {
    const int w = g.width, h = g.height;
    auto ref_is_bg = [&](int x, int y) {
        const float* p = &ref[3 * g.index(x, y)];
        return p[0] == bg.r && p[1] == bg.g && p[2] == bg.b;
    };
    Agreement a;
    for (int y = 1; y + 1 < h; ++y)
        for (int x = 1; x + 1 < w; ++x) {
            const float id = g.object[g.index(x, y)];
            bool interior = id >= 0;
            for (int dy = -1; dy <= 1 && interior; ++dy)
                for (int dx = -1; dx <= 1 && interior; ++dx)
                    interior = g.object[g.index(x + dx, y + dy)] == id && !ref_is_bg(x + dx, y + dy);
            if (!interior) continue;
            const Color& c = g.color[g.index(x, y)];
            const float* r = &ref[3 * g.index(x, y)];
            double d = 0;
            for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(double((&c.r)[k]) - double(r[k])));
            ++a.compared;
            a.back += id == back;
            a.within += d <= 1.5 / 255;
            if (excuse[g.index(x, y)]) {
                ++a.excused;
                a.max_diff_excused = std::max(a.max_diff_excused, d);
                continue;
            }
            if (id == back) a.max_diff_back = std::max(a.max_diff_back, d);
            if (d > a.max_diff) {
                a.max_diff = d;
                a.worst_x = x;
                a.worst_y = y;
            }
        }
    return a;
}

TEST(GlReference, FlatGouraudPhongMatchOpenGL) {
    if (std::string(GL_REFERENCE_EXE).empty())
        SKIP_WITHOUT("OSMesa (libosmesa6-dev)", "gl_reference was not built");
    TempDir dir;
    write_text(dir / "ground.obj", ground_obj());
    write_text(dir / "backdrop.obj", backdrop_obj());
    for (const std::string mode : {"flat", "gouraud", "phong"}) {
        const Scene s = scene_from_json(glanz_scene(mode), {}, dir.path());
        ASSERT_EQ(s.meshes.size(), 3u);
        // Every backdrop triangle turns its back to the camera (winding, as GL decides).
        for (const uvec3& t : s.meshes[2].triangles) {
            const dvec3 p0(to_world(s, s.meshes[2].positions[t.x])), p1(to_world(s, s.meshes[2].positions[t.y])),
                p2(to_world(s, s.meshes[2].positions[t.z]));
            ASSERT_LT(glm::dot(glm::cross(p1 - p0, p2 - p0), eye - p0), 0);
        }
        write_text(dir / "gl.json", gl_input(s, mode));
        const fs::path out = dir / ("gl_" + mode + ".exr");
        const std::string cmd = std::string("'") + GL_REFERENCE_EXE + "' " + quoted(dir / "gl.json") + " " + quoted(out) +
                                " 2>" + quoted(dir / "gl.log");
        ASSERT_EQ(std::system(cmd.c_str()), 0) << read_bytes(dir / "gl.log");
        const std::vector<float> ref = read_rgb(out, width, height);
        ASSERT_FALSE(ref.empty());
        const Film g = render_scene(s);
        // Flat shading only: a pixel centre within 1e-3 px of an edge may take
        // either side's colour. The two pixels where the renderers pick
        // different sides lie 1.5e-4 and 7.0e-4 px from an edge; without the
        // allowance they differ by 0.37 and 0.25.
        const std::vector<char> excuse =
            mode == "flat" ? near_edges(s, 1e-3) : std::vector<char>(std::size_t(width) * height, 0);
        const Agreement a = compare(g, ref, s.image.background, excuse);
        std::cout << "[ gl_reference ] " << mode << ": " << a.compared << " interior pixels, max |diff| " << a.max_diff << " at pixel ("
                  << a.worst_x << ", " << a.worst_y << "); " << a.back << " on a back side, max |diff| there "
                  << a.max_diff_back << "; " << a.excused << " pixels next to an edge, max |diff| there " << a.max_diff_excused << "\n";
        EXPECT_GT(a.compared, width * height / 3) << mode;
        EXPECT_GT(a.back, 2000) << mode;
        // Float against float, nothing clamped after lighting; values reach
        // 2.04 in the highlight. Measured (Mesa 22.3.6, llvmpipe): flat 1.1e-6,
        // Gouraud 4.5e-6, Phong 6.0e-6 (at the highlight: 25 ulps of 2.04, as
        // the exponent 32 multiplies the rounding of n·h). Flat is one
        // vertex's lit colour, without interpolation, hence its smaller bound.
        // Both are about twice the measured maximum.
        const double bound = mode == "flat" ? 2e-6 : 1e-5;
        EXPECT_LE(a.max_diff, bound) << mode << " at pixel (" << a.worst_x << ", " << a.worst_y << ")";
    }
}

// The fixed-function states glanz expresses beyond the ones above, each as
// its scene key and its GL state, in Gouraud (the vertex lighting) and Phong
// (the per-pixel lanes). Measured largest differences (Mesa 22.3.6,
// llvmpipe) are in the table; the bound is 1e-4 for every state (about ten
// times the worst of them) and at least 99.9 % of the pixels within 1.5/255.
TEST(GlReference, FixedFunctionStatesMatchOpenGL) {
    if (std::string(GL_REFERENCE_EXE).empty())
        SKIP_WITHOUT("OSMesa (libosmesa6-dev)", "gl_reference was not built");
    const char* ortho = R"(, "type": "orthographic", "height": 5)";
    // GCC 12 warns of every field a designated initializer leaves to its
    // default member initializer, which is what these rows mean to do.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
    const std::vector<GlState> states = {
        // GL_LIGHT_MODEL_LOCAL_VIEWER GL_FALSE with a perspective camera.
        // Measured: Gouraud 4.6e-6, Phong 5.5e-6.
        {"infinite viewer", R"(, "viewer": "infinite")", "", "", "", "", "", R"("local_viewer": false, )"},
        // An orthographic camera, GL's glOrtho, with the infinite viewer (glanz's default
        // there). Measured: Gouraud 2.4e-6, Phong 4.5e-6.
        {"orthographic", ortho, "", "", ortho, "", "", R"("local_viewer": false, )"},
        // GL_LIGHT_MODEL_LOCAL_VIEWER GL_TRUE with an orthographic camera.
        // Measured: Gouraud 2.4e-6, Phong 5.6e-6.
        {"orthographic, local viewer", std::string(ortho) + R"(, "viewer": "local")", "", "", ortho, "", "", ""},
        // GL_AMBIENT of the light: ra·Ia_light·att, on both sides of the terminator.
        // Measured: Gouraud 4.9e-6, Phong 5.0e-6.
        {"light ambient", "", "", R"(, "ambient": [0.3, 0.2, 0.1])", "", R"(, "ambient": [0.3, 0.2, 0.1])", "", ""},
        // GL_SPECULAR of the light ≠ GL_DIFFUSE (6): a coloured highlight.
        // Measured: Gouraud 4.5e-6, Phong 6.0e-6.
        {.name = "light specular colour", .light = R"(, "specular": [1.5, 3, 4.5])",
         .gl_light = R"(, "specular": [1.5, 3, 4.5])"},
        // GL_EMISSION: added to the lit colour, clamped with it at the
        // vertices (the highlight pushes sums past 1 there).
        // Measured: Gouraud 4.5e-6, Phong 6.0e-6.
        {.name = "material emission", .material = R"(, "emission": [0.3, 0.1, 0.5])",
         .gl_material = R"(, "emission": [0.3, 0.1, 0.5])"},
        // A GL_BACK material with GL_LIGHT_MODEL_TWO_SIDE: the backdrop's back
        // side (the side the camera sees) has its own colours and shininess.
        // Measured: Gouraud 4.5e-6, Phong 6.0e-6.
        {.name = "back material, two-sided",
         .gl_top = R"("back_material": {"ambient": [0.1, 0.3, 0.6], "diffuse": [0.2, 0.6, 0.9], "specular": [0.9, 0.7, 0.2], "emission": [0.05, 0, 0.1], "shininess": 8}, )",
         .materials = R"(, "b": {"ambient": [0.1, 0.3, 0.6], "diffuse": [0.2, 0.6, 0.9], "specular": [0.9, 0.7, 0.2], "emission": [0.05, 0, 0.1], "shininess": 8, "highlight": "blinn"})",
         .backdrop = R"(, "two_sided": true, "back_material": "b")"},
        // One-sided (TWO_SIDE off): GL lights the back with the front material
        // and the normal as given; the back material is unused.
        // Measured: Gouraud 4.5e-6, Phong 6.0e-6.
        {.name = "back material, one-sided",
         .gl_top = R"("back_material": {"ambient": [0.1, 0.3, 0.6], "diffuse": [0.2, 0.6, 0.9], "specular": [0.9, 0.7, 0.2], "shininess": 8}, )",
         .materials = R"(, "b": {"ambient": [0.1, 0.3, 0.6], "diffuse": [0.2, 0.6, 0.9], "specular": [0.9, 0.7, 0.2], "shininess": 8, "highlight": "blinn"})",
         .objects = R"(, "two_sided": false)", .backdrop = R"(, "back_material": "b")",
         .gl_flags = R"("two_sided": false, "clamp_vertex_colors": true)"},
        // GL_SEPARATE_SPECULAR_COLOR: the specular sum clamped apart and added
        // after; at the highlight the two sums reach past 1 together.
        // Measured: Gouraud 4.5e-6.
        {.name = "separate specular colour", .gl_top = R"("separate_specular": true, )", .modes = {"gouraud"},
         .shading = R"(, "separate_specular": true)"},
        // Flat shading without the vertex colour clamp (glClampColor
        // GL_CLAMP_VERTEX_COLOR false): the provoking vertex's sum as it is.
        // Measured: 1.1e-6 (the pixels within 1e-3 px of an edge left out).
        {.name = "flat, unclamped", .modes = {"flat"}, .shading = R"(, "clamp_vertex_colors": false)",
         .gl_flags = R"("two_sided": true, "clamp_vertex_colors": false)"},
        // GL_NORMALIZE off, the backdrop's normals 0.6 to 1.4 long: n·l and
        // n·h scale with |n| (and n·h passes 1). Phong renormalises per pixel
        // in both. Measured: Gouraud 4.5e-6, Phong 6.0e-6.
        {.name = "GL_NORMALIZE off", .gl_top = R"("normalize": false, )", .objects = R"(, "normalize": false)",
         .backdrop_file = "backdrop_raw.obj"},
        // Shininess 0: the highlight is rs·Is wherever n·l > 0, also where
        // n·h ≤ 0, as OpenGL's equation says. The light is unattenuated:
        // Mesa's fixed function computes (n·l)^(n·l) for an attenuated one
        // (docs/conventions.md), glanz and the specification 1.
        {.name = "shininess 0", .shininess = 0, .falloff = "[1, 0, 0]"},
    };
#pragma GCC diagnostic pop
    TempDir dir;
    write_text(dir / "ground.obj", ground_obj());
    write_text(dir / "backdrop.obj", backdrop_obj());
    write_text(dir / "backdrop_raw.obj", backdrop_obj(true));
    for (const GlState& st : states)
        for (const std::string& mode : st.modes) {
            const Scene s = scene_from_json(glanz_scene(mode, st), {}, dir.path());
            if (st.backdrop_file == "backdrop_raw.obj") {
                // The file's lengths reach both renderers (nothing on the way normalised them).
                float lo = 2, hi = 0;
                for (const vec3& n : s.meshes[2].normals) {
                    lo = std::min(lo, glm::length(n));
                    hi = std::max(hi, glm::length(n));
                }
                EXPECT_LT(lo, 0.7f);
                EXPECT_GT(hi, 1.3f);
            }
            write_text(dir / "gl.json", gl_input(s, mode, st));
            const fs::path out = dir / "gl.exr";
            const std::string cmd = std::string("'") + GL_REFERENCE_EXE + "' " + quoted(dir / "gl.json") + " " +
                                    quoted(out) + " 2>" + quoted(dir / "gl.log");
            ASSERT_EQ(std::system(cmd.c_str()), 0) << st.name << ": " << read_bytes(dir / "gl.log");
            const std::vector<float> ref = read_rgb(out, width, height);
            ASSERT_FALSE(ref.empty());
            const Film g = render_scene(s);
            // As in FlatGouraudPhongMatchOpenGL: flat colours jump at edges.
            const std::vector<char> excuse =
                mode == "flat" ? near_edges(s, 1e-3) : std::vector<char>(std::size_t(width) * height, 0);
            const Agreement a = compare(g, ref, s.image.background, excuse);
            std::cout << "[ gl_reference ] " << st.name << ", " << mode << ": " << a.compared
                      << " interior pixels, max |diff| " << a.max_diff << " at pixel (" << a.worst_x << ", "
                      << a.worst_y << "), " << a.within << " within 1.5/255\n";
            EXPECT_GT(a.compared, width * height / 4) << st.name << ", " << mode;
            EXPECT_GE(a.within, 0.999 * a.compared) << st.name << ", " << mode;
            EXPECT_LE(a.max_diff, 1e-4) << st.name << ", " << mode << " at pixel (" << a.worst_x << ", " << a.worst_y << ")";
        }
}

}  // namespace
}  // namespace glanz::test

namespace glanz::test {
namespace {

// "conventions": "opengl" against a GL program that sets only the light's
// position and colour and the material's GL_SPECULAR and GL_SHININESS, and
// leaves every other state at OpenGL's default (gl_reference's
// gl_defaults: it calls nothing else). The scene writes what that program
// sets and nothing more: the preset must supply the rest (one-sided
// lighting, the infinite viewer, attenuation (1, 0, 0), the Blinn
// highlight, GL_LIGHT_MODEL_AMBIENT 0.2, the material's ambient 0.2 and
// diffuse 0.8, no shadows). Measured (Mesa 22.3.6, llvmpipe): 2.4e-6; the
// bound is the 1e-4 of the other states.
TEST(GlReference, OpenGlPresetMatchesOpenGlDefaults) {
    if (std::string(GL_REFERENCE_EXE).empty())
        SKIP_WITHOUT("OSMesa (libosmesa6-dev)", "gl_reference was not built");
    TempDir dir;
    write_text(dir / "ground.obj", ground_obj());
    write_text(dir / "backdrop.obj", backdrop_obj());
    const std::string scene = std::string(R"({"conventions": "opengl", "camera": {"eye": )") + json3(eye) +
                              R"(, "target": )" + json3(target) + R"(, "up": )" + json3(up) + R"(, "fovy": )" +
                              std::to_string(fovy) + R"(},
        "image": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
                              R"(, "background": )" + background + R"(},
        "output": {"aovs": ["object"]}, "shading": "gouraud",
        "materials": {"m": {"specular": [0.5, 0.4, 0.3], "shininess": 16}},
        "objects": [{"shape": "sphere", "center": [0, 1, 0], "radius": 1, "segments": [24, 12], "material": "m"},
                    {"shape": "mesh", "file": "ground.obj", "material": "m"},
                    {"shape": "mesh", "file": "backdrop.obj", "material": "m"}],
        "lights": [{"type": "point", "position": )" + light_position + R"(, "intensity": [0.9, 0.8, 0.7]}]})";
    const Scene s = scene_from_json(scene, {}, dir.path());
    // gl_input's GL part without the states the program leaves alone.
    Json gl = Json::parse(gl_input(s, "gouraud"));
    for (const char* key : {"ambient", "two_sided", "clamp_vertex_colors"}) gl.erase(key);
    gl["light"] = {{"position", Json::parse(light_position)}, {"color", {0.9, 0.8, 0.7}}};
    gl["material"] = {{"specular", {0.5, 0.4, 0.3}}, {"shininess", 16}};
    gl["gl_defaults"] = true;
    write_text(dir / "gl.json", gl.dump());
    const fs::path out = dir / "gl.exr";
    const std::string cmd = std::string("'") + GL_REFERENCE_EXE + "' " + quoted(dir / "gl.json") + " " + quoted(out) +
                            " 2>" + quoted(dir / "gl.log");
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_bytes(dir / "gl.log");
    const std::vector<float> ref = read_rgb(out, width, height);
    ASSERT_FALSE(ref.empty());
    const Film g = render_scene(s);
    const Agreement a = compare(g, ref, s.image.background, std::vector<char>(std::size_t(width) * height, 0));
    std::cout << "[ gl_reference ] opengl preset, gouraud: " << a.compared << " interior pixels, max |diff| "
              << a.max_diff << " at pixel (" << a.worst_x << ", " << a.worst_y << "), " << a.within << " within 1.5/255\n";
    EXPECT_GT(a.compared, width * height / 4);
    EXPECT_GE(a.within, 0.999 * a.compared);
    EXPECT_LE(a.max_diff, 1e-4) << "at pixel (" << a.worst_x << ", " << a.worst_y << ")";
}

}  // namespace
}  // namespace glanz::test

namespace glanz::test {
namespace {

// The depth buffer as gl_reference reads it back (glReadPixels
// GL_DEPTH_COMPONENT as GL_FLOAT): one float channel, row 0 at the top.
std::vector<float> read_depth(const fs::path& file, int w, int h) {
    auto in = OIIO::ImageInput::open(file.string());
    EXPECT_TRUE(in) << "cannot open " << file;
    if (!in) return {};
    EXPECT_EQ(in->spec().width, w);
    EXPECT_EQ(in->spec().height, h);
    EXPECT_EQ(in->spec().nchannels, 1);
    std::vector<float> px(std::size_t(w) * h);
    EXPECT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, px.data()));
    return px;
}

// glanz's window_depth AOV against OpenGL's depth buffer for the same
// near and far, on the sphere, the ground square (tilted to the view) and
// the backdrop, for glFrustum and glOrtho, at the pixel centres whose 3 × 3
// neighbourhood shows one object in both renderers (away from silhouettes).
//
// The tolerance. OSMesa's depth buffer has 24 bits: the stored value is
// round(z·(2^24 − 1)), off by at most 2^-25 = 3.0e-8. Before that, GL
// transforms the vertices with float matrices, divides by w and
// interpolates z_ndc across the triangle in float (z/w is affine in window
// space, so the interpolation is exact but for rounding): about four
// roundings of values near 1, 4 × 6e-8. glanz forms a + b/d (or a + b·d)
// with float coefficients from its float ray hit d: d's relative error
// ~1e-7 times |b/d| ≤ 0.12 (perspective) or |b·d| ≤ 0.45 (orthographic),
// plus the sum's rounding, 6e-8. The budget: 3e-8 + 2.4e-7 + 4.5e-8 + 6e-8
// ≈ 3.8e-7. Measured (Mesa 22.3.6, llvmpipe, depth 24 bits):
// perspective 1.8e-7, orthographic 1.5e-7 (3 and 2.5 steps of 2^-24); the
// bound 5e-7 is the budget rounded up, about three times either. A far plane off by 1 %
// moves the depth by 2.5e-4 (perspective) and 4.5e-3 (orthographic), linear
// depth in the perspective camera by up to 0.72.
TEST(GlReference, WindowDepthMatchesTheDepthBuffer) {
    if (std::string(GL_REFERENCE_EXE).empty())
        SKIP_WITHOUT("OSMesa (libosmesa6-dev)", "gl_reference was not built");
    TempDir dir;
    write_text(dir / "ground.obj", ground_obj());
    write_text(dir / "backdrop.obj", backdrop_obj());
    struct Case {
        const char* name;
        std::string camera;  // the keys both renderers read
    };
    const Case cases[] = {{"perspective", R"(, "near": 0.5, "far": 20)"},
                          {"orthographic", R"(, "type": "orthographic", "height": 5, "near": 0.5, "far": 20)"}};
    for (const Case& c : cases) {
        GlState st;
        st.camera = c.camera;
        Json j = Json::parse(glanz_scene("phong", st));
        j["output"]["aovs"] = Json::array({"object", "window_depth"});
        const Scene s = scene_from_json(j.dump(), {}, dir.path());
        Json gl = Json::parse(gl_input(s, "phong"));
        const Json camera = Json::parse(std::string("{") + c.camera.substr(1) + "}");
        for (auto& [k, v] : camera.items()) gl["camera"][k] = v;
        write_text(dir / "gl.json", gl.dump());
        const std::string cmd = std::string("'") + GL_REFERENCE_EXE + "' " + quoted(dir / "gl.json") + " " +
                                quoted(dir / "gl.exr") + " " + quoted(dir / "depth.exr") + " 2>" + quoted(dir / "gl.log");
        ASSERT_EQ(std::system(cmd.c_str()), 0) << c.name << ": " << read_bytes(dir / "gl.log");
        ASSERT_NE(read_bytes(dir / "gl.log").find("depth 24 bits"), std::string::npos) << read_bytes(dir / "gl.log");
        const std::vector<float> ref = read_depth(dir / "depth.exr", width, height);
        ASSERT_FALSE(ref.empty());
        const Film g = render_scene(s);
        ASSERT_EQ(g.window_depth.size(), ref.size());
        int compared = 0, wx = -1, wy = -1;
        double worst = 0, lo = 1, hi = 0;
        for (int y = 1; y + 1 < height; ++y)
            for (int x = 1; x + 1 < width; ++x) {
                const float id = g.object[g.index(x, y)];
                bool interior = id >= 0;
                for (int dy = -1; dy <= 1 && interior; ++dy)
                    for (int dx = -1; dx <= 1 && interior; ++dx)
                        interior = g.object[g.index(x + dx, y + dy)] == id && ref[g.index(x + dx, y + dy)] < 1;
                if (!interior) continue;
                ++compared;
                const double z = ref[g.index(x, y)], d = std::abs(double(g.window_depth[g.index(x, y)]) - z);
                lo = std::min(lo, z);
                hi = std::max(hi, z);
                if (d > worst) {
                    worst = d;
                    wx = x;
                    wy = y;
                }
            }
        std::cout << "[ gl_reference ] window depth, " << c.name << ": " << compared << " interior pixels, depth "
                  << lo << " to " << hi << ", max |diff| " << worst << " at pixel (" << wx << ", " << wy << ")\n";
        EXPECT_GT(compared, width * height / 3) << c.name;
        EXPECT_GT(hi - lo, 0.01) << c.name;  // varied depths, not one plane
        EXPECT_LE(worst, 5e-7) << c.name << " at pixel (" << wx << ", " << wy << ")";
    }
}

}  // namespace
}  // namespace glanz::test

namespace glanz::test {
namespace {

// A grid of nu × nv quads over corner + [0, 1]·e1 + [0, 1]·e2, wound
// counter-clockwise about e1 × e2, with texture coordinates (i/nu, j/nv)
// and vertex normals bent outward from the centre (a low bulge), so that the
// vertex colours vary across it.
std::string textured_grid_obj(const dvec3& corner, const dvec3& e1, const dvec3& e2, int nu, int nv) {
    std::ostringstream s;
    s.precision(17);
    const dvec3 n = glm::normalize(glm::cross(e1, e2));
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const double a = double(i) / nu, b = double(j) / nv;
            const dvec3 p = corner + a * e1 + b * e2;
            const dvec3 vn = glm::normalize(n + 0.8 * ((a - 0.5) * glm::normalize(e1) + (b - 0.5) * glm::normalize(e2)));
            s << "v " << p.x << ' ' << p.y << ' ' << p.z << "\nvt " << a << ' ' << b << "\nvn " << vn.x << ' ' << vn.y
              << ' ' << vn.z << '\n';
        }
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const int a = 1 + j * (nu + 1) + i, b = a + 1, c = a + nu + 2, d = a + nu + 1;
            auto v = [](int k) { return std::to_string(k) + "/" + std::to_string(k) + "/" + std::to_string(k); };
            s << "f " << v(a) << ' ' << v(b) << ' ' << v(c) << "\nf " << v(a) << ' ' << v(c) << ' ' << v(d) << '\n';
        }
    return s.str();
}

// The texture: 4 × 4 blocks of 8 × 8 equal texels, each block its own
// colour (multiples of 1/64, exact in every float format).
constexpr int tex_size = 32, block = 8;
std::vector<float> block_texels() {
    std::vector<float> t(std::size_t(tex_size) * tex_size * 3);
    for (int y = 0; y < tex_size; ++y)
        for (int x = 0; x < tex_size; ++x) {
            const int k = (y / block) * (tex_size / block) + x / block;
            for (int c = 0; c < 3; ++c)
                t[(std::size_t(y) * tex_size + std::size_t(x)) * 3 + std::size_t(c)] =
                    float(8 + (k * 23 + c * 37) % 57) / 64.f;  // 0.125 to 1
        }
    return t;
}

// For each pixel centre, whether its camera ray (in double) meets a mesh
// where the texture coordinate lies within `margin` texels of a block's
// border: there glanz's bilinear lookup mixes two blocks' colours and
// GL_NEAREST takes one. Inside a block, more than half a texel from its
// border, bilinear weights mix only the block's equal texels.
std::vector<char> near_block_borders(const Scene& s, double margin) {
    std::vector<char> near(std::size_t(width) * height, 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const GlRay r = gl_ray(s.camera, width, height, x + 0.5, y + 0.5);
            double best = INFINITY;
            glm::dvec2 uv(0.0);
            for (const Mesh& m : s.meshes)
                for (const uvec3& t : m.triangles) {
                    // Möller–Trumbore in double.
                    // The scene's coordinates, as its camera's.
                    const dvec3 p0(m.positions[t.x]), p1(m.positions[t.y]), p2(m.positions[t.z]);
                    const dvec3 e1 = p1 - p0, e2 = p2 - p0, pv = glm::cross(r.dir, e2);
                    const double det = glm::dot(e1, pv);
                    if (std::abs(det) < 1e-12) continue;
                    const dvec3 tv = r.origin - p0, qv = glm::cross(tv, e1);
                    const double u = glm::dot(tv, pv) / det, v = glm::dot(r.dir, qv) / det, d = glm::dot(e2, qv) / det;
                    if (u < 0 || v < 0 || u + v > 1 || d <= 0 || d >= best) continue;
                    best = d;
                    uv = (1 - u - v) * glm::dvec2(m.uvs[t.x]) + u * glm::dvec2(m.uvs[t.y]) + v * glm::dvec2(m.uvs[t.z]);
                }
            if (best == INFINITY) continue;
            for (const double c : {uv.x * tex_size, uv.y * tex_size}) {
                const double in_block = c - block * std::floor(c / block);
                if (std::min(in_block, block - in_block) < margin) near[std::size_t(y) * width + x] = 1;
            }
        }
    return near;
}

// A diffuse texture under fixed-function lighting, GL_TEXTURE_ENV_MODE
// GL_MODULATE: the lit vertex colours (clamped per vertex) interpolated,
// or the provoking vertex's, times the texel, plus the secondary colour
// with GL_SEPARATE_SPECULAR_COLOR (GL's colour sum). Two textured grids,
// one facing the camera and one showing its back (two-sided lighting),
// lit by the attenuated point light; gl_reference uploads the same float
// image (GL_RGB32F, GL_NEAREST), so no value passes through 8 bits or sRGB.
// Compared where both renderers show one block's texel: more than 1.5
// texels from a block border (the texture is magnified ~2 pixels a texel,
// so glanz's footprint is ~0.6 texel and its bilinear lookup there mixes
// only one block's equal texels), and for flat shading not within 1e-3 px
// of a triangle edge, as FlatGouraudPhongMatchOpenGL.
//
// The bound: each of the primary and the secondary colour is a lit and
// interpolated colour as in the untextured comparison, good to its bound
// there (Gouraud 1e-5, flat 2e-6); the texel ≤ 1 scales the primary's
// error down, the product and the sum add a rounding each (2.4e-7 of
// values ≤ 2), and glanz's bilinear weights sum to 1 within a few ulps
// (3e-7 of the texel): twice the untextured bound, plus 1e-6, rounded to
// Gouraud 2e-5 and flat 6e-6. Measured (Mesa 22.3.6, llvmpipe): Gouraud
// 6.8e-6 (single colour) and 7.7e-6 (separate), larger than untextured
// since these triangles are larger and their vertex colours further apart
// (GL interpolates in float across ~40 px); flat 1.2e-6 and 2.9e-6. A
// wrong answer is far off: without the clamp OpenGL's own image moves by
// 0.4 to 0.9 here, and the pixels next to block borders differ by 0.31.
TEST(GlReference, TexturedFlatAndGouraudMatchOpenGlModulate) {
    if (std::string(GL_REFERENCE_EXE).empty())
        SKIP_WITHOUT("OSMesa (libosmesa6-dev)", "gl_reference was not built");
    TempDir dir;
    const std::vector<float> texels = block_texels();
    {
        auto out = OIIO::ImageOutput::create((dir / "blocks.exr").string());
        ASSERT_TRUE(out);
        ASSERT_TRUE(out->open((dir / "blocks.exr").string(), OIIO::ImageSpec(tex_size, tex_size, 3, OIIO::TypeDesc::FLOAT)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, texels.data()));
        ASSERT_TRUE(out->close());
    }
    // Facing the camera, and turned away from it (its back is seen).
    write_text(dir / "front.obj", textured_grid_obj({-2.6, 0.0, 0.6}, {2.4, 0, 0}, {0, 2.0, -0.9}, 3, 3));
    write_text(dir / "back.obj", textured_grid_obj({0.2, 0.0, 0.6}, {0, 2.0, -0.9}, {2.4, 0, 0}, 3, 3));
    struct Case {
        const char* name;
        const char* mode;
        bool separate;
        double bound;
    };
    const Case cases[] = {{"gouraud, single colour", "gouraud", false, 2e-5},
                          {"gouraud, separate specular", "gouraud", true, 2e-5},
                          {"flat, single colour", "flat", false, 6e-6},
                          {"flat, separate specular", "flat", true, 6e-6}};
    for (const Case& c : cases) {
        const std::string scene = std::string(R"({"camera": {"eye": )") + json3(eye) + R"(, "target": )" + json3(target) +
                                  R"(, "up": )" + json3(up) + R"(, "fovy": )" + std::to_string(fovy) + R"(},
            "image": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
                                  R"(, "background": )" + background + R"(},
            "output": {"aovs": ["object"]},
            "shading": {"algorithm": ")" + c.mode + R"(", "separate_specular": )" + (c.separate ? "true" : "false") + R"(},
            "materials": {"m": {"ambient": )" + ma + R"(, "diffuse": )" + md + R"(, "specular": )" + ms +
                                  R"(, "shininess": )" + std::to_string(shininess) + R"(, "highlight": "blinn", "diffuse_texture": "blocks.exr"}},
            "objects": [{"shape": "mesh", "file": "front.obj", "material": "m", "two_sided": true},
                        {"shape": "mesh", "file": "back.obj", "material": "m", "two_sided": true}],
            "lights": [{"type": "ambient", "intensity": )" + ambient + R"(},
                       {"type": "point", "position": )" + light_position + R"(, "intensity": )" + light_color +
                                  R"(, "falloff": )" + attenuation + R"(, "shadows": false}]})";
        const Scene s = scene_from_json(scene, {}, dir.path());
        ASSERT_EQ(s.meshes.size(), 2u);
        GlState st;
        st.gl_top = std::string(R"("texture": {"file": "blocks.exr", "filter": "nearest"}, )") +
                    (c.separate ? R"("separate_specular": true, )" : "");
        // And OpenGL without the vertex colours' clamp, to see that the clamp
        // matters here (a texel applied before it would show).
        std::vector<float> ref, unclamped;
        for (const bool clamp : {true, false}) {
            st.gl_flags = std::string(R"("two_sided": true, "clamp_vertex_colors": )") + (clamp ? "true" : "false");
            write_text(dir / "gl.json", gl_input(s, c.mode, st));
            const std::string cmd = std::string("'") + GL_REFERENCE_EXE + "' " + quoted(dir / "gl.json") + " " +
                                    quoted(dir / "gl.exr") + " 2>" + quoted(dir / "gl.log");
            ASSERT_EQ(std::system(cmd.c_str()), 0) << c.name << ": " << read_bytes(dir / "gl.log");
            (clamp ? ref : unclamped) = read_rgb(dir / "gl.exr", width, height);
        }
        ASSERT_FALSE(ref.empty());
        ASSERT_FALSE(unclamped.empty());
        const Film g = render_scene(s);
        std::vector<char> excuse = near_block_borders(s, 1.5);
        if (std::string(c.mode) == "flat") {
            const std::vector<char> edges = near_edges(s, 1e-3);
            for (std::size_t i = 0; i < excuse.size(); ++i) excuse[i] |= edges[i];
        }
        const Agreement a = compare(g, ref, s.image.background, excuse, 1);
        double clamp_matters = 0;
        for (std::size_t i = 0; i < ref.size(); ++i)
            if (!excuse[i / 3]) clamp_matters = std::max(clamp_matters, double(std::abs(unclamped[i] - ref[i])));
        std::cout << "[ gl_reference ] textured, " << c.name << ": " << a.compared - a.excused
                  << " pixels inside blocks, max |diff| " << a.max_diff << " at pixel (" << a.worst_x << ", "
                  << a.worst_y << "), max on the back side " << a.max_diff_back << "; " << a.excused
                  << " near block borders or edges, max there " << a.max_diff_excused << "; unclamped GL differs by "
                  << clamp_matters << "\n";
        EXPECT_GT(a.compared - a.excused, 4000) << c.name;
        EXPECT_GT(a.back, 2000) << c.name;
        EXPECT_GT(clamp_matters, 0.1) << c.name;
        EXPECT_LE(a.max_diff, c.bound) << c.name << " at pixel (" << a.worst_x << ", " << a.worst_y << ")";
    }
}

}  // namespace
}  // namespace glanz::test
