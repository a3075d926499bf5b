// The lecture's Phong illumination model (Teschner, "Computer Graphics: Shading"), once, for every
// shader that shades; docs/model.md states it with every edge case.
// Include after shared.h. Every edge case is guarded so that no NaN or Inf can leave a pass.

// Specialisation (shared.h): the defaults are the unspecialised, decide-at-run-time pipeline.
layout(constant_id = SPEC_SPECULAR_MODEL) const uint spec_specular_model = SPECULAR_RUNTIME;
layout(constant_id = SPEC_ATTENUATION) const uint spec_attenuation = ATTENUATION_RUNTIME;
layout(constant_id = SPEC_FOG) const bool spec_fog = true;
layout(constant_id = SPEC_SPECULAR_TERM) const bool spec_specular_term = true;
layout(constant_id = SPEC_AMBIENT) const bool spec_ambient = true;
layout(constant_id = SPEC_DIRECTIONAL) const bool spec_directional = true;
layout(constant_id = SPEC_ALBEDO_TEXTURE) const bool spec_albedo_texture = true;
layout(constant_id = SPEC_ORIENTED) const bool spec_oriented = true;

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

// ln(1 - x) for 0 <= x < 1, to a few ulps of the result also where x is tiny. log(1.0 - x) is
// not: 1 - x rounds away the low digits of a small x, and GLSL guarantees log only to an absolute
// 2^-21 near 1 (which also rules out the log(u) * x / (u - 1) trick). Below 1/16 the series
// -(x + x^2/2 + ... + x^6/6), whose omitted terms are below 2^-24 / 6 of the sum; from 1/16 on,
// 1 - x <= 15/16 is far enough from 1 for log. Both are evaluated and one selected, without a
// branch: lavapipe runs both sides of a divergent branch anyway, and pays for the masking (this
// form measured 4% fewer instructions in the lighting pass). The max keeps log's argument positive
// where x >= 1, whose result phong_power does not use.
float log_one_minus(float x) {
    float series = -x * (1.0 + x * (1.0 / 2.0 + x * (1.0 / 3.0 + x * (1.0 / 4.0 + x * (1.0 / 5.0 + x * (1.0 / 6.0))))));
    return x < 0.0625 ? series : log(max(1.0 - x, 1e-30));
}

// s^m from x = 1 - s (docs/model.md, "Precision of the GPU path"). In the highlight s is within
// about 1/m of 1, where a rounded s keeps few digits of 1 - s and pow(s, m) multiplies their error
// by m; from x the error grows only with sqrt(m). s^0 = 1 for every s >= 0 (GLSL leaves pow(0, 0)
// undefined), s^m = 0 for s <= 0 (x >= 1) when m > 0, and 1^m = 1 (x = 0) for any m.
float phong_power(float one_minus_s, float m) {
    float p = one_minus_s >= 1.0 ? 0.0 : exp(m * log_one_minus(one_minus_s));
    return m == 0.0 || one_minus_s <= 0.0 ? 1.0 : p;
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
    // 1 - s without cancellation: for unit vectors a, b, 1 - a.b = |a - b|^2 / 2, and a small
    // error in the length of a or b changes it only by the same small factor. Never below 0, so
    // s never passes 1 (s^m must not grow past the peak); s <= 0 is x >= 1.
    float one_minus_s;
    if (specular_model(frame) == SPECULAR_PHONG) {
        vec3 r_minus_v = 2.0 * n_dot_l * s.normal - l - v;  // r = 2 (n.l) n - l
        one_minus_s = 0.5 * dot(r_minus_v, r_minus_v);
    } else {
        vec3 h = l + v;
        float h2 = dot(h, h);
        bool has_h = h2 >= 1.17549435e-38;  // else l + v = 0 (to float's smallest normal): h is undefined, s = 0
        vec3 n_minus_h = s.normal - h * inversesqrt(has_h ? h2 : 1.0);
        one_minus_s = has_h ? 0.5 * dot(n_minus_h, n_minus_h) : 1.0;
    }
    vec3 brdf = diffuse + frame.weights.z * s.specular * phong_power(one_minus_s, s.shininess);
    return radiance * n_dot_l * brdf;
}

// The unit normal of an oriented light from its color_type.w (the bits of LIGHT_ORIENTED plus its
// code): the octahedral map's inverse, as scene::decode_normal computes it in double.
vec3 emitter_normal(float type) {
    uint code = floatBitsToUint(type) - floatBitsToUint(float(LIGHT_ORIENTED));
    const float top = float(NORMAL_CODE_STEPS - 1);
    vec2 e = vec2(code / uint(NORMAL_CODE_STEPS), code % uint(NORMAL_CODE_STEPS)) / top * 2.0 - 1.0;
    vec3 p = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    if (p.z < 0.0) p.xy = (1.0 - abs(p.yx)) * mix(vec2(-1.0), vec2(1.0), greaterThanEqual(p.xy, vec2(0.0)));
    return normalize(p);
}

// Whether a light of the texel-buffer layout emits along its normal only (LIGHT_ORIENTED).
bool is_oriented(vec4 color_type) { return spec_oriented && color_type.w >= float(LIGHT_ORIENTED); }

// What an oriented light emits towards a point in the direction -l (l towards the light), per
// unit of its colour: Lambert's cosine (docs/model.md). 1 for an isotropic light.
float emitter_cosine(vec4 color_type, vec3 l) {
    return is_oriented(color_type) ? max(-dot(emitter_normal(color_type.w), l), 0.0) : 1.0;
}

// One light of the texel-buffer layout (GpuLight). `reached` counts the lights whose range
// covers the point (for the culling-efficiency statistics).
vec3 shade_light(Surface s, vec3 v, vec4 position_range, vec4 color_type, FrameParams frame, inout uint reached) {
    if (spec_directional && color_type.w == float(LIGHT_DIRECTIONAL)) {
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
    // An oriented light lights what its normal faces, with Lambert's cosine (docs/model.md).
    if (is_oriented(color_type)) att *= emitter_cosine(color_type, l);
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
    if (!spec_fog || !fog_enabled(frame)) return 1.0;
    float d_start = frame.fog_range.x, d_end = frame.fog_range.y;
    return d_end == d_start ? (d < d_start ? 1.0 : 0.0) : clamp((d_end - d) / (d_end - d_start), 0.0, 1.0);
}

vec3 apply_fog(vec3 radiance, float d, FrameParams frame) {
    if (!spec_fog || !fog_enabled(frame)) return radiance;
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

// Whether a light may light a point of the box [lo, hi]: in reach (light_reaches_box) and, for an
// oriented light, with a point of the box on or in front of its plane (behind it, its cosine is 0;
// on it, a point at the light itself is lit along its normal). Never rejects a light that lights a
// point of the box.
bool light_lights_box(vec4 position_range, vec4 color_type, vec3 lo, vec3 hi) {
    if (!light_reaches_box(position_range, lo, hi)) return false;
    if (!is_oriented(color_type)) return true;
    vec3 n = emitter_normal(color_type.w);
    vec3 farthest = max(n * lo, n * hi);  // per axis, the box's greatest n_i x_i
    return farthest.x + farthest.y + farthest.z >= dot(n, position_range.xyz);
}
