// SPIR-V compiled from shaders/ at build time and embedded in the binary, so shadelab runs
// from any directory. One accessor per shader.
#pragma once

#include <cstdint>
#include <span>

namespace gpu::shaders {

std::span<const uint32_t> gbuffer_vert();
std::span<const uint32_t> gbuffer_frag();
std::span<const uint32_t> cull_comp();
std::span<const uint32_t> forward_vert();
std::span<const uint32_t> forward_frag();
std::span<const uint32_t> lighting_comp();

}  // namespace gpu::shaders
