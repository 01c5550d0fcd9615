// Diffuse colour textures: orientation from the JSON quad, OBJ and glTF
// files, sRGB decoding, filtering under minification, the albedo AOV,
// textures under flat and Gouraud shading (GL_MODULATE), and the load-time
// checks (missing files, meshes without texture coordinates).
#include "render/run.h"
#include "scene/prepare.h"
#include "test_util.h"

#include <OpenImageIO/imageio.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

namespace glanz::test {
namespace {

// A 4×2 texture of distinct 8-bit colours, row 0 at the image's top. 128
// is among them, for the decoding check.
constexpr int tex_w = 4, tex_h = 2;
const unsigned char texels[tex_h][tex_w][3] = {
    {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {128, 128, 128}},
    {{255, 255, 0}, {0, 255, 255}, {255, 0, 255}, {64, 32, 200}},
};

// The sRGB decoding (IEC 61966-2-1) in double, written out here.
double srgb_decode(unsigned char byte) {
    const double c = byte / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void write_image(const fs::path& file, int w, int h, int channels, OIIO::TypeDesc type, const void* data) {
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out) << OIIO::geterror();
    ASSERT_TRUE(out->open(file.string(), OIIO::ImageSpec(w, h, channels, type))) << out->geterror();
    ASSERT_TRUE(out->write_image(type, data)) << out->geterror();
    ASSERT_TRUE(out->close());
}

void write_texture_png(const fs::path& file) { write_image(file, tex_w, tex_h, 3, OIIO::TypeDesc::UINT8, texels); }

// 15 pixels a texel: an odd count puts the centre of pixel (15c + 7, 15r + 7)
// on the centre of texel (c, r), where bilinear filtering returns the texel
// itself. The orthographic view is the 4×2 quad exactly, seen along −z.
constexpr int px_per_texel = 15;
const std::string camera_and_light = R"(
    "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2},
    "image": {"width": 60, "height": 30},
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1.25}])";

// Every texel centre's pixel against rd·texel·I (n·l = 1, no ambient light):
// the texture's row 0 at the top of the image, column 0 at the left. The
// float path (a barycentric uv, the bilinear weights, three products) is
// good to a few ulps of values ≤ 1.25; 1e-5 leaves room for the uv's
// rounding moving the sample by ~1e-6 texel off the centre.
void expect_texel_centres(const Film& film, float rd, float intensity, bool srgb, const char* what) {
    ASSERT_EQ(film.width, tex_w * px_per_texel);
    for (int r = 0; r < tex_h; ++r)
        for (int c = 0; c < tex_w; ++c) {
            const Color got = film.color[film.index(c * px_per_texel + 7, r * px_per_texel + 7)];
            const float e[3] = {got.r, got.g, got.b};
            for (int k = 0; k < 3; ++k) {
                const double t = srgb ? srgb_decode(texels[r][c][k]) : texels[r][c][k] / 255.0;
                EXPECT_NEAR(e[k], rd * t * intensity, 1e-5) << what << ": texel (" << c << ", " << r << ") channel " << k;
            }
        }
}

// A 2 × 2 quad with `texture`, its corner at (corner, corner), filling an
// orthographic 8 × 8-pixel view under a unit directional light along −z:
// each pixel is rd·texel averaged over its footprint.
Scene minified_quad(const std::string& texture, const std::string& corner, const fs::path& dir) {
    return load_scene_json(Json::parse(R"({"materials": {"m": {"diffuse": 1, "diffuse_texture": ")" + texture + R"("}},
        "objects": [{"shape": "quad", "corner": [)" + corner + ", " + corner + R"(, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
        "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2},
        "image": {"width": 8, "height": 8},
        "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1}]})"),
                           "test.json", dir);
}

TEST(Texture, QuadShowsTheImageUpright) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    const Scene s = load_scene_json(Json::parse(R"({"materials": {"m": {"diffuse": 0.8, "diffuse_texture": "tex.png"}},
        "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"}],)" +
                                                camera_and_light + "}"),
                                    "test.json", dir.path());
    expect_texel_centres(render_scene(s), 0.8f, 1.25f, true, "quad");
    // The file is an input of the scene, which no output may replace.
    bool listed = false;
    for (const Scene::InputFile& f : s.inputs) listed |= f.kind == "texture file" && f.path == (dir / "tex.png").string();
    EXPECT_TRUE(listed);
}

