// The viewer's camera: orbit about a target (drag), pan, dolly (wheel), or fly (WASD/QE and mouse
// look). Plain math over scene::Camera, no window: the tests drive it directly.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace viewer {

// How far the target may move from the origin: with the distance's own limit (1e7), the eye stays
// inside the 1e9 a scene file accepts, so a screenshot's scene.json always loads again.
inline constexpr double max_target_coordinate = 9e8;

// Every input is bounded: a NaN or infinite motion is ignored, the target is held within
// max_target_coordinate, the distance and the fly speed within their ranges.
class CameraController {
public:
    explicit CameraController(const scene::Camera& camera) { reset(camera); }

    void reset(const scene::Camera& camera);  // to `camera`, orbiting its target
    // Looks at the box [lo, hi] from the current direction, from where all of it is in view.
    void frame(glm::dvec3 lo, glm::dvec3 hi);

    // Mouse motion in pixels; `height` is the window's, so that a drag across it turns, pans or
    // looks by the same amount at any size.
    void orbit(double dx, double dy, int height);
    void pan(double dx, double dy, int height);
    void dolly(double wheel_steps);  // orbit: towards the target; fly: changes the speed
    void look(double dx, double dy, int height);
    // Fly mode: `direction` is (right, up, forward) in the camera's frame, each -1..1; `seconds`
    // of movement at the current speed (frame-rate independent).
    void fly(glm::dvec3 direction, double seconds);

    void set_flying(bool flying);
    bool flying() const { return flying_; }
    double fly_speed() const { return fly_speed_; }

    // `base` with this controller's position, target and up (field of view and planes kept).
    scene::Camera apply(scene::Camera base) const;

private:
    glm::dvec3 direction() const;                         // unit vector from the target to the eye
    void place_target(glm::dvec3 target);                 // clamped; a non-finite one is ignored
    glm::dvec3 up_{0, 1, 0}, e1_{1, 0, 0}, e2_{0, 0, 1};  // up and two axes across it
    glm::dvec3 target_{0.0};
    double distance_ = 1.0, yaw_ = 0.0, pitch_ = 0.0, fov_y_ = 0.7;
    bool flying_ = false;
    double fly_speed_ = 1.0;  // units per second
};

}  // namespace viewer
