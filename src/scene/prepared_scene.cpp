#include "scene/prepared_scene.h"

#include "scene/area_lights.h"
#include "scene/lights.h"

namespace scene {

PreparedScene prepare(Scene scene) {
    quantize_normals(scene);
    std::vector<LightGenerator> generators = scene.light_generators;
    std::vector<AreaLight> area_lights = scene.area_lights;
    expand_light_generators(scene);
    expand_area_lights(scene);
    const int removed = assign_light_ranges(scene);
    return PreparedScene(std::move(scene), removed, std::move(generators), std::move(area_lights));
}

void PreparedScene::set_view(const Camera& camera, int width, int height) {
    scene_.camera = camera;
    scene_.width = width;
    scene_.height = height;
}

}  // namespace scene