// 8-bit 128 is 0.2158605 in linear sRGB (the formula, checked against the
// published value to its 7 digits); the texel that holds it shows it.
TEST(Texture, EightBitTexelsAreSrgbDecoded) {
    EXPECT_NEAR(srgb_decode(128), 0.2158605, 5e-8);
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    const Scene s = load_scene_json(Json::parse(R"({"materials": {"m": {"diffuse": 1, "diffuse_texture": "tex.png"}},
        "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
        "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2},
        "image": {"width": 60, "height": 30}, "output": {"aovs": ["albedo"]},
        "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 1}]})"),
                                    "test.json", dir.path());
    const Film film = render_scene(s);
    const std::size_t k = film.index(3 * px_per_texel + 7, 7);  // texel (3, 0): 128, 128, 128
    EXPECT_NEAR(film.color[k].g, 0.2158605, 1e-6);
    // The albedo AOV holds rd·texel.
    ASSERT_FALSE(film.albedo.empty());
    EXPECT_NEAR(film.albedo[k].r, 0.2158605, 1e-6);
    EXPECT_NEAR(film.albedo[film.index(7, 7)].g, 0.0, 1e-6);  // texel (0, 0) is red
}

// A float EXR texture is linear: no decoding.
TEST(Texture, FloatTexturesAreLinear) {
    const TempDir dir;
    float linear[tex_h][tex_w][3];
    for (int r = 0; r < tex_h; ++r)
        for (int c = 0; c < tex_w; ++c)
            for (int k = 0; k < 3; ++k) linear[r][c][k] = float(texels[r][c][k] / 255.0);
    write_image(dir / "tex.exr", tex_w, tex_h, 3, OIIO::TypeDesc::FLOAT, linear);
    const Scene s = load_scene_json(Json::parse(R"({"materials": {"m": {"diffuse": 0.8, "diffuse_texture": "tex.exr"}},
        "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"}],)" +
                                                camera_and_light + "}"),
                                    "test.json", dir.path());
    expect_texel_centres(render_scene(s), 0.8f, 1.25f, false, "exr");
}

// A float texture's NaN and negative texels are 0 and its values above 3e38
// that bound, read so before the MIP levels mix them: at texel centres the
// image holds rd·texel·I of the read texel, and minified, a NaN and a −100
// texel among 0.5s darken their neighbourhood by their own share only.
TEST(Texture, FloatTexelsOutsideTheColoursAreReadAsTheirBounds) {
    const TempDir dir;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float raw[tex_h][tex_w][3] = {{{-1, -0.5f, -2}, {nan, nan, nan}, {0.25f, -1, 0.5f}, {0.5f, 0.5f, 0.5f}},
                                        {{-inf, 1, 1}, {0.75f, 0, 0}, {0, nan, 1}, {-0.f, 1, 0}}};
    const float read[tex_h][tex_w][3] = {{{0, 0, 0}, {0, 0, 0}, {0.25f, 0, 0.5f}, {0.5f, 0.5f, 0.5f}},
                                         {{0, 1, 1}, {0.75f, 0, 0}, {0, 0, 1}, {0, 1, 0}}};
    write_image(dir / "tex.exr", tex_w, tex_h, 3, OIIO::TypeDesc::FLOAT, raw);
    const Json scene = Json::parse(R"({"materials": {"m": {"diffuse": 0.5, "diffuse_texture": "tex.exr"}},
        "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
        "output": {"aovs": ["albedo"]},)" + camera_and_light + "}");
    const Film film = render_scene(load_scene_json(scene, "test.json", dir.path()));
    for (int r = 0; r < tex_h; ++r)
        for (int c = 0; c < tex_w; ++c) {
            const std::size_t k = film.index(c * px_per_texel + 7, r * px_per_texel + 7);
            const float got[3] = {film.color[k].r, film.color[k].g, film.color[k].b};
            const float albedo[3] = {film.albedo[k].r, film.albedo[k].g, film.albedo[k].b};
            for (int ch = 0; ch < 3; ++ch) {
                EXPECT_NEAR(got[ch], 0.5 * read[r][c][ch] * 1.25, 1e-6) << "texel (" << c << ", " << r << ") " << ch;
                EXPECT_NEAR(albedo[ch], 0.5 * read[r][c][ch], 1e-6) << "texel (" << c << ", " << r << ") " << ch;
            }
        }
    // One texel, so that no neighbour leaks in: +Inf and 3.4e38 are 3e38.
    const float huge[3] = {inf, 3.4e38f, -inf};
    write_image(dir / "tex.exr", 1, 1, 3, OIIO::TypeDesc::FLOAT, huge);
    const Film bound = render_scene(load_scene_json(scene, "test.json", dir.path()));
    for (const Color& c : bound.albedo) {
        EXPECT_FLOAT_EQ(c.r, 0.5f * 3e38f);
        EXPECT_FLOAT_EQ(c.g, 0.5f * 3e38f);
        EXPECT_EQ(c.b, 0.f);
    }

    std::vector<float> flat(64 * 64 * 3, 0.5f);
    flat[(10 * 64 + 20) * 3 + 1] = nan;
    flat[(40 * 64 + 50) * 3] = -100.f;
    write_image(dir / "flat.exr", 64, 64, 3, OIIO::TypeDesc::FLOAT, flat.data());
    const Film small = render_scene(minified_quad("flat.exr", "-1", dir.path()));
    for (const Color& c : small.color)
        for (const float v : {c.r, c.g, c.b}) {
            // An 8 × 8-texel footprint per pixel: one texel of 0 takes at
            // most its share of the filter's weight, well under half.
            EXPECT_GT(v, 0.25f);
            EXPECT_LE(v, 0.5f + 1e-6f);
        }
}

