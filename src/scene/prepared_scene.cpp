#include "scene/prepared_scene.h"

#include "scene/lights.h"

namespace scene {

PreparedScene prepare(Scene scene) {
    expand_light_generators(scene);
    const int removed = assign_light_ranges(scene);
    return PreparedScene(std::move(scene), removed);
}

void PreparedScene::set_view(const Camera& camera, int width, int height) {
    scene_.camera = camera;
    scene_.width = width;
    scene_.height = height;
}

}  // namespace scene
