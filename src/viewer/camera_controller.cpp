#include "viewer/camera_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace viewer {
namespace {

constexpr double max_pitch = 89.0 * std::numbers::pi / 180.0;  // the up vector never meets the view direction

bool finite(double a, double b = 0.0) { return std::isfinite(a) && std::isfinite(b); }

glm::dvec3 any_perpendicular(glm::dvec3 u) {
    const glm::dvec3 a = std::abs(u.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    return glm::normalize(glm::cross(glm::cross(u, a), u));
}

}  // namespace

void CameraController::reset(const scene::Camera& camera) {
    up_ = glm::normalize(camera.up);
    target_ = camera.target;
    fov_y_ = camera.fov_y_deg * std::numbers::pi / 180.0;
    const glm::dvec3 offset = camera.position - camera.target;
    distance_ = std::max(glm::length(offset), 1e-6);
    const glm::dvec3 d = offset / distance_;
    // Azimuth measured from the eye's own direction, so that the reset camera is the scene's exactly.
    const glm::dvec3 across = d - glm::dot(d, up_) * up_;
    e1_ = glm::length(across) > 1e-9 ? glm::normalize(across) : any_perpendicular(up_);
    e2_ = glm::cross(up_, e1_);
    yaw_ = 0.0;
    pitch_ = std::clamp(std::asin(std::clamp(glm::dot(d, up_), -1.0, 1.0)), -max_pitch, max_pitch);
    fly_speed_ = std::max(distance_ * 0.5, 1e-3);
    flying_ = false;
}

glm::dvec3 CameraController::direction() const {
    return std::cos(pitch_) * (std::cos(yaw_) * e1_ + std::sin(yaw_) * e2_) + std::sin(pitch_) * up_;
}

void CameraController::frame(glm::dvec3 lo, glm::dvec3 hi) {
    const double radius = std::max(0.5 * glm::length(hi - lo), 1e-6);
    const glm::dvec3 centre = 0.5 * (lo + hi);
    place_target(centre);
    distance_ = std::clamp(radius / std::sin(0.5 * fov_y_) * 1.05, 1e-4, 1e7);  // the bounding sphere in view
    flying_ = false;
}

void CameraController::place_target(glm::dvec3 target) {
    if (!std::isfinite(target.x) || !std::isfinite(target.y) || !std::isfinite(target.z)) return;
    target_ = glm::clamp(target, -max_target_coordinate, max_target_coordinate);
}

void CameraController::orbit(double dx, double dy, int height) {
    if (!finite(dx, dy)) return;
    const double radians_per_pixel = std::numbers::pi / std::max(height, 1);  // a drag across: half a turn
    yaw_ = std::remainder(yaw_ - dx * radians_per_pixel, 2.0 * std::numbers::pi);
    pitch_ = std::clamp(pitch_ + dy * radians_per_pixel, -max_pitch, max_pitch);
}

void CameraController::pan(double dx, double dy, int height) {
    if (!finite(dx, dy)) return;
    // The target point under the cursor stays under it: one pixel is this many units at the target.
    const double units_per_pixel = 2.0 * distance_ * std::tan(0.5 * fov_y_) / std::max(height, 1);
    const glm::dvec3 d = direction();
    const glm::dvec3 right = glm::normalize(glm::cross(-d, up_));
    const glm::dvec3 screen_up = glm::cross(right, -d);
    place_target(target_ + (-dx * right + dy * screen_up) * units_per_pixel);
}

void CameraController::dolly(double wheel_steps) {
    if (!finite(wheel_steps)) return;
    if (flying_) {
        fly_speed_ = std::clamp(fly_speed_ * std::pow(1.25, wheel_steps), 1e-4, 1e6);
        return;
    }
    distance_ = std::clamp(distance_ * std::pow(0.85, wheel_steps), 1e-4, 1e7);
}

void CameraController::look(double dx, double dy, int height) {
    if (!finite(dx, dy)) return;
    // Turning the eye in place: the target moves around the eye instead of the eye around it.
    const glm::dvec3 eye = target_ + distance_ * direction();
    orbit(dx, dy, height);
    place_target(eye - distance_ * direction());
}

void CameraController::fly(glm::dvec3 move, double seconds) {
    if (!finite(seconds, move.x + move.y + move.z)) return;
    const glm::dvec3 forward = -direction();
    const glm::dvec3 right = glm::normalize(glm::cross(forward, up_));
    const glm::dvec3 step = (move.x * right + move.y * up_ + move.z * forward) * fly_speed_ * seconds;
    place_target(target_ + step);  // eye and target move together
}

void CameraController::set_flying(bool flying) { flying_ = flying; }

scene::Camera CameraController::apply(scene::Camera base) const {
    base.target = target_;
    base.position = target_ + distance_ * direction();
    base.up = up_;
    return base;
}

}  // namespace viewer