// OBJ's vt has (0, 0) at the image's bottom left, as OpenGL's texture
// coordinates: the map_Kd image stands upright on a quad whose vt follow
// its corners.
TEST(Texture, ObjMapKdIsUpright) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    write_text(dir / "quad.obj", "mtllib quad.mtl\nv -2 -1 0\nv 2 -1 0\nv 2 1 0\nv -2 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl painted\nf 1/1 2/2 3/3 4/4\n");
    write_text(dir / "quad.mtl", "newmtl painted\nKd 0.8 0.8 0.8\nmap_Kd tex.png\n");
    for (const bool isolated : {false, true}) {
        LoadOptions o;
        o.mesh_import.isolated = isolated;
        const Scene s = load_scene_json(Json::parse(R"({"objects": [{"shape": "mesh", "file": "quad.obj"}],)" + camera_and_light + "}"),
                                        "test.json", dir.path(), o);
        expect_texel_centres(render_scene(s), 0.8f, 1.25f, true, isolated ? "obj, helper" : "obj");
        for (const std::string& w : s.warnings) EXPECT_EQ(w.find("texture"), std::string::npos) << w;
    }
}

// glTF's texture coordinates have (0, 0) at the image's top left: the
// same quad with glTF's uv, read by tinygltf, shows the same image.
TEST(Texture, GltfBaseColorTextureIsUpright) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    // Positions (4 VEC3), TEXCOORD_1 (4 VEC2), indices (6 unsigned short).
    const float pos[12] = {-2, -1, 0, 2, -1, 0, 2, 1, 0, -2, 1, 0};
    const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
    bin.append(reinterpret_cast<const char*>(uv), sizeof uv);
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    write_text(dir / "quad.bin", bin);
    // The texture reads set 1; set 0 holds wrong coordinates that must not be read.
    const float wrong[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    std::string bin0(reinterpret_cast<const char*>(wrong), sizeof wrong);
    write_text(dir / "wrong.bin", bin0);
    write_text(dir / "quad.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_1": 1, "TEXCOORD_0": 3}, "indices": 2, "material": 0}]}],
      "materials": [{"name": "painted", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}, "metallicFactor": 0}}],
      "textures": [{"source": 0}], "images": [{"uri": "tex.png"}],
      "buffers": [{"uri": "quad.bin", "byteLength": 92}, {"uri": "wrong.bin", "byteLength": 32}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                      {"buffer": 0, "byteOffset": 80, "byteLength": 12}, {"buffer": 1, "byteOffset": 0, "byteLength": 32}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2, -1, 0], "max": [2, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"},
                    {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC2"}]})");
    const Scene s = load_scene_json(Json::parse(R"({"objects": [{"shape": "gltf", "file": "quad.gltf"}],)" + camera_and_light + "}"),
                                    "test.json", dir.path());
    // baseColorFactor 1: rd = 1/π (docs/conventions.md).
    expect_texel_centres(render_scene(s), float(1 / M_PI), 1.25f, true, "gltf");
    for (const std::string& w : s.warnings) EXPECT_EQ(w.find("baseColorTexture"), std::string::npos) << w;
}

std::string read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Base64 (RFC 4648), for a data: URI written by the test.
std::string base64(const std::string& bytes) {
    static const char* const digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
        std::uint32_t v = 0;
        for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? std::uint8_t(bytes[i + k]) : 0u);
        for (std::size_t k = 0; k < 4; ++k) out += k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

