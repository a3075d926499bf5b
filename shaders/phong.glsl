// The lecture's Phong illumination model, once, for every shader that shades (design.md "The model").
// Include after shared.h. Every edge case is guarded so that no NaN or Inf can leave a pass.

// Specialisation (shared.h): the defaults are the unspecialised, decide-at-run-time pipeline.
layout(constant_id = SPEC_SPECULAR_MODEL) const uint spec_specular_model = SPECULAR_RUNTIME;
layout(constant_id = SPEC_ATTENUATION) const uint spec_attenuation = ATTENUATION_RUNTIME;
layout(constant_id = SPEC_FOG) const bool spec_fog = true;
layout(constant_id = SPEC_SPECULAR_TERM) const bool spec_specular_term = true;
layout(constant_id = SPEC_AMBIENT) const bool spec_ambient = true;
layout(constant_id = SPEC_DIRECTIONAL) const bool spec_directional = true;
layout(constant_id = SPEC_ALBEDO_TEXTURE) const bool spec_albedo_texture = true;

uint specular_model(FrameParams frame) {
    return spec_specular_model == SPECULAR_RUNTIME ? frame.modes.x : spec_specular_model;
}
uint attenuation_model(FrameParams frame) {
    return spec_attenuation == ATTENUATION_RUNTIME ? frame.modes.y : spec_attenuation;
}

struct Surface {
    vec3 position;
    vec3 normal;    // unit length, or zero where the G-buffer holds no usable normal
    vec3 albedo;    // rho
    vec3 specular;  // rho_s
    float shininess;
};

// x^m with x^0 = 1 for every x >= 0 (pow(0, 0) is undefined in GLSL), and 0 for x <= 0 when m > 0.
float phong_power(float x, float m) {
    if (m == 0.0) return 1.0;
    return x > 0.0 ? pow(x, m) : 0.0;
}

float distance_attenuation(float r, FrameParams frame) {
    r = max(r, float(MIN_LIGHT_DISTANCE));
    uint model = attenuation_model(frame);
    if (model == ATTENUATION_INVERSE_SQUARE) return 1.0 / (r * r);
    if (model == ATTENUATION_POLYNOMIAL) {
        vec3 k = frame.attenuation.xyz;
        return 1.0 / (k.x + k.y * r + k.z * r * r);
    }
    return 1.0;
}

// KHR_lights_punctual's window: 1 at r = 0, falls smoothly to 0 at r = range; range 0 = unlimited.
float range_window(float r, float range) {
    if (range <= 0.0) return 1.0;
    float x = r / range;
    float t = clamp(1.0 - (x * x) * (x * x), 0.0, 1.0);
    return t * t;
}

// Diffuse + specular of one light with unit direction l (towards the light) and radiance att * L_i.
vec3 shade_direct(Surface s, vec3 v, vec3 l, vec3 radiance, FrameParams frame) {
    float n_dot_l = dot(s.normal, l);
    if (n_dot_l <= 0.0) return vec3(0.0);  // also the zero normal: no direct light
    vec3 diffuse = frame.weights.y * s.albedo;
    if (!spec_specular_term) return radiance * n_dot_l * diffuse;
    float cos_spec;
    if (specular_model(frame) == SPECULAR_PHONG) {
        vec3 r = 2.0 * n_dot_l * s.normal - l;
        cos_spec = clamp(dot(r, v), 0.0, 1.0);  // rounding can push a cosine past 1: s^m must not grow
    } else {
        vec3 h = l + v;
        float h2 = dot(h, h);
        cos_spec = h2 > 0.0 ? clamp(dot(s.normal, h) * inversesqrt(h2), 0.0, 1.0) : 0.0;
    }
    vec3 brdf = diffuse + frame.weights.z * s.specular * phong_power(cos_spec, s.shininess);
    return radiance * n_dot_l * brdf;
}

// One light of the texel-buffer layout (GpuLight). `reached` counts the lights whose range
// covers the point (for the culling-efficiency statistics).
vec3 shade_light(Surface s, vec3 v, vec4 position_range, vec4 color_type, FrameParams frame, inout uint reached) {
    if (spec_directional && uint(color_type.w) == LIGHT_DIRECTIONAL) {
        reached += 1u;
        return shade_direct(s, v, position_range.xyz, color_type.rgb, frame);
    }
    vec3 to_light = position_range.xyz - s.position;
    float r = length(to_light);
    bool in_range = position_range.w <= 0.0 || r < position_range.w;
    reached += in_range ? 1u : 0u;
    // Beyond its range the window is 0: skip the rest (tile lists are conservative, so this is
    // the common case at the edges of a light's sphere).
    if (!in_range) return vec3(0.0);
    // A light exactly on the point lights it head-on (l = n), at distance MIN_LIGHT_DISTANCE.
    vec3 l = r > 0.0 ? to_light / r : s.normal;
    float att = distance_attenuation(r, frame) * range_window(r, position_range.w);
    return shade_direct(s, v, l, att * color_type.rgb, frame);
}

vec3 shade_ambient(Surface s, FrameParams frame) {
    return spec_ambient ? frame.weights.x * s.albedo * frame.ambient.rgb : vec3(0.0);
}

// Unit vector towards the camera; where the camera sits on the point, the normal stands in for it.
vec3 view_direction(Surface s, FrameParams frame, out float d) {
    vec3 to_camera = frame.camera_position.xyz - s.position;
    d = length(to_camera);
    return d > 0.0 ? to_camera / d : s.normal;
}

// Linear fog's weight of the surface, f; d_end == d_start is a hard step (f = 1 before d_start,
// 0 from it on). 1 without fog.
float fog_factor(float d, FrameParams frame) {
    if (!spec_fog || frame.modes.z == 0u) return 1.0;
    float d_start = frame.fog_range.x, d_end = frame.fog_range.y;
    return d_end == d_start ? (d < d_start ? 1.0 : 0.0) : clamp((d_end - d) / (d_end - d_start), 0.0, 1.0);
}

vec3 apply_fog(vec3 radiance, float d, FrameParams frame) {
    if (!spec_fog || frame.modes.z == 0u) return radiance;
    float f = fog_factor(d, frame);
    return f * radiance + (1.0 - f) * frame.fog_color.rgb;
}

// Surface normal as stored: renormalised, or zero when it has no length.
vec3 usable_normal(vec3 n) {
    float n2 = dot(n, n);
    return n2 > 0.0 ? n * inversesqrt(n2) : vec3(0.0);
}

// Does a light's sphere of influence touch the box [lo, hi]? Directional and unlimited lights
// reach everything. Conservative by construction: it never rejects a light that reaches a point
// in the box.
bool light_reaches_box(vec4 position_range, vec3 lo, vec3 hi) {
    if (position_range.w <= 0.0) return true;
    vec3 outside = max(max(lo - position_range.xyz, position_range.xyz - hi), vec3(0.0));
    return dot(outside, outside) < position_range.w * position_range.w;
}
