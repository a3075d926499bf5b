#include "render/reports.h"

#include <algorithm>

#include "scene/camera.h"
#include "shared.h"

namespace render {
namespace {

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

nlohmann::json mat(const glm::dmat4& m) {
    nlohmann::json rows = nlohmann::json::array();  // row-major, as people read matrices
    for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return rows;
}

const char* attenuation_name(scene::AttenuationModel m) {
    switch (m) {
        case scene::AttenuationModel::none: return "none";
        case scene::AttenuationModel::inverse_square: return "inverse-square";
        case scene::AttenuationModel::polynomial: return "polynomial";
    }
    return "none";
}

const char* motion_name(scene::MotionKind m) {
    switch (m) {
        case scene::MotionKind::none: return "none";
        case scene::MotionKind::drift: return "drift";
        case scene::MotionKind::orbit: return "orbit";
    }
    return "none";
}

}  // namespace

nlohmann::json scene_report(const scene::PreparedScene& prepared, std::optional<double> exposure) {
    const scene::Scene& s = prepared.scene();
    nlohmann::json j;
    j["source"] = s.source;
    j["image"] = {{"width", s.width}, {"height", s.height}};
    if (const std::optional<double> e = exposure ? exposure : s.exposure) j["image"]["exposure"] = *e;
    j["time"] = s.time;
    j["camera"] = {{"position", vec(s.camera.position)},
                   {"target", vec(s.camera.target)},
                   {"up", vec(s.camera.up)},
                   {"fov_y", s.camera.fov_y_deg},
                   {"near", s.camera.near_plane},
                   {"far", s.camera.far_plane},
                   {"size", {s.width, s.height}},
                   {"view_matrix", mat(scene::view_matrix(s.camera))},
                   {"projection_matrix", mat(scene::projection_matrix(s.camera, s.width, s.height))}};
    j["shading"] = {{"specular", s.shading.specular == scene::SpecularModel::phong ? "phong" : "blinn-phong"},
                    {"alpha", s.shading.alpha},
                    {"beta", s.shading.beta},
                    {"gamma", s.shading.gamma},
                    {"ambient", vec(s.shading.ambient)}};
    j["attenuation"] = {{"model", attenuation_name(s.attenuation.model)},
                        {"kc", s.attenuation.kc},
                        {"kl", s.attenuation.kl},
                        {"kq", s.attenuation.kq},
                        {"cutoff", s.attenuation.cutoff},
                        {"tree_error", s.tree_error},
                        {"tree_min_lights", s.tree_min_lights}};
    j["fog"] = {{"enabled", s.fog.enabled}, {"start", s.fog.start}, {"end", s.fog.end}, {"color", vec(s.fog.color)}};
    j["background"] = vec(s.background);
    nlohmann::json objects = nlohmann::json::array();
    for (const scene::Object& o : s.objects) {
        const char* type = o.kind == scene::MeshKind::sphere  ? "sphere"
                           : o.kind == scene::MeshKind::plane ? "plane"
                                                              : "triangles";
        nlohmann::json obj = {{"name", o.name},
                              {"type", type},
                              {"tessellation", o.tessellation},
                              {"translation", vec(o.translation)},
                              {"rotation", vec(o.rotation_deg)},
                              {"scale", vec(o.scale)},
                              {"material",
                               {{"albedo", vec(o.material.albedo)},
                                {"specular", vec(o.material.specular)},
                                {"shininess", o.material.shininess}}}};
        if (o.kind == scene::MeshKind::sphere) obj["radius"] = o.radius;
        if (o.kind == scene::MeshKind::plane) obj["size"] = o.size;
        if (o.mesh) obj["triangles"] = o.mesh->indices.size() / 3;
        if (o.albedo_texture >= 0) obj["albedo_texture"] = o.albedo_texture;
        objects.push_back(obj);
    }
    j["objects"] = objects;
    nlohmann::json lights = nlohmann::json::array();
    for (const scene::PointLight& l : s.point_lights)
        if (!l.generated) {
            nlohmann::json light = {{"type", "point"},
                                    {"position", vec(l.position)},
                                    {"color", vec(l.color)},
                                    {"range", l.range ? nlohmann::json(*l.range) : nlohmann::json(nullptr)}};
            if (l.normal) light["normal"] = vec(*l.normal);
            lights.push_back(light);
        }
    for (const scene::DirectionalLight& l : s.directional_lights)
        lights.push_back(
            {{"type", "directional"}, {"direction", vec(l.direction)}, {"color", vec(l.color)}, {"range", nullptr}});
    j["lights"] = lights;
    nlohmann::json generators = nlohmann::json::array();
    for (const scene::LightGenerator& g : prepared.generators())
        generators.push_back({{"count", g.count},
                              {"seed", g.seed},
                              {"bounds", {{"min", vec(g.bounds_min)}, {"max", vec(g.bounds_max)}}},
                              {"color_min", vec(g.color_min)},
                              {"color_max", vec(g.color_max)},
                              {"intensity_min", g.intensity_min},
                              {"intensity_max", g.intensity_max},
                              {"motion", {{"type", motion_name(g.motion.kind)}, {"speed", g.motion.speed}}}});
    j["light_generators"] = generators;
    nlohmann::json area_lights = nlohmann::json::array();
    for (const scene::AreaLight& a : prepared.area_lights()) {
        const char* shape = a.shape == scene::AreaShape::quad     ? "quad"
                            : a.shape == scene::AreaShape::disc   ? "disc"
                            : a.shape == scene::AreaShape::sphere ? "sphere"
                                                                  : "triangle";
        nlohmann::json light = {{"type", shape}, {"color", vec(a.radiance)}, {"samples", a.samples}, {"seed", a.seed}};
        if (a.shape == scene::AreaShape::triangle)
            light["vertices"] = {vec(a.center), vec(a.center + a.u), vec(a.center + a.v)};
        else
            light["center"] = vec(a.center);
        if (a.shape == scene::AreaShape::quad) light["u"] = vec(a.u), light["v"] = vec(a.v);
        if (a.shape == scene::AreaShape::disc) light["normal"] = vec(a.normal);
        if (a.shape == scene::AreaShape::disc || a.shape == scene::AreaShape::sphere) light["radius"] = a.radius;
        area_lights.push_back(light);
    }
    j["area_lights"] = area_lights;
    nlohmann::json textures = nlohmann::json::array();
    for (const scene::Texture& t : s.textures)
        textures.push_back({{"name", t.name}, {"width", t.width}, {"height", t.height}});
    j["textures"] = textures;
    j["warnings"] = s.warnings;
    return j;
}

nlohmann::json timings_report(const Frame& frame, const RunInfo& run, double png_exposure, const SampledCheck* sampled) {
    nlohmann::json passes = nlohmann::json::object(), detail = nlohmann::json::array();
    for (const PassTime& p : frame.passes) {
        passes[p.name] = p.median_ms;
        detail.push_back({{"name", p.name}, {"median_ms", p.median_ms}, {"min_ms", p.min_ms}, {"max_ms", p.max_ms}});
    }
    nlohmann::json j = {{"device", run.device},
                        {"driver", run.driver},
                        {"method", method_name(frame.method)},
                        {"width", frame.width},
                        {"height", frame.height},
                        {"lights", frame.light_count},
                        {"frames", frame.frames},
                        {"png_exposure", png_exposure},
                        {"passes_ms", passes},
                        {"total_ms", frame.total.median_ms},
                        {"passes", detail},
                        {"gbuffer_bytes_per_pixel", frame.gbuffer_bytes_per_pixel},
                        {"gbuffer_precision", frame.gbuffer_fp16 ? "fp16" : "fp32"},
                        {"gbuffer_requested", frame.gbuffer_fp16_requested ? "fp16" : "fp32"},
                        {"gbuffer_fallback", frame.gbuffer_fallback.empty() ? nlohmann::json(nullptr)
                                                                            : nlohmann::json(frame.gbuffer_fallback)}};
    j["lights_below_cutoff"] = frame.lights_below_cutoff;
    // The host's build at upload (and where moved lights could not be refitted on the GPU): not a GPU
    // pass, so not in passes_ms, where light_tree_build is the GPU's refit.
    if (frame.method == Method::deferred_tree)
        j["light_tree_host_build"] = {{"median_ms", frame.light_tree_host_build.median_ms},
                                      {"min_ms", frame.light_tree_host_build.min_ms},
                                      {"max_ms", frame.light_tree_host_build.max_ms}};

    if (sampled) {
        nlohmann::json c = {{"pixels_requested", sampled->requested},
                            {"pixels_compared", sampled->compared},
                            {"max_relative", sampled->max_relative},
                            {"mean_relative", sampled->mean_relative},
                            {"reference_ms", sampled->ms}};
        if (frame.method == Method::deferred_tree) {
            c["max_error_bound"] = sampled->max_bound;
            c["pixels_over_bound"] = sampled->over_bound;
            c["rounding_allowance"] = sampled->rounding_allowance;
        }
        j["sampled_reference"] = c;
    }
    j["specialised"] = frame.specialised;
    const bool lighting_pass =
        std::any_of(frame.passes.begin(), frame.passes.end(), [](const PassTime& p) { return p.name == "lighting"; });
    if (lighting_pass) {  // the compute lighting's counters
        const LightingStats& st = frame.stats;
        j["covered_pixels"] = st.covered_pixels;
        j["light_pixel_evaluations"] = st.evaluated;
        j["light_pixel_pairs_in_range"] = st.in_range;
        j["culling_efficiency"] = st.evaluated ? double(st.in_range) / double(st.evaluated) : 1.0;
        j["tiles"] = {{"size", TILE_SIZE},
                      {"count", st.tiles},
                      {"covered", st.covered_tiles},
                      {"mean_lights", st.mean_lights_per_tile},
                      {"max_lights", st.max_lights_per_tile},
                      {"coarse_size", TILE_SIZE * COARSE_TILE_TILES},
                      {"coarse_capacity", st.coarse_capacity},
                      {"coarse_overflow", st.coarse_overflow_tiles},
                      {"coarse_list_fallback", st.coarse_list_tiles},
                      {"pool_entries", st.pool_entries},
                      {"pool_used", st.pool_used},
                      {"overflow", st.overflow_tiles},
                      {"own_cut", st.own_cut_tiles},
                      {"continued", st.continued_tiles}};
        j["all_lights_pixels"] = st.all_lights_pixels;
        if (frame.method == Method::deferred_tree) {
            // Fallen back to the culled lists (render/tree_fallback.h), it cut nothing: no cut to report.
            const bool cut = frame.tree_fallback.empty();
            const auto if_cut = [&](auto value) { return cut ? nlohmann::json(value) : nlohmann::json(nullptr); };
            j["light_tree"] = {
                {"fallback", cut ? nlohmann::json(nullptr) : nlohmann::json(frame.tree_fallback)},
                {"error_bound_max", st.error_bound_max},
                {"error_bound_mean", st.error_bound_mean},
                {"tile_cut_mean", if_cut(st.mean_lights_per_tile)},
                {"tile_cut_max", if_cut(st.max_lights_per_tile)},
                {"own_cut_pixels", st.own_cut_pixels},
                {"own_cut_visits_mean", st.own_cut_pixels ? double(st.own_cut_visits) / double(st.own_cut_pixels) : 0.0},
                {"all_lights_pixels", st.all_lights_pixels}};
        }
    }
    if (frame.area_integrals) j["area_lights"] = {{"as", "integrals"}, {"integral_error_max", frame.area_error}};
    if (run.validated) j["validation"] = {{"errors", run.validation_errors}, {"warnings", run.validation_warnings}};
    return j;
}

}  // namespace render