// Images embedded in the glTF file, as .glb files and data: URIs hold them,
// are applied like files: the same texel centres through a buffer view (the
// PNG's bytes after the geometry in the buffer) and through a data: URI,
// read by the import helper and sent back with the materials. No file
// beside the glTF is needed, and none is counted as an input.
TEST(Texture, GltfEmbeddedImagesAreApplied) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    const std::string png = read_bytes(dir / "tex.png");
    fs::remove(dir / "tex.png");
    const float pos[12] = {-2, -1, 0, 2, -1, 0, 2, 1, 0, -2, 1, 0};
    const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
    const std::uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
    std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
    bin.append(reinterpret_cast<const char*>(uv), sizeof uv);
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    const std::size_t png_at = bin.size() + 4 - bin.size() % 4;
    bin.resize(png_at, '\0');
    bin += png;
    write_text(dir / "quad.bin", bin);
    const std::string head = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
      "materials": [{"name": "painted", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicFactor": 0}}],
      "textures": [{"source": 0}],
      "buffers": [{"uri": "quad.bin", "byteLength": )" + std::to_string(bin.size()) + R"(}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                      {"buffer": 0, "byteOffset": 80, "byteLength": 12},
                      {"buffer": 0, "byteOffset": )" + std::to_string(png_at) + R"(, "byteLength": )" + std::to_string(png.size()) + R"(}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2, -1, 0], "max": [2, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                    {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}],)";
    write_text(dir / "view.gltf", head + R"("images": [{"bufferView": 3, "mimeType": "image/png"}]})");
    write_text(dir / "uri.gltf", head + R"("images": [{"uri": "data:image/png;base64,)" + base64(png) + R"("}]})");
    for (const char* file : {"view.gltf", "uri.gltf"}) {
        SCOPED_TRACE(file);
        const Scene s = load_scene_json(
            Json::parse(R"({"objects": [{"shape": "gltf", "file": ")" + std::string(file) + R"("}],)" + camera_and_light + "}"),
            "test.json", dir.path());
        for (const Scene::InputFile& in : s.inputs) EXPECT_NE(in.kind, "texture file") << in.path;
        expect_texel_centres(render_scene(s), float(1 / M_PI), 1.25f, true, file);
        for (const std::string& w : s.warnings) EXPECT_EQ(w.find("baseColorTexture"), std::string::npos) << w;
    }
    // A view past its buffer's end is an input error naming it, before any image is read.
    std::string bad = head + R"("images": [{"bufferView": 3, "mimeType": "image/png"}]})";
    const std::string len = R"("byteLength": )" + std::to_string(png.size()) + "}";
    bad.replace(bad.find(len), len.size(), R"("byteLength": )" + std::to_string(png.size() + 100000) + "}");
    write_text(dir / "bad.gltf", bad);
    try {
        load_scene_json(Json::parse(R"({"objects": [{"shape": "gltf", "file": "bad.gltf"}],)" + camera_and_light + "}"),
                        "test.json", dir.path());
        ADD_FAILURE() << "a buffer view past its buffer was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bufferViews[3]"), std::string::npos) << e.what();
    }
}

