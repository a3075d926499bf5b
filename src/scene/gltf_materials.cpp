// glTF materials (metallic-roughness onto Phong) and base-colour textures (sRGB to linear).
#include "scene/gltf_importer.h"

#include <algorithm>
#include <array>
#include <cstring>

namespace scene {

Material phong_material(glm::dvec3 base_color, double metallic, double roughness) {
    Material m;
    m.albedo = base_color * (1.0 - metallic);
    m.specular = glm::mix(glm::dvec3(0.04), base_color, metallic);
    m.shininess = shininess_from_roughness(roughness);
    return m;
}

double shininess_from_roughness(double roughness) {
    const double r = std::isnan(roughness) ? 1.0 : std::clamp(roughness, 0.0, 1.0);
    const double alpha = r * r;
    if (alpha == 0.0) return 10000.0;  // the limit of 2/alpha^2, without dividing by zero
    return std::clamp(2.0 / (alpha * alpha) - 2.0, 0.0, 10000.0);
}

}  // namespace scene

namespace scene::gltf {

namespace {

// The exact sRGB EOTF (IEC 61966-2-1), not a 2.2 gamma, so texels match what an sRGB sampler decodes.
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

}  // namespace

const MaterialImport& Importer::material_import(int index, const std::string& user) {
    if (auto it = materials_.find(index); it != materials_.end()) return it->second;
    MaterialImport m;
    if (index < 0) {  // glTF's default material: white, metallic 1, roughness 1 (a rough metal)
        m.material = phong_material(glm::dvec3(1.0), 1.0, 1.0);
        return materials_[index] = m;
    }
    if (std::size_t(index) >= model_.materials.size()) fail(user, indexed("materials", index) + " does not exist");
    const tinygltf::Material& mat = model_.materials[std::size_t(index)];
    const std::string element = indexed("materials", index);
    const tinygltf::PbrMetallicRoughness& pbr = mat.pbrMetallicRoughness;

    if (pbr.baseColorFactor.size() != 4 || !all_finite(pbr.baseColorFactor))
        fail(element, "pbrMetallicRoughness.baseColorFactor must be 4 finite numbers");
    const auto& base = pbr.baseColorFactor;
    if (!std::isfinite(pbr.roughnessFactor)) fail(element, "pbrMetallicRoughness.roughnessFactor is not finite");
    if (pbr.roughnessFactor < 0.0 || pbr.roughnessFactor > 1.0)
        warn(element, "roughnessFactor " + format_number(pbr.roughnessFactor) + " clamped to [0, 1]");
    if (!std::isfinite(pbr.metallicFactor)) fail(element, "pbrMetallicRoughness.metallicFactor is not finite");
    m.material = phong_material(glm::clamp(glm::dvec3(base[0], base[1], base[2]), 0.0, 1.0),
                                std::clamp(pbr.metallicFactor, 0.0, 1.0), pbr.roughnessFactor);

    // Emission: not drawn (the model has no emissive term), but a scene may light with it
    // (gltf_area_lights).
    if (!mat.emissiveFactor.empty()) {
        if (mat.emissiveFactor.size() != 3 || !all_finite(mat.emissiveFactor))
            fail(element, "emissiveFactor must be 3 finite numbers");
        double strength = 1.0;
        if (const auto ext = mat.extensions.find("KHR_materials_emissive_strength"); ext != mat.extensions.end()) {
            const tinygltf::Value& v = ext->second.Get("emissiveStrength");
            if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble()) || v.GetNumberAsDouble() < 0.0)
                fail(element, "KHR_materials_emissive_strength.emissiveStrength must be a finite number >= 0");
            strength = v.GetNumberAsDouble();
        }
        const auto& e = mat.emissiveFactor;
        m.material.emission = glm::clamp(glm::dvec3(e[0], e[1], e[2]), 0.0, 1.0) * strength;
        if (std::max({m.material.emission.x, m.material.emission.y, m.material.emission.z}) > 1e12)
            fail(element, "emissiveFactor x emissiveStrength must be <= 1e+12");
    }

    // Extras carry Phong parameters that the PBR model cannot express; they win.
    if (mat.extras.IsObject()) {
        if (mat.extras.Has("shininess")) {
            const tinygltf::Value& s = mat.extras.Get("shininess");
            // The same limit as scene files: s^m stays finite in float.
            if (!s.IsNumber() || !(s.GetNumberAsDouble() >= 0.0 && s.GetNumberAsDouble() <= 1e4))
                fail(element, "extras.shininess must be a number in [0, 10000]");
            m.material.shininess = s.GetNumberAsDouble();
        }
        if (mat.extras.Has("specular")) {
            const tinygltf::Value& s = mat.extras.Get("specular");
            bool ok = s.IsArray() && s.ArrayLen() == 3;
            for (int c = 0; ok && c < 3; ++c) {
                const tinygltf::Value& x = s.Get(c);
                ok = x.IsNumber() && x.GetNumberAsDouble() >= 0.0 && x.GetNumberAsDouble() <= 1.0;
                if (ok) m.material.specular[c] = x.GetNumberAsDouble();
            }
            if (!ok) fail(element, "extras.specular must be 3 numbers in [0, 1]");
        }
    }

    if (const int t = pbr.baseColorTexture.index; t >= 0) {
        if (std::size_t(t) >= model_.textures.size())
            fail(element, "baseColorTexture refers to " + indexed("textures", t) + ", which does not exist");
        const int source = model_.textures[std::size_t(t)].source;
        if (pbr.baseColorTexture.texCoord != 0) {
            warn(element, "baseColorTexture uses TEXCOORD_" + std::to_string(pbr.baseColorTexture.texCoord) +
                              "; only TEXCOORD_0 is imported, texture ignored");
        } else if (source < 0) {
            warn(indexed("textures", t), "has no source image (an extension format?); texture ignored");
        } else if (std::size_t(source) >= model_.images.size()) {
            fail(indexed("textures", t), "source refers to " + indexed("images", source) + ", which does not exist");
        } else {
            m.image = source;
        }
    }
    return materials_[index] = m;
}

