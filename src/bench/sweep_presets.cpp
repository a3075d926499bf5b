// The default sweep's scenes, one preset per regime the bench is there to show, and the stress
// scenes.
#include <cstdint>

#include "bench/sweep.h"

namespace bench {
namespace {

using render::Method;

ScenePreset default_scene_preset(bool quick) {
    ScenePreset p;
    p.name = "default";
    p.scene_label = "<default scene>";
    p.methods = {Method::flat,           Method::gouraud,  Method::forward_phong,
                 Method::deferred_naive, Method::deferred, Method::deferred_tree};
    p.precision_study = true;
    if (quick) {
        p.lights = {16, 64};
        p.tessellation = {6, 24};
        p.cutoffs = {0.0, 0.01};
        p.width = 96, p.height = 54;
    } else {
        // At 320x180 a sphere spans 40 pixels: per-vertex shading loses little here.
        p.lights = {16, 256, 1024};
        p.tessellation = {8, 16, 32};
        p.cutoffs = {0.0, 0.001, 0.01};
    }
    return p;
}

// Short ranges over a wide floor: the regime where tiled culling and the light tree pay.
ScenePreset many_lights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "many_lights";
    p.scene_file = assets + "/many_lights.json";
    p.scene_label = "assets/many_lights.json";
    p.methods = {Method::gouraud, Method::deferred_naive, Method::deferred, Method::deferred_tree};
    // Lights of a short reach: each tile lists tens of the thousands. Without one, the
    // inverse-square tails of thousands of lights add up to most of the light, and no cutoff short
    // enough to pay comes near the exact image (measured: FLIP 0.29 at cutoff 0.003).
    p.light_range = 6.0;
    p.cutoffs = {0.0};  // a light's own range wins over the cutoff's
    if (quick) {
        p.lights = {64};
        p.tessellation = {6};
        p.tree_errors = {0.05};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {1024, 4096};
        p.tessellation = {16};
        p.tree_errors = {0.01, 0.05, 0.2};
        p.width = 480, p.height = 270;
    }
    return p;
}

// The same floor and lights at full reach, no range and no cutoff: what the light tree is for,
// where every light contributes everywhere and deferred's culling has nothing to cull. The tree at
// several E, each against the exact image (deferred-naive) for its measured error and its proven
// bound.
ScenePreset many_lights_full_reach_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "many_lights_full_reach";
    p.scene_file = assets + "/many_lights.json";
    p.scene_label = "assets/many_lights.json";
    p.methods = {Method::deferred_naive, Method::deferred_tree};
    p.cutoffs = {0.0};
    if (quick) {
        p.lights = {64};
        p.tessellation = {6};
        p.tree_errors = {0.05, 1.0};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {4096};
        p.tessellation = {16};
        p.tree_errors = {0.05, 0.3, 1.0};
        p.width = 480, p.height = 270;
    }
    return p;
}

// The area-light study's room (assets/area_lights.json): two ceiling panels and a disc as oriented
// point lights, `lights` samples each, against the CPU model of the same samples. How many samples
// the area lights need, against their integrals, is `bench --scenes area`'s question.
ScenePreset area_lights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "area_lights";
    p.scene_file = assets + "/area_lights.json";
    p.scene_label = "assets/area_lights.json";
    p.methods = {Method::gouraud, Method::deferred_naive, Method::deferred, Method::deferred_tree};
    p.area_samples = true;
    p.cutoffs = {0.0};
    p.tree_errors = {0.05};
    if (quick) {
        p.lights = {4};
        p.tessellation = {8};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {64, 1024};
        p.tessellation = {16};
    }
    return p;
}

// Highlights of m = 200 to 800 on large spheres, whose triangles span many pixels: where Gouraud
// misses what no vertex samples.
ScenePreset narrow_highlights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "narrow_highlights";
    p.scene_file = assets + "/narrow_highlights.json";
    p.scene_label = "assets/narrow_highlights.json";
    p.methods = {Method::gouraud, Method::forward_phong, Method::deferred};
    p.cutoffs = {0.0};
    if (quick) {
        p.lights = {4};
        p.tessellation = {8};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {16, 64};
        p.tessellation = {8, 16, 32, 64};
        p.width = 480, p.height = 270;
    }
    return p;
}

// One stress scene: its own lights, the exact image's methods and the tree at the default E.
ScenePreset stress_preset(bool quick, const std::string& assets, const std::string& name) {
    ScenePreset p;
    p.name = "stress_" + name;
    p.scene_file = assets + "/stress/" + name + ".json";
    p.scene_label = "assets/stress/" + name + ".json";
    p.methods = {Method::deferred_naive, Method::deferred, Method::deferred_tree};
    p.own_lights = true;
    p.lights = {0};  // set_own_light_count: the scene's
    p.cutoffs = {0.0};
    p.tree_errors = {0.05};
    p.tessellation = {16};
    if (quick)
        p.width = 64, p.height = 36;
    else
        p.width = 640, p.height = 360;
    return p;
}

}  // namespace

std::vector<ScenePreset> stress_presets(bool quick, const std::string& assets_dir) {
    std::vector<ScenePreset> out;
    // Tight clusters of coloured lights among spread ones; a bright light just above a glossy
    // floor among 10 000 dim ones; intensities from 1e-3 to 1e3 and a line of lights; m = 1000
    // Phong and Blinn-Phong; spheres lit only from behind, without ambient light, in fog.
    for (const char* name :
         {"clusters", "near_light", "intensities_line", "glossy_phong", "glossy_blinn", "terminator_fog"})
        out.push_back(stress_preset(quick, assets_dir, name));
    return out;
}

void set_own_light_count(ScenePreset& p, const scene::Scene& scene) {
    if (!p.own_lights) return;
    std::uint64_t count = scene.point_lights.size();
    for (const scene::LightGenerator& g : scene.light_generators) count += std::uint64_t(g.count);
    p.lights = {int(count)};
}

SweepOptions default_sweep(bool quick, const std::string& assets_dir) {
    SweepOptions o;
    o.quick = quick;
    o.frames = quick ? 1 : 3;
    o.scenes = {default_scene_preset(quick), many_lights_preset(quick, assets_dir),
                many_lights_full_reach_preset(quick, assets_dir), narrow_highlights_preset(quick, assets_dir),
                area_lights_preset(quick, assets_dir)};
    return o;
}

}  // namespace bench