// A 256×256 checkerboard of 0 and 255 on 8×8 pixels: 32 texels a pixel
// side. Filtered by the footprint each pixel is the mean, rd·I/2 (0 and 1
// decode to themselves). The quad is moved by half a texel (1/256) so that
// the pixel centres meet texel centres, where an unfiltered lookup is a
// texel's 0 or 1, off by 0.5 (at texel corners it would be the mean of
// four). Every MIP level made by 2×2 averages of this board is 1/2 exactly
// and the filter's weights sum to 1, so the deviation measured is 0; the
// bound 1e-3 allows for weights that sum to 1 only up to float rounding.
TEST(Texture, MinifiedCheckerboardAveragesToTheMean) {
    const TempDir dir;
    constexpr int n = 256;
    std::vector<unsigned char> board(std::size_t(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) board[std::size_t(y) * n + std::size_t(x)] = (x + y) % 2 ? 255 : 0;
    write_image(dir / "board.png", n, n, 1, OIIO::TypeDesc::UINT8, board.data());
    const Film film = render_scene(minified_quad("board.png", "-1.00390625", dir.path()));
    double worst = 0;
    for (const Color& c : film.color) worst = std::max({worst, std::abs(c.r - 0.5), std::abs(c.g - 0.5), std::abs(c.b - 0.5)});
    EXPECT_LT(worst, 1e-3) << "the largest deviation from the mean 0.5";
    std::ostringstream text;
    text << std::scientific << worst;
    RecordProperty("worst_deviation", text.str());
}

// ---- Flat and Gouraud: OpenGL's GL_MODULATE and colour sum ---------------

// A quad in z = 0 seen orthographically along −z, a constant texel t (a
// float image: linear), an ambient light and an unattenuated point light
// near one corner, so that the four vertex colours differ and the nearest
// one passes 1 in red (the clamp matters). Per pixel OpenGL makes
//   single colour:   clamp(d + s) · t         (d: emission-free ambient and
//   separate colour: clamp(d) · t + clamp(s)   diffuse, s: the highlight)
// with each clamp per vertex, before the interpolation; flat takes the last
// vertex's colours. The expected values are the lighting model in double
// (n = +z, the orthographic view vector e = +z, Blinn's h = (l + e)/|l + e|)
// and the pixel centre's own barycentrics.
dvec3 rgb(const Color& c) { return {c.r, c.g, c.b}; }
double max_abs(const dvec3& a) { return std::max({std::abs(a.x), std::abs(a.y), std::abs(a.z)}); }

struct ModulateSetup {
    static constexpr double t[3] = {0.5, 0.25, 0.75};
    static constexpr double ia = 0.1, I[3] = {2.0, 1.2, 0.8}, rd[3] = {0.9, 0.6, 0.8}, rs = 0.6, q = 4;
    static constexpr dvec3 light{0.6, -0.5, 0.5};
    struct Vertex {
        dvec3 d, s;  // the diffuse-and-ambient colour and the highlight
        dvec3 point;  // the point light's part of d (its `lights` layer without the highlight)
    };
    static Vertex vertex(const vec3& p) {
        const dvec3 l = glm::normalize(light - dvec3(p)), h = glm::normalize(l + dvec3(0, 0, 1));
        const double nl = l.z, spec = std::pow(h.z, q);
        Vertex v;
        for (int k = 0; k < 3; ++k) {
            v.point[k] = rd[k] * I[k] * nl;
            v.d[k] = rd[k] * ia + v.point[k];
            v.s[k] = rs * I[k] * spec;
        }
        return v;
    }
    static dvec3 clamp01(const dvec3& c) { return glm::clamp(c, dvec3(0.0), dvec3(1.0)); }
};

TEST(Texture, FlatAndGouraudModulateTheVertexColours) {
    using S = ModulateSetup;
    const TempDir dir;
    const float tex[2][2][3] = {{{0.5f, 0.25f, 0.75f}, {0.5f, 0.25f, 0.75f}}, {{0.5f, 0.25f, 0.75f}, {0.5f, 0.25f, 0.75f}}};
    write_image(dir / "t.exr", 2, 2, 3, OIIO::TypeDesc::FLOAT, tex);
    constexpr int n = 64;  // pixels a side: the quad fills the image
    int cases = 0;
    for (const char* algorithm : {"gouraud", "flat"})
        for (const bool separate : {false, true}) {
            const std::string what = std::string(algorithm) + (separate ? ", separate specular" : ", single colour");
            const Scene s = scene_from_json(std::string(R"({"materials": {"m": {"diffuse": [0.9, 0.6, 0.8], "specular": 0.6,
                    "shininess": 4, "highlight": "blinn", "diffuse_texture": "t.exr"}},
                "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
                "shading": {"algorithm": ")") + algorithm + R"(", "separate_specular": )" + (separate ? "true" : "false") + R"(},
                "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2},
                "image": {"width": 64, "height": 64, "spp": 1}, "output": {"aovs": ["lights", "albedo"]},
                "lights": [{"type": "ambient", "intensity": 0.1},
                           {"type": "point", "position": [0.6, -0.5, 0.5], "intensity": [2.0, 1.2, 0.8],
                            "falloff": [1, 0, 0], "shadows": false}]})",
                                            {}, dir.path());
            ASSERT_EQ(s.meshes.size(), 1u);
            const Mesh& m = s.meshes[0];
            S::Vertex v[4];
            ASSERT_EQ(m.positions.size(), 4u);
            for (int k = 0; k < 4; ++k) v[k] = S::vertex(to_world(s, m.positions[std::size_t(k)]));
            double red = 0;
            for (const S::Vertex& x : v) red = std::max(red, x.d.r + (separate ? 0 : x.s.r));
            ASSERT_GT(red, 1.05) << "the clamp must matter";
            const Film f = render_scene(s);
            ASSERT_EQ(f.lights.size(), 2u);
            const dvec3 t(S::t[0], S::t[1], S::t[2]);
            double worst = 0, worst_aov = 0, gap = 0;
            int checked = 0;
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    // The pixel centre on the quad, and its triangle's barycentrics.
                    const glm::dvec2 p(-1 + (x + 0.5) * 2 / n, 1 - (y + 0.5) * 2 / n);
                    const uvec3* tri = nullptr;
                    dvec3 b(0.0);
                    for (const uvec3& tr : m.triangles) {
                        const glm::dvec2 a(to_world(s, m.positions[tr.x])), bb(to_world(s, m.positions[tr.y])),
                            c(to_world(s, m.positions[tr.z]));
                        const double area = (bb.x - a.x) * (c.y - a.y) - (c.x - a.x) * (bb.y - a.y);
                        const double b1 = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / area;
                        const double b2 = ((bb.x - a.x) * (p.y - a.y) - (p.x - a.x) * (bb.y - a.y)) / area;
                        if (std::min({1 - b1 - b2, b1, b2}) > 1e-4) {
                            tri = &tr;
                            b = {1 - b1 - b2, b1, b2};
                        }
                    }
                    if (!tri) continue;  // on an edge: either triangle may take it
                    const unsigned idx[3] = {tri->x, tri->y, tri->z};
                    const dvec3 w = std::string(algorithm) == "flat" ? dvec3(0, 0, 1) : b;  // flat: the last vertex
                    dvec3 primary(0.0), secondary(0.0), point(0.0), highlight(0.0);
                    for (int k = 0; k < 3; ++k) {
                        const S::Vertex& c = v[idx[k]];
                        primary += w[k] * (separate ? S::clamp01(c.d) : S::clamp01(c.d + c.s));
                        secondary += w[k] * (separate ? S::clamp01(c.s) : dvec3(0.0));
                        point += w[k] * c.point;
                        highlight += w[k] * c.s;
                    }
                    const dvec3 want = primary * t + secondary;
                    const std::size_t i = f.index(x, y);
                    worst = std::max(worst, max_abs(rgb(f.color[i]) - want));
                    // The `lights` layers: the ambient light's ra·Ia and the
                    // point light's share, unclamped, textured as the colour.
                    const dvec3 ambient_layer = dvec3(S::rd[0], S::rd[1], S::rd[2]) * S::ia * t;
                    const dvec3 point_layer = separate ? point * t + highlight : (point + highlight) * t;
                    worst_aov = std::max({worst_aov, max_abs(rgb(f.lights[0][i]) - ambient_layer),
                                          max_abs(rgb(f.lights[1][i]) - point_layer),
                                          max_abs(rgb(f.albedo[i]) - dvec3(S::rd[0], S::rd[1], S::rd[2]) * t)});
                    // The same with the texel multiplying the highlight too:
                    // how far the separate colour is from it.
                    if (separate) gap = std::max(gap, max_abs(want - (primary + secondary) * t));
                    ++checked;
                }
            std::cout << "[ modulate ] " << what << ": " << checked << " pixels, max |diff| " << worst
                      << ", AOVs " << worst_aov << (separate ? ", specular not textured by " : "")
                      << (separate ? std::to_string(gap) : "") << "\n";
            EXPECT_GT(checked, n * n * 9 / 10) << what;
            // Float against double: the vertex colours are a few float
            // operations (a normalised l, the power, products and sums) on
            // values ≤ 2, each rounding ≤ 1.2e-7; Embree's float (u, v) on
            // this axis-aligned view are good to ~1e-7 times the colours'
            // spread (≤ 1); the texel is 4 bilinear weights that sum to 1
            // within 2 ulps times t; the product and the sum round once
            // each. About 1e-6 at most. Measured: 2.1e-7 (Gouraud,
            // separate), AOVs 1.6e-7.
            EXPECT_LT(worst, 1e-6) << what;
            EXPECT_LT(worst_aov, 1e-6) << what;
            if (separate) {
                EXPECT_GT(gap, 0.1) << what;
            }
            ++cases;
        }
    EXPECT_EQ(cases, 4);
}

