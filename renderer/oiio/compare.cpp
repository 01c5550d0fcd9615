#include "oiio/oiio.h"

#include "core/error.h"
#include "oiio/image_file.h"
#include "render/compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <cstdio>

namespace glanz::oiio {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

// Read as float: 8-bit files become [0, 1], as a rasterizer's framebuffer.
// Through ImageInput, not ImageBuf's shared cache, which would keep serving
// a file's earlier contents to a process that compares it twice.
OIIO::ImageBuf read(const std::filesystem::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        const std::string why = OIIO::geterror();
        throw InputError(file.string() + ": cannot read the image" + (why.empty() ? "" : ": " + why));
    }
    OIIO::ImageSpec spec = in->spec();
    spec.set_format(OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf.localpixels()))
        throw InputError(file.string() + ": cannot read the image: " + in->geterror());
    return buf;
}

// sRGB-encoded (8- and 16-bit PNG, JPEG) or linear (EXR, float TIFF), as
// OpenImageIO's reader reports it.
bool srgb_encoded(const OIIO::ImageBuf& buf) {
    return OIIO::Strutil::iequals(buf.spec().get_string_attribute("oiio:ColorSpace"), "sRGB");
}

// The colour channels both images have, as indices into each.
struct Channels {
    std::vector<std::string> names;
    std::vector<int> in_a, in_b;
};

Channels colour_channels(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const CompareOptions& o) {
    Channels c;
    for (const char* name : {"R", "G", "B", "A"}) {
        const int ia = a.spec().channelindex(name), ib = b.spec().channelindex(name);
        if (std::string(name) != "A" && (ia < 0 || ib < 0))
            throw InputError((ia < 0 ? o.a : o.b).string() + ": has no " + name + " channel to compare");
        if (ia < 0 || ib < 0) continue;
        c.names.push_back(name);
        c.in_a.push_back(ia);
        c.in_b.push_back(ib);
    }
    return c;
}

// 1 where a pixel is compared, 0 within `k` pixels of a change of object id:
// the object layer's maximum and minimum over the (2k+1)² window differ there.
OIIO::ImageBuf compared_mask(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b, const CompareOptions& o) {
    OIIO::ImageBuf source;
    std::filesystem::path from = o.edges_from;
    if (!from.empty()) source = read(from);
    else if (a.spec().channelindex("object.id") >= 0) source = a, from = o.a;
    else if (b.spec().channelindex("object.id") >= 0) source = b, from = o.b;
    else
        throw InputError("--edges: neither " + o.a.string() + " nor " + o.b.string() +
                         " has an object layer (render an EXR with \"aovs\": [\"object\"], or name one with --edges-from)");
    const int id = source.spec().channelindex("object.id");
    if (id < 0) throw InputError(from.string() + ": has no object layer (object.id) for --edges");
    if (source.spec().width != a.spec().width || source.spec().height != a.spec().height)
        throw InputError(from.string() + ": the object layer is " + std::to_string(source.spec().width) + "x" +
                         std::to_string(source.spec().height) + ", the images " + std::to_string(a.spec().width) +
                         "x" + std::to_string(a.spec().height));
    const OIIO::ImageBuf ids = IBA::channels(source, 1, {id});
    const int window = 2 * o.edge_pixels + 1;
    const OIIO::ImageBuf hi = IBA::dilate(ids, window, window), lo = IBA::erode(ids, window, window);
    // |hi − lo| is 0 away from edges; compare_images counts the others.
    const OIIO::ImageBuf spread = IBA::absdiff(hi, lo);
    OIIO::ImageBuf mask(OIIO::ImageSpec(a.spec().width, a.spec().height, 1, OIIO::TypeDesc::FLOAT));
    for (OIIO::ImageBuf::Iterator<float> p(mask); !p.done(); ++p)
        p[0] = spread.getchannel(p.x(), p.y(), 0, 0) == 0.f ? 1.f : 0.f;
    return mask;
}

}  // namespace

