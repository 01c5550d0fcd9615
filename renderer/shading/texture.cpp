#include "shading/texture.h"

#include "core/error.h"
#include "core/srgb.h"
#include "scene/textures.h"

#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

namespace glanz {

namespace {

// Linear RGB images in memory, by the name the TextureSystem knows them by.
struct Pixels {
    int width = 0, height = 0;
    std::vector<float> rgb;
};
std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<const Pixels>> registry;

// The TextureSystem's ImageCache opens an image through this instead of a
// file: one untiled, unmipped float image, whose MIP levels the cache makes
// itself ("automip") from these linear values.
class MemoryInput final : public OIIO::ImageInput {
public:
    const char* format_name() const override { return "glanz-linear-rgb"; }
    bool open(const std::string& name, OIIO::ImageSpec& spec) override {
        {
            const std::lock_guard lock(registry_mutex);
            const auto it = registry.find(name);
            if (it == registry.end()) return false;
            pixels_ = it->second;
        }
        m_spec = OIIO::ImageSpec(pixels_->width, pixels_->height, 3, OIIO::TypeDesc::FLOAT);
        spec = m_spec;
        return true;
    }
    bool close() override {
        pixels_.reset();
        return true;
    }
    bool read_native_scanline(int subimage, int miplevel, int y, int, void* data) override {
        if (!pixels_ || subimage != 0 || miplevel != 0 || y < 0 || y >= pixels_->height) return false;
        const std::size_t row = std::size_t(pixels_->width) * 3;
        std::memcpy(data, pixels_->rgb.data() + std::size_t(y) * row, row * sizeof(float));
        return true;
    }

private:
    std::shared_ptr<const Pixels> pixels_;
};

OIIO::ImageInput* make_memory_input() { return new MemoryInput; }

// The image as linear RGB: integer formats decoded from sRGB (unless the
// file says it is linear), float formats as they are; one channel is grey,
// a fourth (alpha) is ignored.
std::shared_ptr<Pixels> read_linear(const Material& m) {
    auto fail = [&](const std::string& why) {
        throw InputError("material " + m.name + ": cannot read its diffuse texture " + m.diffuse_texture + ": " + why);
    };
    const TextureImage image = open_texture_image(m);
    OIIO::ImageInput* in = image.in.get();
    if (!in) fail(OIIO::geterror());
    const OIIO::ImageSpec spec = in->spec();
    const int nc = spec.nchannels;
    if (nc < 1 || spec.width < 1 || spec.height < 1) fail("the image has no pixels");
    auto out = std::make_shared<Pixels>();
    out->width = spec.width;
    out->height = spec.height;
    std::vector<float> raw(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(nc));
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, raw.data())) fail(in->geterror());
    const bool floating = spec.format.is_floating_point();
    const std::string space = spec.get_string_attribute("oiio:ColorSpace");
    const bool encoded = !floating && !OIIO::Strutil::iequals(space, "linear");
    out->rgb.resize(std::size_t(spec.width) * std::size_t(spec.height) * 3);
    for (std::size_t i = 0, n = std::size_t(spec.width) * std::size_t(spec.height); i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const float x = raw[i * std::size_t(nc) + std::size_t(nc >= 3 ? c : 0)];
            out->rgb[i * 3 + std::size_t(c)] = encoded ? srgb_decode(x) : x;
        }
    return out;
}

std::atomic<unsigned> frames{0};

}  // namespace

struct DiffuseTextures::State {
    // A private system per frame: nothing a previous frame cached (a file
    // since changed) is seen again.
    OIIO::TextureSystem* ts = nullptr;
    std::vector<std::string> names;  // in the registry, removed with the frame
    ~State() {
        const std::lock_guard lock(registry_mutex);
        for (const std::string& n : names) registry.erase(n);
        if (ts) OIIO::TextureSystem::destroy(ts);
    }
};

DiffuseTextures::~DiffuseTextures() = default;