Scene load_in(const TempDir& dir, const std::string& text) { return load_scene_json(Json::parse(text), "test.json", dir.path()); }

TEST(Texture, MissingOrUnreadableFilesAreInputErrors) {
    const TempDir dir;
    const std::string scene = R"({"materials": {"wood": {"diffuse_texture": "FILE"}},
        "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "wood"}]})";
    auto with = [&](const std::string& file) {
        std::string t = scene;
        return t.replace(t.find("FILE"), 4, file);
    };
    std::string e = input_error_of([&] { load_in(dir, with("missing.png")); });
    EXPECT_NE(e.find("material wood"), std::string::npos) << e;
    EXPECT_NE(e.find((dir / "missing.png").string()), std::string::npos) << e;
    write_text(dir / "bad.png", "not an image");
    e = input_error_of([&] { load_in(dir, with("bad.png")); });
    EXPECT_NE(e.find("material wood"), std::string::npos) << e;
    EXPECT_NE(e.find("bad.png"), std::string::npos) << e;
    // An OBJ's map_Kd that is not there names the file's material.
    write_text(dir / "tri.obj", "mtllib tri.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl oak\nf 1/1 2/2 3/3\n");
    write_text(dir / "tri.mtl", "newmtl oak\nKd 0.5 0.3 0.1\nmap_Kd oak.png\n");
    e = input_error_of([&] { load_in(dir, R"({"objects": [{"shape": "mesh", "file": "tri.obj"}]})"); });
    EXPECT_NE(e.find("material tri.obj:oak"), std::string::npos) << e;
    EXPECT_NE(e.find((dir / "oak.png").string()), std::string::npos) << e;
}

