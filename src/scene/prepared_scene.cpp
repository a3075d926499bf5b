#include "scene/prepared_scene.h"

#include "scene/lights.h"

namespace scene {

PreparedScene prepare(Scene scene) {
    std::vector<LightGenerator> generators = scene.light_generators;
    expand_light_generators(scene);
    const int removed = assign_light_ranges(scene);
    return PreparedScene(std::move(scene), removed, std::move(generators));
}

void PreparedScene::set_view(const Camera& camera, int width, int height) {
    scene_.camera = camera;
    scene_.width = width;
    scene_.height = height;
}

}  // namespace scene
