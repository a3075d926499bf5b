// Runs one shading method on one scene and hands back a Frame: images and per-pass timings.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace gpu {
struct Context;
}

namespace render {

enum class Method {
    deferred,   // G-buffer + compute lighting over all lights
    reference,  // G-buffer on the GPU, lighting by the CPU double-precision model
};

std::optional<Method> parse_method(std::string_view name);
std::string method_name(Method method);
std::string method_names();  // "deferred|reference", for --help and errors

// The G-buffer as the lighting pass read it, decoded to float (RGBA per pixel, row-major, top row first).
struct GBufferContents {
    int width = 0, height = 0;
    std::vector<glm::vec4> position;  // xyz, w = coverage
    std::vector<glm::vec4> normal;    // xyz, w = shininess
    std::vector<glm::vec4> albedo;    // rgb
    std::vector<glm::vec4> specular;  // rgb
};

struct PassTime {
    std::string name;  // gbuffer, lighting, reference, ...
    double median_ms = 0, min_ms = 0, max_ms = 0;
};

struct Frame {
    Method method = Method::deferred;
    int width = 0, height = 0;
    int light_count = 0;
    int frames = 0;                // timed frames (a warm-up frame runs first when frames > 1)
    std::vector<float> color;      // RGBA linear radiance after fog; A = coverage
    GBufferContents gbuffer;
    std::vector<PassTime> passes;  // in execution order
    PassTime total;                // first pass start to last pass end
};

class Renderer {
public:
    explicit Renderer(const gpu::Context& ctx);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // `scene` may still hold light generators: they are expanded into a copy.
    Frame render(const scene::Scene& scene, Method method, int frames = 1);

private:
    struct Passes;
    const gpu::Context& ctx_;
    std::unique_ptr<Passes> passes_;
};

// The CPU model applied to every pixel of a G-buffer, in double precision: RGBA per pixel
// (A = coverage). `scene` must have its generators expanded. Uses every hardware thread.
std::vector<glm::dvec4> shade_reference(const GBufferContents& gbuffer, const scene::Scene& scene);

}  // namespace render
