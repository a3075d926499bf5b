// The embedded default scene (assets/default_scene.json, compiled into the binary).
#pragma once

#include "scene/scene.h"

namespace scene {

Scene default_scene();

}  // namespace scene