// The CLI's exit code for a missing texture is that of an input error, 2,
// and its message names the material and the file.
TEST(Texture, CliExitsTwoForAMissingTexture) {
    const TempDir dir;
    write_text(dir / "s.json", R"({"materials": {"wood": {"diffuse_texture": "nowhere.png"}},
        "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "wood"}]})");
    const CliResult r = run_glanz("render " + quoted(dir / "s.json") + " -o " + quoted(dir / "o.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("material wood"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("nowhere.png"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o.png"));
    // Found when the scene is loaded, before any render: `info` reports it too.
    const CliResult info = run_glanz("info " + quoted(dir / "s.json"));
    EXPECT_EQ(info.exit_code, 2) << info.out;
    EXPECT_NE(info.err.find("material wood"), std::string::npos) << info.err;
}

TEST(Texture, SurfacesThatCannotShowATextureAreInputErrors) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    const std::string mat = R"("materials": {"m": {"diffuse_texture": "tex.png"}}, )";
    // A tessellated sphere has no texture coordinates, an exact one neither.
    std::string e = input_error_of([&] { load_in(dir, "{" + mat + R"("objects": [{"shape": "sphere", "material": "m"}]})"); });
    EXPECT_NE(e.find("objects[0]"), std::string::npos) << e;
    EXPECT_NE(e.find("no texture coordinates"), std::string::npos) << e;
    e = input_error_of([&] { load_in(dir, "{" + mat + R"("objects": [{"shape": "sphere", "exact": true, "material": "m"}]})"); });
    EXPECT_NE(e.find("objects[0]"), std::string::npos) << e;
    // Gouraud and flat shading modulate their vertex colours with the texel:
    // accepted; without texture coordinates still refused.
    for (const char* sh : {"gouraud", "flat"}) {
        const Scene ok = load_in(dir, "{" + mat + R"("objects": [{"shape": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 1, 0],
                 "material": "m", "shading": ")" + sh + R"("}]})");
        EXPECT_EQ(ok.meshes.size(), 1u);
        e = input_error_of([&] {
            load_in(dir, "{" + mat + R"("objects": [{"shape": "sphere", "material": "m", "shading": ")" + sh + R"("}]})");
        });
        EXPECT_NE(e.find("no texture coordinates"), std::string::npos) << e;
    }
    // Spectral mode has no RGB texel to multiply a spectrum with.
    e = input_error_of([&] {
        load_in(dir, R"({"color": {"mode": "spectral"}, "materials": {"m": {"diffuse_texture": "tex.png"}}})");
    });
    EXPECT_NE(e.find("spectral"), std::string::npos) << e;
}

// prepare: one texture coordinate per position or none; non-finite ones
// become (0, 0) with a warning.
TEST(Texture, PrepareChecksTextureCoordinates) {
    Scene s;
    s.materials.push_back(Material{});
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    m.uvs = {{0, 0}, {NAN, 1}, {0, INFINITY}};
    s.meshes.push_back(m);
    prepare(s);
    EXPECT_EQ(s.meshes[0].uvs[1], vec2(0.f));
    EXPECT_EQ(s.meshes[0].uvs[2], vec2(0.f));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("2 non-finite texture coordinates"), std::string::npos) << s.warnings[0];
    Scene bad;
    bad.materials.push_back(Material{});
    m.uvs = {{0, 0}};
    bad.meshes.push_back(m);
    const std::string e = input_error_of([&] { prepare(bad); });
    EXPECT_NE(e.find("1 texture coordinates for 3 positions"), std::string::npos) << e;
}


