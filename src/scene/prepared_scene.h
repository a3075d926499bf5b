// A scene with its lights prepared, the form every renderer entry point takes.
#pragma once

#include <utility>
#include <vector>

#include "scene/scene.h"

namespace scene {

// The scene with its lights as the renderer uploads them and the CPU model must see them: light
// generators and area lights expanded, every point light without a range given its cutoff range, the lights that
// reach nothing removed (assign_light_ranges), and how many those were. prepare() is the only way
// to make one, and the renderer takes nothing else and prepares nothing itself: no scene reaches it
// unprepared, none is prepared again on the way (which would count no removed lights the second
// time), and the count goes wherever the scene goes (the GPU scene, the frame, timings.json).
class PreparedScene {
public:
    const Scene& scene() const { return scene_; }
    int lights_below_cutoff() const { return lights_below_cutoff_; }
    // The generators the scene's generated lights (PointLight::generated) were made from, as given:
    // what scene.json records in their place, and remakes them from bit for bit.
    const std::vector<LightGenerator>& generators() const { return generators_; }
    // The area lights whose samples the scene's lights include (scene/area_lights.h): what
    // scene.json records, and what the exact area-light image integrates (model/area_light.h).
    const std::vector<AreaLight>& area_lights() const { return area_lights_; }

    // Preparation reads the lights and the attenuation, nothing else: the scene seen from another
    // camera at another size is still prepared (the viewer's views, a camera path).
    void set_view(const Camera& camera, int width, int height);

private:
    friend PreparedScene prepare(Scene scene);
    PreparedScene(Scene scene, int lights_below_cutoff, std::vector<LightGenerator> generators,
                  std::vector<AreaLight> area_lights)
        : scene_(std::move(scene)),
          lights_below_cutoff_(lights_below_cutoff),
          generators_(std::move(generators)),
          area_lights_(std::move(area_lights)) {}
    Scene scene_;
    int lights_below_cutoff_ = 0;
    std::vector<LightGenerator> generators_;
    std::vector<AreaLight> area_lights_;
};

PreparedScene prepare(Scene scene);

}  // namespace scene
