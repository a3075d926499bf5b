// SPIR-V compiled from shaders/ at build time and embedded in the binary, so shadelab runs
// from any directory. One accessor per shader variant (_fp16: reads a 16-bit G-buffer).
#pragma once

#include <cstdint>
#include <span>

namespace gpu::shaders {

std::span<const uint32_t> gbuffer_vert();
std::span<const uint32_t> gbuffer_frag();
std::span<const uint32_t> tile_bounds_comp();
std::span<const uint32_t> tile_bounds_fp16_comp();
std::span<const uint32_t> cull_coarse_comp();
std::span<const uint32_t> cull_fine_comp();
std::span<const uint32_t> tile_surface_comp();
std::span<const uint32_t> tile_surface_fp16_comp();
std::span<const uint32_t> light_cut_comp();
std::span<const uint32_t> light_tree_refit_comp();
std::span<const uint32_t> forward_vert();
std::span<const uint32_t> forward_frag();
std::span<const uint32_t> lighting_comp();
std::span<const uint32_t> lighting_fp16_comp();
std::span<const uint32_t> present_comp();
std::span<const uint32_t> present_gbuffer_comp();
std::span<const uint32_t> present_gbuffer_fp16_comp();
std::span<const uint32_t> roofline_phong_comp();
std::span<const uint32_t> roofline_fma_comp();

}  // namespace gpu::shaders
