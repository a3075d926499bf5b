// glTF byte ranges and accessors: bufferViews inside their buffers, accessors of the formats
// the spec allows, decoded to doubles with normalisation and sparse substitution.
#include "scene/gltf_importer.h"

#include <bit>
#include <cstring>
#include <string>

#include "scene/saturating.h"

namespace scene::gltf {

namespace {

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian and are read as they are");

// Accessors without a bufferView allocate `count` zeros: cap it so a hostile count cannot exhaust memory.
constexpr std::size_t max_unbacked_elements = std::size_t(1) << 26;

// Bytes that `count` elements of `element_size`, `stride` apart, starting at `offset`, reach to.
std::uint64_t span_end(std::uint64_t offset, std::uint64_t stride, std::uint64_t count, std::uint64_t element_size) {
    if (count == 0) return offset;
    return add_sat(add_sat(offset, mul_sat(stride, count - 1)), element_size);
}

const char* semantic_name(Semantic s) {
    switch (s) {
        case Semantic::position: return "POSITION";
        case Semantic::normal: return "NORMAL";
        case Semantic::texcoord: return "TEXCOORD_0";
        case Semantic::indices: return "indices";
    }
    return "?";
}

std::size_t component_bytes(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // not a glTF 2.0 component type
    }
}

std::string component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "componentType " + std::to_string(component_type);
    }
}

std::string type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "type " + std::to_string(type);
    }
}

// The formats glTF 2.0 allows for the attributes read here (core spec 3.7.2.1).
bool format_allowed(Semantic s, const tinygltf::Accessor& a) {
    const int c = a.componentType;
    switch (s) {
        case Semantic::position:
        case Semantic::normal: return a.type == TINYGLTF_TYPE_VEC3 && c == TINYGLTF_COMPONENT_TYPE_FLOAT;
        case Semantic::texcoord:
            return a.type == TINYGLTF_TYPE_VEC2 &&
                   (c == TINYGLTF_COMPONENT_TYPE_FLOAT || (a.normalized && (c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                                            c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)));
        case Semantic::indices:
            return a.type == TINYGLTF_TYPE_SCALAR && !a.normalized &&
                   (c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                    c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    }
    return false;
}

const char* format_rule(Semantic s) {
    switch (s) {
        case Semantic::position:
        case Semantic::normal: return "VEC3 of FLOAT";
        case Semantic::texcoord: return "VEC2 of FLOAT or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT";
        case Semantic::indices: return "SCALAR of UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT";
    }
    return "?";
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices: never read here
    }
}

// One component, with glTF's normalisation (spec 3.11): unsigned c / max, signed max(c / max, -1).
double read_component(const unsigned char* p, int component_type, bool normalized) {
    auto load = [p]<typename T>(T) {
        T v;
        std::memcpy(&v, p, sizeof v);
        return v;
    };
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const double v = load(std::int8_t{});
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const double v = load(std::uint8_t{});
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const double v = load(std::int16_t{});
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const double v = load(std::uint16_t{});
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            const double v = load(std::uint32_t{});
            return normalized ? v / 4294967295.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return load(float{});
    }
    return 0.0;  // unreachable: component types are checked before reading
}

}  // namespace

