// Light generators: many point lights from a seed, identical on every machine.
#pragma once

#include <optional>
#include <vector>

#include "scene/scene.h"

namespace scene {

// The lights of one generator at `time` (deterministic: splitmix64, no std distribution, whose
// output differs between standard libraries). Their colours, and their positions at time 0, do not
// depend on the motion: its velocities come from a stream of their own.
std::vector<PointLight> generate_lights(const LightGenerator& generator, double time = 0);

// Whether some generator's lights move: whether the scene's time changes its lights.
bool has_moving_lights(const Scene& scene);

// Appends every generator's lights at scene.time to scene.point_lights and clears the generators.
void expand_light_generators(Scene& scene);

// The range a point light of peak colour `max_color` gets from the accuracy target `epsilon`: the
// smallest r with att(r) * max_color <= epsilon. None = unlimited (epsilon 0, attenuation none or
// constant polynomial); 0 = the light never exceeds epsilon anywhere.
std::optional<double> cutoff_range(const Attenuation& att, double max_color, double epsilon);

// The model's MIN_LIGHT_DISTANCE (shaders/shared.h; render/light_buffer.cpp asserts they agree):
// a point light nearer than this counts as this far, so a range below it reaches nothing.
inline constexpr double min_light_range = 1e-4;

// Gives every point light without a range its cutoff_range (scene.attenuation.cutoff) and removes
// the lights whose range is below min_light_range: they reach nothing. Returns how many were removed.
// With expand_light_generators, what scene::prepare does (scene/prepared_scene.h).
int assign_light_ranges(Scene& scene);

// Replaces the scene's light generators by one generator of `count` lights over the bounds of its
// objects (the --lights flag), moving as the first of the old ones that moves did. Explicit point
// lights and directional lights stay.
void replace_lights(Scene& scene, int count);

}  // namespace scene
