// Values of the specialisation constants (shared.h SPEC_*): what a scene does not use is compiled
// out of the shaders that evaluate the model.
#pragma once

#include <array>
#include <cstdint>

#include "scene/scene.h"
#include "shared.h"

namespace render {

using Specialisation = std::array<uint32_t, SPEC_COUNT>;

// Every feature decided at run time: the baseline against which specialisation is measured.
Specialisation unspecialised();

// The model's features as `scene` uses them (`specialise` = false: unspecialised()). Passes set
// their own constants (SPEC_TILED, SPEC_FORWARD_MODE) on top.
Specialisation shading_specialisation(const scene::Scene& scene, bool specialise);

}  // namespace render
