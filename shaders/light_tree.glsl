// Bounds of what the lights in a box give a tile's surface (TileSurface), for the light tree's
// cut (light_cut.comp) and its lower bound of each pixel's radiance (tile_surface.comp).
// Include after shared.h and phong.glsl.

// The least and greatest dot(u, d) over u in [u_lo, u_hi] and d in [d_lo, d_hi] (per axis, the
// extremes of a product of two intervals lie at their ends).
vec2 dot_bounds(vec3 u_lo, vec3 u_hi, vec3 d_lo, vec3 d_hi) {
    vec3 a = u_lo * d_lo, b = u_lo * d_hi, c = u_hi * d_lo, e = u_hi * d_hi;
    vec3 least = min(min(a, b), min(c, e)), most = max(max(a, b), max(c, e));
    return vec2(least.x + least.y + least.z, most.x + most.y + most.z);
}

// Bounds of the clamped cosine dot(u, d) / |d| for |d| in [d_min, d_max], u a unit vector.
vec2 cosine_bounds(vec2 dots, float d_min, float d_max) {
    float most = dots.y <= 0.0 ? 0.0 : d_min > 0.0 ? min(dots.y / d_min, 1.0) : 1.0;
    float least = dots.x <= 0.0 ? 0.0 : min(dots.x / d_max, 1.0);
    return vec2(least, most);
}

// s^m as phong_power evaluates it: 1 for m = 0, 0 for s <= 0 otherwise.
float bounded_power(float s, float m) { return m == 0.0 ? 1.0 : s <= 0.0 ? 0.0 : exp2(m * log2(min(s, 1.0))); }

// Distance between the box [lo, hi] and the surface's box.
float box_distance(TileSurface t, vec3 lo, vec3 hi) {
    return length(max(max(lo - t.hi.xyz, t.lo.xyz - hi), vec3(0.0)));
}

// Per unit of colour, the least and greatest radiance that one light (without a range) anywhere
// in the box [lo, hi] gives any point of the surface: attenuation, clamped cosine and BRDF bounded
// apart, each by the box-to-box distances and directions.
void radiance_bounds(TileSurface t, vec3 lo, vec3 hi, FrameParams frame, out vec3 least, out vec3 most) {
    float d_min = box_distance(t, lo, hi);
    float d_max = length(max(hi - t.lo.xyz, t.hi.xyz - lo));
    vec3 d_lo = lo - t.hi.xyz, d_hi = hi - t.lo.xyz;  // light minus surface point
    vec2 cosine = cosine_bounds(dot_bounds(t.normal_lo.xyz, t.normal_hi.xyz, d_lo, d_hi), d_min, d_max);
    // Phong: s = r.v = l.(2 (n.v) n - v), a cosine against the mirrored view direction. Blinn-Phong's
    // n.h is bounded by 0 and 1 only.
    vec2 s = specular_model(frame) == SPECULAR_PHONG
                 ? cosine_bounds(dot_bounds(t.mirror_lo.xyz, t.mirror_hi.xyz, d_lo, d_hi), d_min, d_max)
                 : vec2(0.0, 1.0);
    float beta = frame.weights.y, gamma = frame.weights.z;
    most = distance_attenuation(d_min, frame) * cosine.y *
           (beta * t.albedo_hi.rgb + gamma * t.specular_hi.rgb * bounded_power(s.y, t.albedo_lo.w));
    least = distance_attenuation(d_max, frame) * cosine.x *
            (beta * t.albedo_lo.rgb + gamma * t.specular_lo.rgb * bounded_power(s.x, t.albedo_hi.w));
}
