// Light generators: many point lights from a seed, identical on every machine.
#pragma once

#include <vector>

#include "scene/scene.h"

namespace scene {

// The lights of one generator (deterministic: splitmix64, no std distribution, whose output
// differs between standard libraries).
std::vector<PointLight> generate_lights(const LightGenerator& generator);

// Appends every generator's lights to scene.point_lights and clears the generators.
void expand_light_generators(Scene& scene);

// Replaces the scene's point lights and generators by one generator of `count` lights over the
// bounds of its objects (the --lights flag). Directional lights stay.
void replace_lights(Scene& scene, int count);

}  // namespace scene