CompareReport compare(const CompareOptions& o, std::vector<unsigned char>* difference) {
    const OIIO::ImageBuf a = read(o.a), b = read(o.b);
    const int w = a.spec().width, h = a.spec().height;
    if (w != b.spec().width || h != b.spec().height)
        throw InputError(o.a.string() + " is " + std::to_string(w) + "x" + std::to_string(h) + ", " + o.b.string() +
                         " is " + std::to_string(b.spec().width) + "x" + std::to_string(b.spec().height));
    if (srgb_encoded(a) != srgb_encoded(b))
        throw InputError((srgb_encoded(a) ? o.a : o.b).string() + " is sRGB-encoded and " +
                         (srgb_encoded(a) ? o.b : o.a).string() +
                         " linear: compare images of one encoding (EXR against EXR, PNG against a PNG of the same output.encoding)");
    const Channels c = colour_channels(a, b, o);
    const int n = int(c.names.size());
    const OIIO::ImageBuf ca = IBA::channels(a, n, c.in_a), cb = IBA::channels(b, n, c.in_b);

    OIIO::ImageBuf diff = IBA::absdiff(ca, cb);
    CompareReport r;
    r.width = w;
    r.height = h;
    r.compared = (long long)w * h;
    if (o.edge_pixels > 0) {
        const OIIO::ImageBuf mask = compared_mask(a, b, o);
        OIIO::ImageBuf wide = IBA::channels(mask, n, std::vector<int>(std::size_t(n), 0));
        diff = IBA::mul(diff, wide);
        const auto stats = IBA::computePixelStats(mask);
        r.compared = (long long)std::llround(stats.sum[0]);
        r.masked = (long long)w * h - r.compared;
    }
    if (diff.has_error()) throw std::runtime_error("compare: " + diff.geterror());
    // NaN or Inf differences count as beyond any tolerance: NaN compares false.
    const auto stats = IBA::computePixelStats(diff);
    for (int k = 0; k < n; ++k) {
        ChannelError e;
        e.name = c.names[std::size_t(k)];
        if (r.compared > 0) {
            e.max = stats.max[std::size_t(k)];
            e.mean = stats.sum[std::size_t(k)] / double(r.compared);
            e.rmse = std::sqrt(stats.sum2[std::size_t(k)] / double(r.compared));
        }
        if (stats.nancount[std::size_t(k)] + stats.infcount[std::size_t(k)] > 0) e.max = e.mean = e.rmse = INFINITY;
        r.channels.push_back(e);
    }
    // The pixels beyond the tolerance: against a zero image, ImageBufAlgo
    // counts each pixel once, whatever channel exceeds it.
    OIIO::ImageBuf zero(diff.spec());
    IBA::zero(zero);
    const auto cmp = IBA::compare(diff, zero, float(o.tolerance), float(o.tolerance));
    r.outside = (long long)cmp.nfail;
    for (OIIO::ImageBuf::ConstIterator<float> p(diff); !p.done(); ++p)
        for (int k = 0; k < n; ++k)
            if (std::isnan(p[k])) {
                ++r.outside;  // NaN exceeds nothing in compare(); Inf it counts
                break;
            }
    if (o.fail_percent)
        r.failed = r.compared > 0 && 100.0 * double(r.outside) / double(r.compared) > *o.fail_percent;

    if (!o.difference.empty() && difference) {
        OIIO::ImageSpec spec = diff.spec();
        spec.channelnames = c.names;
        spec.attribute("Software", "glanz compare");
        const bool eight_bit = o.difference.extension() != ".exr";
        if (eight_bit) {
            // Differences of sRGB-encoded images, as 8-bit steps.
            spec.set_format(OIIO::TypeDesc::UINT8);
            spec.attribute("oiio:ColorSpace", srgb_encoded(a) ? "sRGB" : "Linear");
        }
        std::vector<float> px(std::size_t(w) * h * n);
        diff.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, px.data());
        if (eight_bit) {
            std::vector<unsigned char> bytes(px.size());
            for (std::size_t i = 0; i < px.size(); ++i)
                bytes[i] = std::isfinite(px[i]) ? (unsigned char)std::lround(255.0 * std::min(px[i], 1.f)) : 255;
            *difference = encode_image(o.difference, spec, OIIO::TypeDesc::UINT8, bytes.data());
        } else {
            *difference = encode_image(o.difference, spec, OIIO::TypeDesc::FLOAT, px.data());
        }
    }
    return r;
}

}  // namespace glanz::oiio