std::unique_ptr<DiffuseTextures> DiffuseTextures::make(const Scene& scene, const CameraFrame& camera) {
    bool any = false;
    for (const Material& m : scene.materials) any |= !m.diffuse_texture.empty();
    if (!any) return nullptr;
    std::unique_ptr<DiffuseTextures> t(new DiffuseTextures);
    t->camera_ = camera;
    t->stratum_ = 1.f / float(std::max(1L, std::lround(std::sqrt(double(scene.image.spp)))));
    t->state_ = std::make_unique<State>();
    State& s = *t->state_;
    s.ts = OIIO::TextureSystem::create(false);
    s.ts->attribute("automip", 1);
    s.ts->attribute("accept_untiled", 1);
    const unsigned frame = frames++;
    std::map<std::string, void*> by_path;  // one image for the materials that share a file
    t->entries_.resize(scene.materials.size());
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (m.diffuse_texture.empty()) continue;
        void*& handle = by_path[m.diffuse_texture];
        if (!handle) {
            const std::string name = "glanz-texture:" + std::to_string(frame) + ":" + std::to_string(s.names.size());
            {
                const std::lock_guard lock(registry_mutex);
                registry[name] = read_linear(m);
                s.names.push_back(name);
            }
            const OIIO::ustring uname(name);
            if (!s.ts->imagecache()->add_file(uname, make_memory_input, nullptr, true))
                throw InputError("material " + m.name + ": diffuse texture " + m.diffuse_texture + ": " + s.ts->geterror());
            handle = s.ts->get_texture_handle(uname);
            if (!handle || !s.ts->good(static_cast<OIIO::TextureSystem::TextureHandle*>(handle)))
                throw InputError("material " + m.name + ": diffuse texture " + m.diffuse_texture + ": " + s.ts->geterror());
        }
        t->entries_[i] = {handle, m.ambient == m.diffuse};
    }
    return t;
}

Color DiffuseTextures::lookup(int material, const Mesh& mesh, unsigned prim, float u, float v, const vec3& p,
                              const vec3& o, const vec3& d) const {
    const uvec3 tri = mesh.triangles[prim];
    const vec3 p0 = mesh.positions[tri.x], e1 = mesh.positions[tri.y] - p0, e2 = mesh.positions[tri.z] - p0;
    const vec2 t0 = mesh.uvs[tri.x], f1 = mesh.uvs[tri.y] - t0, f2 = mesh.uvs[tri.z] - t0;
    const vec2 uv = t0 + u * f1 + v * f2;
    // The ray differentials of one stratum in x and y (perspective rays
    // turn, orthographic ones move), met with the triangle's plane, then
    // written in the edges: dp = a·e1 + b·e2 gives duv = a·f1 + b·f2.
    const vec3 ng = glm::cross(e1, e2);
    const float g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const float det = g11 * g22 - g12 * g12;
    const CameraFrame& c = camera_;
    const vec3 step[2] = {(c.ndc_x * c.half_w * stratum_) * c.right, -(c.ndc_y * c.half_h * stratum_) * c.up};
    const bool perspective = c.type == CameraType::perspective;
    vec2 duv[2];
    for (int k = 0; k < 2; ++k) {
        const vec3 o2 = perspective ? o : o + step[k], d2 = perspective ? d + step[k] : d;
        const float t = glm::dot(ng, p - o2) / glm::dot(ng, d2);
        const vec3 dp = o2 + t * d2 - p;
        const float a = (g22 * glm::dot(e1, dp) - g12 * glm::dot(e2, dp)) / det;
        const float b = (g11 * glm::dot(e2, dp) - g12 * glm::dot(e1, dp)) / det;
        duv[k] = a * f1 + b * f2;
        // A ray along the plane or a sliver: no usable footprint, the
        // finest level then.
        if (!(std::isfinite(duv[k].x) && std::isfinite(duv[k].y))) duv[k] = vec2(0.f);
    }
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    // Bilinear within a level, so that a magnified texel's centre shows
    // the texel itself (the default smart bicubic would blur it).
    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
    OIIO::TextureSystem* ts = state_->ts;
    float rgb[3] = {0, 0, 0};
    // The image's row 0 is its top, t = 0; texture coordinates have v = 0
    // at the bottom (docs/conventions.md), hence t = 1 − v.
    ts->texture(static_cast<OIIO::TextureSystem::TextureHandle*>(entries_[std::size_t(material)].handle),
                ts->get_perthread_info(), opt, uv.x, 1.f - uv.y, duv[0].x, -duv[0].y, duv[1].x, -duv[1].y, 3, rgb);
    return {rgb[0], rgb[1], rgb[2]};
}

}  // namespace glanz
