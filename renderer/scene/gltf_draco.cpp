#include "scene/gltf_draco.h"

#include "core/error.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

namespace glanz {

namespace {

// The components glTF gives each attribute glanz reads.
int gltf_components(const std::string& name) { return name.rfind("TEXCOORD_", 0) == 0 ? 2 : 3; }

}  // namespace

DracoPrimitive decode_draco(const unsigned char* bytes, std::size_t size, const std::map<std::string, std::uint32_t>& attributes,
                            const std::string& texcoord, std::size_t max_points, std::size_t max_triangles,
                            const std::string& where) {
    auto fail = [&](const std::string& sub, const std::string& what) { throw InputError(where + sub + ": " + what); };
    draco::DecoderBuffer head;
    head.Init(reinterpret_cast<const char*>(bytes), size);
    const auto type = draco::Decoder::GetEncodedGeometryType(&head);
    if (!type.ok()) fail(".bufferView", "is not Draco data: " + type.status().error_msg_string());
    if (type.value() == draco::POINT_CLOUD) fail(".bufferView", "holds a Draco point cloud, not a triangle mesh");
    if (type.value() != draco::TRIANGULAR_MESH) fail(".bufferView", "holds no Draco triangle mesh");

    draco::DecoderBuffer buffer;
    buffer.Init(reinterpret_cast<const char*>(bytes), size);
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok()) fail(".bufferView", "Draco cannot decode it: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    if (!mesh) fail(".bufferView", "Draco decoded no mesh");

    DracoPrimitive out;
    out.points = mesh->num_points();
    const std::size_t faces = mesh->num_faces();
    if (out.points > max_points)
        fail("", "the Draco mesh has " + std::to_string(out.points) + " points, more than the limit of " + std::to_string(max_points));
    if (faces > max_triangles)
        fail("", "the Draco mesh has " + std::to_string(faces) + " faces, more than the limit of " + std::to_string(max_triangles));

    auto read = [&](const std::string& name, std::vector<float>& values) {
        const auto it = attributes.find(name);
        if (it == attributes.end()) return false;
        const std::string sub = ".attributes." + name;
        const draco::PointAttribute* a = mesh->GetAttributeByUniqueId(it->second);
        if (!a) fail(sub, "Draco attribute " + std::to_string(it->second) + " is not in the Draco data");
        const int comps = gltf_components(name);
        if (a->num_components() != comps)
            fail(sub, "the Draco attribute has " + std::to_string(int(a->num_components())) + " components; glTF's " + name +
                          " has " + std::to_string(comps));
        // Every point's value must lie inside the attribute's storage: the
        // mapping covers all points, and the storage all values.
        const std::size_t entries = a->size();
        if (!a->is_mapping_identity() && a->indices_map_size() < out.points)
            fail(sub, "the Draco attribute maps fewer points than the mesh has");
        if (a->buffer() == nullptr || a->byte_stride() <= 0 || a->byte_offset() < 0 ||
            (long double)a->byte_offset() + (long double)a->byte_stride() * (long double)entries > (long double)a->buffer()->data_size())
            fail(sub, "the Draco attribute's values lie outside its storage");
        values.resize(out.points * std::size_t(comps));
        for (std::size_t p = 0; p < out.points; ++p) {
            const draco::AttributeValueIndex v = a->mapped_index(draco::PointIndex(std::uint32_t(p)));
            if (v.value() >= entries) fail(sub, "point " + std::to_string(p) + " has no value in the Draco attribute");
            if (!a->ConvertValue<float>(v, std::int8_t(comps), &values[p * std::size_t(comps)]))
                fail(sub, "the value of point " + std::to_string(p) + " does not convert to float");
        }
        return true;
    };
    if (!read("POSITION", out.positions)) fail(".attributes", "has no POSITION");
    read("NORMAL", out.normals);
    if (!texcoord.empty()) read(texcoord, out.texcoords);

    out.indices.resize(faces * 3);
    for (std::size_t f = 0; f < faces; ++f) {
        const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(std::uint32_t(f)));
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t i = face[std::size_t(c)].value();
            if (i >= out.points)
                fail("", "face " + std::to_string(f) + " of the Draco mesh refers to point " + std::to_string(i) + " of " +
                             std::to_string(out.points));
            out.indices[3 * f + std::size_t(c)] = i;
        }
    }
    return out;
}

}  // namespace glanz