// The rounds of a target error read the textures once: a texture file
// replaced by a black one while the first round renders changes nothing,
// and the image is that of the render left alone (before, each round read
// the file again, and decoded it again).
TEST(Texture, TargetErrorRoundsReadTheTexturesOnce) {
    const TempDir dir;
    write_texture_png(dir / "tex.png");
    const std::string scene = R"({"materials": {"m": {"diffuse": 0.8, "diffuse_texture": "tex.png"}},
        "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"}],
        "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2},
        "image": {"width": 60, "height": 30, "target_error": 0.002},
        "lights": [{"type": "quad", "corner": [-1, -1, 2], "edge1": [0, 2, 0], "edge2": [2, 0, 0], "intensity": 4,
                    "samples": 4, "sampling": "uniform"}]})";
    auto render_with = [&](bool replace) {
        const Scene s = load_scene_json(Json::parse(scene), "test.json", dir.path());
        const Plan plan = make_plan(s);
        RenderOptions o;
        std::atomic<bool> replaced{false};
        if (replace)
            o.progress = [&](double) {
                if (replaced.exchange(true)) return;
                const unsigned char black[tex_h][tex_w][3] = {};
                write_image(dir / "tex.png", tex_w, tex_h, 3, OIIO::TypeDesc::UINT8, black);
            };
        Rendered r = render_loaded(s, plan, 1, o);
        if (replace) {
            EXPECT_TRUE(replaced.load());
        }
        write_texture_png(dir / "tex.png");
        return r;
    };
    const Rendered left = render_with(false), replaced = render_with(true);
    ASSERT_TRUE(left.error && replaced.error);
    ASSERT_GE(left.error->rounds.size(), 2u);
    { double a = 0, b = 0; for (std::size_t k = 0; k < left.film.color.size(); ++k) { a += left.film.color[k].r; b += replaced.film.color[k].r; } std::fprintf(stderr, "DEBUG rounds %zu means %g %g\n", left.error->rounds.size(), a, b); }
    EXPECT_EQ(replaced.error->rounds.size(), left.error->rounds.size());
    ASSERT_EQ(replaced.film.color.size(), left.film.color.size());
    EXPECT_EQ(std::memcmp(replaced.film.color.data(), left.film.color.data(), left.film.color.size() * sizeof(Color)), 0);
}


// Area lights see the texture as the point-like lights do: a textured
// surface under a quad light, with and without a sphere's shadow on it
// (the exact unshadowed integral, and its shadowed ratio from samples),
// is the untextured one with rd·texel for rd. A constant float texel,
// which bilinear filtering returns as it is: the two differ only by the
// rounding of rd·texel (before, the area light ignored the texture: the
// image was grey under a red texture).
TEST(Texture, AreaLightsSeeTheTexture) {
    const TempDir dir;
    const float texel[3] = {0.5f, 0.25f, 1.0f};
    float constant[tex_h][tex_w][3];
    for (auto& row : constant)
        for (auto& t : row) std::copy(texel, texel + 3, t);
    write_image(dir / "tex.exr", tex_w, tex_h, 3, OIIO::TypeDesc::FLOAT, constant);
    float row[60] = {};  // the unshadowed image's row 15
    for (const bool shadowed : {false, true}) {
        const std::string rest = R"(
            "objects": [{"shape": "quad", "corner": [-2, -1, 0], "edge1": [4, 0, 0], "edge2": [0, 2, 0], "material": "m"})" +
                                 std::string(shadowed ? R"(, {"shape": "sphere", "center": [0.6, 0, 1.2], "radius": 0.2, "exact": true, "material": "m2"})" : "") + R"(],
            "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": 2},
            "image": {"width": 60, "height": 30},
            "lights": [{"type": "quad", "corner": [-1, -1, 2], "edge1": [0, 2, 0], "edge2": [2, 0, 0], "intensity": 4, "samples": 16}]})";
        const Scene textured = load_scene_json(
            Json::parse(R"({"materials": {"m": {"diffuse": 0.8, "diffuse_texture": "tex.exr"}, "m2": {"diffuse": 0.5}},)" + rest),
            "test.json", dir.path());
        const Scene plain = load_scene_json(
            Json::parse(R"({"materials": {"m": {"diffuse": [0.4, 0.2, 0.8]}, "m2": {"diffuse": 0.5}},)" + rest), "test.json",
            dir.path());
        const Film a = render_scene(textured), b = render_scene(plain);
        ASSERT_EQ(a.color.size(), b.color.size());
        for (std::size_t k = 0; k < a.color.size(); ++k)
            for (int c = 0; c < 3; ++c) {
                const float x = (&a.color[k].r)[c], y = (&b.color[k].r)[c];
                ASSERT_NEAR(x, y, 1e-6f * std::max(1.f, y)) << "pixel " << k << " channel " << c << (shadowed ? " shadowed" : "");
            }
        // The channels keep the texel's proportions; the sphere's shadow
        // falls at x = 1.5 (pixel 52), beside the sphere itself.
        const Color centre = a.color[a.index(5, 15)];
        EXPECT_GT(centre.r, 0.f);
        EXPECT_NEAR(centre.g / centre.r, 0.5f, 1e-5f);
        EXPECT_NEAR(centre.b / centre.r, 2.0f, 1e-5f);
        // Right of the sphere (x > 0.85, columns 43 on) its shadow darkens the row.
        float least = 1;
        for (int x = 43; x < 60; ++x) {
            const float v = a.color[a.index(x, 15)].r;
            if (!shadowed) row[x] = v;
            else least = std::min(least, v / row[x]);
        }
        if (shadowed) {
            EXPECT_LT(least, 0.9f);  // 0.80 here
        }
    }
}

}  // namespace
}  // namespace glanz::test