int Importer::texture_for_image(int image_index) {
    if (auto it = textures_.find(image_index); it != textures_.end()) return it->second;
    const tinygltf::Image& image = model_.images[std::size_t(image_index)];
    const std::string element = indexed("images", image_index);
    if (image.image.empty()) fail(element, "has no pixels (a missing file, or data stb_image cannot decode)");
    const int comps = image.component;
    if (image.width < 1 || image.height < 1 || comps < 1 || comps > 4 || (image.bits != 8 && image.bits != 16))
        fail(element, "unsupported pixel layout (" + std::to_string(comps) + " channels of " + std::to_string(image.bits) +
                          " bits)");
    const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
    const std::size_t bytes = std::size_t(image.bits / 8);
    if (image.image.size() < texels * std::size_t(comps) * bytes)
        fail(element, "decoded pixel data is shorter than its size says");

    // 8-bit channels go through a table: 256 pow() calls instead of three per texel.
    static const std::array<float, 256> srgb8 = [] {
        std::array<float, 256> table{};
        for (int i = 0; i < 256; ++i) table[std::size_t(i)] = float(srgb_to_linear(i / 255.0));
        return table;
    }();
    const auto channel = [&](std::size_t texel, int c, bool srgb) -> float {
        const unsigned char* p = image.image.data() + (texel * std::size_t(comps) + std::size_t(c)) * bytes;
        if (bytes == 1) return srgb ? srgb8[*p] : float(*p / 255.0);
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return float(srgb ? srgb_to_linear(v / 65535.0) : v / 65535.0);
    };

    Texture tex;
    const bool file_uri = !image.uri.empty() && image.uri.rfind("data:", 0) != 0;
    tex.name = !image.name.empty() ? image.name : file_uri ? image.uri : element;
    tex.width = image.width;
    tex.height = image.height;
    tex.rgba.resize(texels * 4);
    const bool has_alpha = comps == 2 || comps == 4;
    const int colour_channels = has_alpha ? comps - 1 : comps;  // 1 (grey) or 3
    for (std::size_t t = 0; t < texels; ++t) {
        for (int c = 0; c < 3; ++c) tex.rgba[t * 4 + std::size_t(c)] = channel(t, colour_channels == 1 ? 0 : c, true);
        tex.rgba[t * 4 + 3] = has_alpha ? channel(t, comps - 1, false) : 1.0f;  // alpha is linear already
    }
    out_.textures.push_back(std::move(tex));
    return textures_[image_index] = int(out_.textures.size()) - 1;
}

}  // namespace scene::gltf
