#version 460
#extension GL_GOOGLE_include_directive : require
// The viewer's picture: a method's linear radiance tone-mapped exactly as color.png is (exposure,
// clamp, sRGB encode), or the lighting pass's statistics per tile as a heat map, into an RGBA8
// image that is copied to the window. The bytes are encoded here, so the window's format is UNORM.
#include "shared.h"

layout(local_size_x = 8, local_size_y = 8) in;
// 1: the statistics views, compiled in only where shown: llvmpipe pays for code that a uniform
// branch skips (an earlier heat map's loop doubled the lit view's cost at 1280x720).
layout(constant_id = 0) const bool statistics = false;

layout(set = 0, binding = 0, rgba32f) uniform readonly image2D radiance;  // a = coverage
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D display;
layout(set = 0, binding = 2, std430) readonly buffer Stats { TileStats tile_stats[]; };
// log(max(luminance, 1e-6)) per 4x4 block for the auto exposure (io::auto_exposure); 3e38: no surface.
layout(set = 0, binding = 3, std430) writeonly buffer LogLuminance { float log_luminance[]; };
// VIEW_DIFFERENCE: deferred-naive's radiance of the same frame (the radiance itself otherwise).
layout(set = 0, binding = 4, rgba32f) uniform readonly image2D truth;
// VIEW_ERROR_BOUND: deferred-tree's proven relative bound per pixel (render::ViewTargets::error_bound).
layout(set = 0, binding = 5, r32f) uniform readonly image2D error_bound;
layout(push_constant) uniform PresentBlock {
    uvec4 mode;    // x = VIEW_*, y = tiles across, z = 1 where the method has a per-pixel bound (error_bound)
    vec4 params;   // x = exposure, y = the heat map's top value
};

// IEC 61966-2-1, as io::srgb_encode; then rounded to the byte color.png would hold.
vec3 srgb_bytes(vec3 linear) {
    vec3 x = clamp(linear, 0.0, 1.0);
    vec3 encoded = mix(1.055 * pow(x, vec3(1.0 / 2.4)) - 0.055, 12.92 * x, lessThanEqual(x, vec3(0.0031308)));
    return floor(encoded * 255.0 + 0.5) / 255.0;
}

// Dark blue (0) through cyan, green and yellow to red (1): shared.h's HEAT_STOP_*.
vec3 heat(float t) {
    t = clamp(t, 0.0, 1.0);
    vec3 c0 = vec3(HEAT_STOP_0), c1 = vec3(HEAT_STOP_1), c2 = vec3(HEAT_STOP_2), c3 = vec3(HEAT_STOP_3),
         c4 = vec3(HEAT_STOP_4);
    float s = t * 4.0;
    return s < 1.0 ? mix(c0, c1, s) : s < 2.0 ? mix(c1, c2, s - 1.0) : s < 3.0 ? mix(c2, c3, s - 2.0) : mix(c3, c4, s - 3.0);
}

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(display);
    if (pixel.x >= size.x || pixel.y >= size.y) return;
    vec4 l = imageLoad(radiance, pixel);
    // The auto exposure samples one pixel in each 4x4 block: the mean of a log hardly moves, and
    // the pass stays cheap (a quarter of its time went into these writes at every pixel).
    if ((pixel.x & 3) == 0 && (pixel.y & 3) == 0) {
        float luminance = dot(l.rgb, vec3(0.2126, 0.7152, 0.0722));
        bool counted = l.a != 0.0 && !isnan(luminance) && !isinf(luminance);
        uint samples_across = (uint(size.x) + 3u) / 4u;
        log_luminance[uint(pixel.y / 4) * samples_across + uint(pixel.x / 4)] = counted ? log(max(luminance, 1e-6)) : 3.0e38;
    }
    vec3 color;
    if (!statistics) {
        bool finite = !any(isnan(l.rgb)) && !any(isinf(l.rgb));
        color = finite ? srgb_bytes(l.rgb * params.x) : vec3(1.0, 0.0, 1.0);  // a NaN must show, as in color.png
    } else if (mode.x == VIEW_DIFFERENCE && mode.z != 0u) {
        // In the units of the method's own bound: |this - naive| over what the bound allows, (bound +
        // the rounding of two float sums of N + 2 terms, N = params.y the lights) x naive, from 0
        // (blue) to 1 (red: the bound used up); white beyond it.
        vec3 t = imageLoad(truth, pixel).rgb;
        float bound = imageLoad(error_bound, pixel).r;
        vec3 allowed = (bound + 2.0 * (params.y + 2.0) * exp2(-24.0)) * abs(t);
        vec3 used = abs(l.rgb - t) / max(allowed, vec3(1e-30));
        float worst = max(max(used.r, used.g), used.b);
        color = l.a == 0.0 ? vec3(0.0) : isnan(worst) || isinf(worst) || isnan(bound) ? vec3(1.0, 0.0, 1.0)
                                                                                       : worst > 1.0 ? vec3(1.0) : heat(worst);
    } else if (mode.x == VIEW_DIFFERENCE) {
        // log10 of the difference over the image's mid level (0.18 / exposure), from -6 (blue) to 0 (red).
        vec3 d = abs(l.rgb - imageLoad(truth, pixel).rgb);
        float relative = max(max(d.r, d.g), d.b) * params.x / 0.18;
        color = l.a == 0.0 ? vec3(0.0) : isnan(relative) || isinf(relative) ? vec3(1.0, 0.0, 1.0)
                                                                             : heat((log(max(relative, 1e-7)) / log(10.0) + 6.0) / 6.0);
    } else if (mode.x == VIEW_ERROR_BOUND) {
        // log10 of the bound from -4 (blue; 0, an exact pixel, too) to 0 (red: the bound 1).
        float bound = imageLoad(error_bound, pixel).r;
        color = l.a == 0.0 ? vec3(0.0) : isnan(bound) || isinf(bound) || bound < 0.0 ? vec3(1.0, 0.0, 1.0)
                                                                                    : heat((log(max(bound, 1e-4)) / log(10.0) + 4.0) / 4.0);
    } else {
        // Per tile: evaluations per covered pixel, or the share of them in range (efficiency).
        TileStats s = tile_stats[uint(pixel.y / TILE_SIZE) * mode.y + uint(pixel.x / TILE_SIZE)];
        float value = mode.x == VIEW_EVALUATIONS ? float(s.counts.x) / max(float(s.counts.z), 1.0) / params.y
                                                 : float(s.counts.y) / max(float(s.counts.x), 1.0);
        color = s.counts.z == 0u ? vec3(0.0) : heat(value);
    }
    imageStore(display, pixel, vec4(color, 1.0));
}