// A bufferView, checked to lie inside its buffer.
const tinygltf::BufferView& Importer::checked_view(int view_index, const std::string& user) const {
    if (view_index < 0 || std::size_t(view_index) >= model_.bufferViews.size())
        fail(user, indexed("bufferViews", view_index) + " does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[std::size_t(view_index)];
    const std::string element = indexed("bufferViews", view_index);
    if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
        fail(element, indexed("buffers", view.buffer) + " does not exist");
    const std::size_t size = model_.buffers[std::size_t(view.buffer)].data.size();
    const std::uint64_t needs = add_sat(view.byteOffset, view.byteLength);
    if (needs > size)
        fail(element, "overruns " + indexed("buffers", view.buffer) + " (needs " + std::to_string(needs) + " bytes, has " +
                          std::to_string(size) + ")");
    return view;
}

// The first byte of `count` elements `stride` apart at `offset` in a bufferView, once the whole
// range is known to lie inside the view (and the view inside its buffer).
const unsigned char* Importer::view_bytes(int view_index, std::uint64_t offset, std::uint64_t stride, std::uint64_t count,
                                          std::uint64_t element_size, const std::string& user) const {
    const tinygltf::BufferView& view = checked_view(view_index, user);
    const std::uint64_t needs = span_end(offset, stride, count, element_size);
    if (needs > view.byteLength)
        fail(user, "overruns " + indexed("bufferViews", view_index) + " (needs " + std::to_string(needs) + " bytes, has " +
                       std::to_string(view.byteLength) + ")");
    return model_.buffers[std::size_t(view.buffer)].data.data() + view.byteOffset + offset;
}

// Reads an accessor used as `semantic` by `user` (e.g. "meshes[0].primitives[1]").
AccessorValues Importer::read_accessor(int index, Semantic semantic, const std::string& user) const {
    if (index < 0 || std::size_t(index) >= model_.accessors.size())
        fail(user,
             std::string(semantic_name(semantic)) + " refers to " + indexed("accessors", index) + ", which does not exist");
    const tinygltf::Accessor& a = model_.accessors[std::size_t(index)];
    const std::string name = indexed("accessors", index);
    if (!format_allowed(semantic, a))
        fail(name, std::string(semantic_name(semantic)) + " must be " + format_rule(semantic) + ", not " +
                       type_name(a.type) + " of " + (a.normalized ? "normalized " : "") + component_name(a.componentType));

    // Decoded to doubles, then copied into the mesh: a count the file need not back with bytes
    // (no bufferView) or a large buffer of floats grows several times over.
    const std::uint64_t decoded = mul_sat(mul_sat(a.count, std::uint64_t(component_count(a.type))), 2 * sizeof(double));
    if (decoded > budget_.bytes)
        fail(name, "count " + std::to_string(a.count) + " would take about " + format_bytes(decoded) +
                       " decoded, more than " + describe(budget_));

    AccessorValues out;
    out.count = a.count;
    out.components = component_count(a.type);
    const std::size_t component_size = component_bytes(a.componentType);
    const std::size_t element_size = component_size * std::size_t(out.components);

    if (a.bufferView >= 0) {
        const tinygltf::BufferView& view = checked_view(a.bufferView, name);
        if (view.byteStride != 0 && (view.byteStride < element_size || view.byteStride > 252))
            fail(indexed("bufferViews", a.bufferView), "byteStride " + std::to_string(view.byteStride) + " does not fit " +
                                                           name + " (elements of " + std::to_string(element_size) +
                                                           " bytes; at most 252)");
        const std::size_t stride = view.byteStride != 0 ? view.byteStride : element_size;
        const unsigned char* base = view_bytes(a.bufferView, a.byteOffset, stride, a.count, element_size, name);
        out.values.resize(a.count * std::size_t(out.components));
        for (std::size_t e = 0; e < a.count; ++e)
            for (int c = 0; c < out.components; ++c)
                out.values[e * std::size_t(out.components) + std::size_t(c)] =
                    read_component(base + e * stride + std::size_t(c) * component_size, a.componentType, a.normalized);
    } else {
        // No bufferView: zeros (spec 3.6.2.3), normally with a sparse substitution on top.
        if (a.count > max_unbacked_elements)
            fail(name, "count " + std::to_string(a.count) + " is too large for an accessor without a bufferView");
        out.values.assign(a.count * std::size_t(out.components), 0.0);
    }
    if (a.sparse.isSparse) apply_sparse(a, name, component_size, element_size, out);
    return out;
}

void Importer::apply_sparse(const tinygltf::Accessor& a, const std::string& name, std::size_t component_size,
                            std::size_t element_size, AccessorValues& out) const {
    const auto& sparse = a.sparse;
    if (sparse.count < 1 || std::size_t(sparse.count) > a.count)
        fail(name,
             "sparse.count " + std::to_string(sparse.count) + " is not in [1, count = " + std::to_string(a.count) + "]");
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        fail(name, "sparse.indices.componentType must be UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT, not " +
                       component_name(index_type));
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) fail(name, "a sparse byteOffset is negative");
    const std::size_t n = std::size_t(sparse.count);
    const std::size_t index_size = component_bytes(index_type);
    const unsigned char* indices = view_bytes(sparse.indices.bufferView, std::uint64_t(sparse.indices.byteOffset),
                                              index_size, n, index_size, name + ".sparse.indices");
    const unsigned char* values = view_bytes(sparse.values.bufferView, std::uint64_t(sparse.values.byteOffset),
                                             element_size, n, element_size, name + ".sparse.values");
    for (std::size_t k = 0; k < n; ++k) {
        const auto target = static_cast<std::uint64_t>(read_component(indices + k * index_size, index_type, false));
        if (target >= a.count)
            fail(name, "sparse.indices[" + std::to_string(k) + "] is " + std::to_string(target) + ", beyond count " +
                           std::to_string(a.count));
        for (int c = 0; c < out.components; ++c)
            out.values[target * std::size_t(out.components) + std::size_t(c)] =
                read_component(values + k * element_size + std::size_t(c) * component_size, a.componentType, a.normalized);
    }
}

void Importer::check_count(const AccessorValues& values, std::size_t vertex_count, const char* name, int accessor,
                           const std::string& where) const {
    if (values.count != vertex_count)
        fail(where, std::string(name) + " (" + indexed("accessors", accessor) + ") has " + std::to_string(values.count) +
                        " elements, POSITION has " + std::to_string(vertex_count));
}

}  // namespace scene::gltf
