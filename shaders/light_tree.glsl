// Bounds of what the lights of a node of the light tree give a surface (TileSurface: a tile's
// boxes, or one pixel as a surface of one point), and the walks of the tree built on them: the
// tiles' cuts (light_cut.comp) and the pixels' own cuts (lighting.comp). Include after shared.h
// and phong.glsl, and after declaring `nodes`, the tree (GpuTreeNode, then GpuNodeSpread, in a
// samplerBuffer), `cut` (TreeCut) and cut_entry (walk_cut).
//
// A walk takes a node of more lights as one estimate and bounds its error over the whole surface;
// the sum of the bounds over a cut, B, then bounds the cut's error at every pixel of it, and the
// lighting pass proves per pixel that B <= E x (estimate - B), a lower bound of the exact
// radiance (docs/methods.md, "deferred-tree"). Two estimates, each with its own bound:
// - the centroid as one light of the node's colour L: it gives the surface no less than L least
//   and no more than L most, the bounds of one light anywhere in the node's box, and so do the
//   node's lights: it errs by at most L (most - least) (radiance_bounds);
// - the centroid plus the second-order term of the lights' spread (shade_cluster), where the
//   diffuse kernel is smooth over the whole box: errs by at most the Taylor remainder of the
//   diffuse part (cluster_error) plus the smaller of the specular part's interval bound and its
//   own first-order remainder (specular_remainder).
// The first shrinks with the node's size over its distance, s/d; the second like (s/d)^3, its
// specular part like m (s/d)^2.

// Texel `i` of node k, texel `i` of its spread (after the 2 x leaf_base nodes), and its cone
// (after the leaf_base spreads; only where cut.oriented).
vec4 node_texel(uint k, uint i) { return texelFetch(nodes, int(TREE_NODE_TEXELS * k + i)); }
vec4 node_spread(uint k, uint i) {
    return texelFetch(nodes, int(2u * TREE_NODE_TEXELS * cut.leaf_base + TREE_SPREAD_TEXELS * k + i));
}
vec4 node_cone(uint k) {
    return texelFetch(nodes, int((2u * TREE_NODE_TEXELS + TREE_SPREAD_TEXELS) * cut.leaf_base + k));
}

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

// Blinn-Phong's n.h over a tile's boxes (`camera`: where the view directions point): the
// directions l from its points to the box [lo, hi] lie within theta_l = asin((r_t + r_b) / dist)
// of the direction a between the boxes' centres (their bounding spheres, radii r_t and r_b), the
// view directions v within theta_v = asin(r_t / dist_c) of the direction b to the camera, the
// normals within theta_n = acos(min c.n) of their box's middle direction c (c.n is linear, so its
// least over the box, at a corner, bounds it over the unit normals in it). h = (l + v) / |l + v|
// turns by (|dl| + |dv|) / |l + v| at most, and |l + v| = 2 cos(phi / 2), phi the angle between l
// and v: h stays within beta = (theta_l + theta_v) / (2 cos((phi_ab + theta_l + theta_v) / 2)) of
// h(a, b), so n.h lies within cos(alpha +- (beta + theta_n)), alpha the angle between c and h(a, b).
// Margins of 1e-3 rad hold acos's and asin's float error. [0, 1] where the boxes are near each
// other or the camera, l near -v, or the normals spread past a right angle.
vec2 tile_half_vector_bounds(TileSurface t, vec3 lo, vec3 hi, vec3 camera) {
    vec3 tile_centre = 0.5 * (t.lo.xyz + t.hi.xyz), box_centre = 0.5 * (lo + hi);
    float tile_radius = 0.5 * distance(t.lo.xyz, t.hi.xyz), box_radius = 0.5 * distance(lo, hi);
    float dist = distance(box_centre, tile_centre), dist_camera = distance(camera, tile_centre);
    if (dist <= 1.01 * (tile_radius + box_radius) || dist_camera <= 1.01 * tile_radius) return vec2(0.0, 1.0);
    vec3 a = (box_centre - tile_centre) / dist, b = (camera - tile_centre) / dist_camera;
    float theta_l = asin((tile_radius + box_radius) / dist) + 1e-3, theta_v = asin(tile_radius / dist_camera) + 1e-3;
    float phi = acos(clamp(dot(a, b), -1.0, 1.0));
    if (phi + theta_l + theta_v >= 3.0) return vec2(0.0, 1.0);
    float beta = (theta_l + theta_v) / (2.0 * cos(0.5 * (phi + theta_l + theta_v))) + 1e-3;
    vec3 middle = 0.5 * (t.normal_lo.xyz + t.normal_hi.xyz);
    if (dot(middle, middle) == 0.0) return vec2(0.0, 1.0);
    vec3 c = normalize(middle);
    float least_cosine = dot_bounds(c, c, t.normal_lo.xyz, t.normal_hi.xyz).x;
    if (least_cosine <= 0.0) return vec2(0.0, 1.0);
    float spread = beta + acos(min(least_cosine, 1.0)) + 1e-3;
    float alpha = acos(clamp(dot(c, normalize(a + b)), -1.0, 1.0));
    float least = alpha + spread >= 1.5707963 ? 0.0 : cos(alpha + spread);
    return vec2(least, cos(max(alpha - spread, 0.0)));
}

// Blinn-Phong's n.h over the directions l from a point surface to the box [lo, hi]: they lie in
// the cone of half-angle theta about the direction a to the box's centre (its bounding sphere),
// and h = (l + v) / |l + v| turns by |dl| / |l + v| = |dl| / (2 cos(phi / 2)) at most, phi the
// angle between l and v: within beta = theta / (2 cos((phi_a + theta) / 2)) of h(a). Margins of
// 1e-3 rad hold acos's and asin's float error. A tile's boxes: tile_half_vector_bounds; [0, 1]
// where the box is near the point or l near -v.
vec2 half_vector_bounds(TileSurface t, vec3 lo, vec3 hi, vec3 camera) {
    if (any(notEqual(t.lo, t.hi)) || any(notEqual(t.normal_lo, t.normal_hi)))
        return tile_half_vector_bounds(t, lo, hi, camera);
    vec3 n = t.normal_lo.xyz, m = t.mirror_lo.xyz;
    vec3 v = 2.0 * dot(n, m) * n - m;  // mirror = 2 (n.v) n - v
    vec3 centre = 0.5 * (lo + hi) - t.lo.xyz;
    float dist = length(centre), radius = 0.5 * distance(lo, hi);
    if (dist <= 1.01 * radius || dist == 0.0) return vec2(0.0, 1.0);
    vec3 a = centre / dist;
    float theta = asin(radius / dist) + 1e-3;
    float phi = acos(clamp(dot(a, v), -1.0, 1.0));
    if (phi + theta >= 3.0) return vec2(0.0, 1.0);
    float beta = theta / (2.0 * cos(0.5 * (phi + theta))) + 1e-3;
    float alpha = acos(clamp(dot(n, normalize(a + v)), -1.0, 1.0));
    float least = alpha + beta >= 1.5707963 ? 0.0 : cos(alpha + beta);
    return vec2(least, cos(max(alpha - beta, 0.0)));
}

// The least and greatest emitter cosine max(n.w, 0) (emitter_cosine) of lights in the box [lo, hi]
// whose normals n lie in `cone` (GpuNodeCone), over the directions w from them to the surface t:
// w lies within asin(radius / distance) of the direction between the boxes' centres (their
// bounding spheres), n within acos(cone.w) of the axis. Margins of 2e-3 rad hold asin's and acos's
// float error. [0, 1] for CONE_ANY, and where the boxes are near.
vec2 emitter_bounds(TileSurface t, vec3 lo, vec3 hi, vec4 cone) {
    if (cone.w < -1.5) return vec2(0.0, 1.0);
    vec3 d = 0.5 * (t.lo.xyz + t.hi.xyz) - 0.5 * (lo + hi);
    float dist = length(d), radius = 0.5 * (distance(lo, hi) + distance(t.lo.xyz, t.hi.xyz));
    if (dist <= 1.01 * radius || dist == 0.0) return vec2(0.0, 1.0);
    float spread = asin(radius / dist) + acos(clamp(cone.w, -1.0, 1.0)) + 2e-3;
    float phi = acos(clamp(dot(cone.xyz, d) / dist, -1.0, 1.0));
    const float quarter = 1.5707963;
    float most = phi - spread >= quarter ? 0.0 : cos(max(phi - spread, 0.0));
    float least = phi + spread >= quarter ? 0.0 : cos(phi + spread);
    return vec2(least, most);
}

// Per unit of colour, the least and greatest radiance that one light (without a range) anywhere
// in the box [lo, hi] gives any point of the surface, and of it the specular part alone:
// attenuation, clamped cosine and BRDF bounded apart, each by the box-to-box distances and
// directions. `cosine_dots` receives the least and greatest n.(p - x).
struct NodeBounds {
    vec3 least, most;                    // diffuse and specular
    vec3 specular_least, specular_most;  // specular
    vec2 cosine_dots;
    vec2 lobe;  // Phong's s = l.(2 (n.v) n - v): its least (0 where it may be <= 0) and greatest
    float d_min, d_max;
};
NodeBounds radiance_bounds(TileSurface t, vec3 lo, vec3 hi, FrameParams frame) {
    NodeBounds b;
    b.d_min = box_distance(t, lo, hi);
    b.d_max = length(max(hi - t.lo.xyz, t.hi.xyz - lo));
    vec3 d_lo = lo - t.hi.xyz, d_hi = hi - t.lo.xyz;  // light minus surface point
    b.cosine_dots = dot_bounds(t.normal_lo.xyz, t.normal_hi.xyz, d_lo, d_hi);
    vec2 cosine = cosine_bounds(b.cosine_dots, b.d_min, b.d_max);
    // Phong: s = r.v = l.(2 (n.v) n - v), a cosine against the mirrored view direction.
    vec2 s = specular_model(frame) == SPECULAR_PHONG
                 ? cosine_bounds(dot_bounds(t.mirror_lo.xyz, t.mirror_hi.xyz, d_lo, d_hi), b.d_min, b.d_max)
                 : half_vector_bounds(t, lo, hi, frame.camera_position.xyz);
    b.lobe = s;
    float beta = frame.weights.y, gamma = frame.weights.z;
    float most = distance_attenuation(b.d_min, frame) * cosine.y, least = distance_attenuation(b.d_max, frame) * cosine.x;
    b.specular_most = spec_specular_term ? most * gamma * t.specular_hi.rgb * bounded_power(s.y, t.albedo_lo.w) : vec3(0.0);
    b.specular_least = spec_specular_term ? least * gamma * t.specular_lo.rgb * bounded_power(s.x, t.albedo_hi.w) : vec3(0.0);
    b.most = most * beta * t.albedo_hi.rgb + b.specular_most;
    b.least = least * beta * t.albedo_lo.rgb + b.specular_least;
    return b;
}

// The pixel as a surface of one point, read as the lighting pass reads it (lighting.comp's
// shade_pixel): every box is the pixel's own value.
TileSurface pixel_surface(Surface s, vec3 v) {
    TileSurface p;
    p.lo = p.hi = vec4(s.position, 0.0);
    p.albedo_lo = p.albedo_hi = vec4(s.albedo, s.shininess);
    p.specular_lo = p.specular_hi = vec4(s.specular, 0.0);
    p.normal_lo = p.normal_hi = vec4(s.normal, 0.0);
    p.mirror_lo = p.mirror_hi = vec4(2.0 * dot(s.normal, v) * s.normal - v, 0.0);
    return p;
}

// What a point light of colour `color` at c gives the surface point s (seen along v), as
// shade_light shades it; `d` receives c - s.position. 0 where c is behind the surface.
vec3 point_light(Surface s, vec3 v, vec3 c, vec3 color, FrameParams frame, out vec3 d) {
    d = c - s.position;
    float r = length(d);
    vec3 l = r > 0.0 ? d / r : s.normal;  // as shade_light
    return shade_direct(s, v, l, distance_attenuation(r, frame) * color, frame);
}

// S x for the spread S of one channel, its texels a = (Sxx, Syy, Szz, .), b = (Sxy, Sxz, Syz, .).
vec3 spread_times(vec4 a, vec4 b, vec3 x) {
    return vec3(dot(vec3(a.x, b.x, b.y), x), dot(vec3(b.x, a.y, b.z), x), dot(vec3(b.y, b.z, a.z), x));
}

// The diffuse light of node k's lights beyond their representative c's, to second order, per
// channel (docs/methods.md, "deferred-tree"). One light of colour L at p gives the point x with normal
// n the diffuse radiance L beta rho g(p), g(p) = n.(p - x) / |p - x|^3 (inverse-square, p in front
// of x); about c, with d = c - x, r = |d| (GpuNodeSpread's moments F and S),
//   sum L_i g(p_i) ~ L g(c) + grad g . F + tr(H S) / 2,
//   grad g = n / r^3 - 3 (n.d) d / r^5,
//   tr(H S) = -6 n.S.d / r^5 - 3 (n.d) tr(S) / r^5 + 15 (n.d) d.S.d / r^7.
// For lights that all face one way, `emitter` = n_e (a planar emitter's samples, GpuNodeCone's
// w = 1; else 0), the kernel holds the emitter's cosine too: g(p) = -(n.d)(n_e.d) / r^4 (both
// cosines positive), and with A = n.d, B = n_e.d,
//   grad g = -(B n + A n_e) / r^4 + 4 A B d / r^6,
//   tr(H S) = -2 n.S.n_e / r^4 + 8 (B n + A n_e).S.d / r^6 + 4 A B tr(S) / r^6 - 24 A B d.S.d / r^8.
// The first term is the centroid's light; this returns beta rho (grad g . F + tr(H S) / 2).
vec3 cluster_correction(Surface s, uint k, vec3 d, vec3 emitter, FrameParams frame) {
    bool planar = spec_oriented && emitter != vec3(0.0);
    float r2 = dot(d, d), n_dot_d = dot(s.normal, d), e_dot_d = dot(emitter, d);
    float inv3 = 1.0 / (r2 * sqrt(r2)), inv5 = inv3 / r2, inv7 = inv5 / r2;
    float inv4 = 1.0 / (r2 * r2), inv6 = inv4 / r2, inv8 = inv6 / r2;
    vec3 mixed = e_dot_d * s.normal + n_dot_d * emitter;
    vec3 grad = planar ? -mixed * inv4 + (4.0 * n_dot_d * e_dot_d * inv6) * d : s.normal * inv3 - (3.0 * n_dot_d * inv5) * d;
    vec4 first_z = node_spread(k, 6u);
    vec3 term;
    for (uint ch = 0u; ch < 3u; ++ch) {
        vec4 a = node_spread(k, 2u * ch), b = node_spread(k, 2u * ch + 1u);
        vec3 spread_d = spread_times(a, b, d);
        float trace_h_s;
        if (planar)
            trace_h_s = -2.0 * dot(s.normal, spread_times(a, b, emitter)) * inv4 + 8.0 * dot(mixed, spread_d) * inv6 +
                        4.0 * n_dot_d * e_dot_d * (a.x + a.y + a.z) * inv6 -
                        24.0 * n_dot_d * e_dot_d * dot(d, spread_d) * inv8;
        else
            trace_h_s = -6.0 * dot(s.normal, spread_d) * inv5 - 3.0 * n_dot_d * (a.x + a.y + a.z) * inv5 +
                        15.0 * n_dot_d * dot(d, spread_d) * inv7;
        term[ch] = dot(grad, vec3(a.w, b.w, first_z[ch])) + 0.5 * trace_h_s;
    }
    return frame.weights.y * s.albedo * term;
}

// Node k's lights all face one way (GpuNodeCone's w = 1 exactly, which no wider cone rounds to):
// that way, its cone's axis; else 0.
vec3 planar_emitter(uint k) {
    if (!spec_oriented || cut.oriented == 0u) return vec3(0.0);
    vec4 cone = node_cone(k);
    return cone.w == 1.0 ? cone.xyz : vec3(0.0);
}

// A cut's entry of type LIGHT_CLUSTER: node k's representative (position_range.xyz, k in .w) as a
// light of the node's colour (for a planar emitter's samples, with their cosine), plus
// cluster_correction.
vec3 shade_cluster(Surface s, vec3 v, vec4 position_range, vec4 color_type, FrameParams frame) {
    vec3 d;
    uint k = uint(position_range.w);
    vec3 first = point_light(s, v, position_range.xyz, color_type.rgb, frame, d);
    vec3 emitter = planar_emitter(k);
    if (emitter == vec3(0.0)) return first + cluster_correction(s, k, d, emitter, frame);
    float r = length(d);
    float cosine = max(-dot(emitter, r > 0.0 ? d / r : s.normal), 0.0);
    return first * cosine + cluster_correction(s, k, d, emitter, frame);
}

// c^e for 0 <= c <= 1, with 0^0 = 1.
float lobe_power(float c, float e) { return e == 0.0 ? 1.0 : c <= 0.0 ? 0.0 : exp2(e * log2(c)); }

// The greatest s^a sin^b, sin = sqrt(1 - s^2), over s in [s_lo, s_hi] (0 <= s_lo <= s_hi <= 1): it
// rises to s^2 = a / (a + b) and falls after; where a < 0 (then s_lo > 0) it falls throughout.
float lobe_peak(float s_lo, float s_hi, float a, float b) {
    float s = a < 0.0 ? s_lo : a + b > 0.0 ? clamp(sqrt(a / (a + b)), s_lo, s_hi) : s_hi;
    return lobe_power(s, a) * lobe_power(sqrt(max(1.0 - s * s, 0.0)), b);
}

// Phong's specular part of node k's lights against its representative's, to first order: one light
// at p gives, per unit of colour and of gamma rho_s, h(p) = g(p) B(p), g = n.(p - x) / |p - x|^3,
// B = max(s, 0)^m, s = u.w (u the unit direction to p, w = 2 (n.v) n - v), so that
//   |sum L_i h(p_i) - L h(c)| <= |grad h| |F| + |H h| tr(S) / 2
// over the box (Taylor's theorem to first order; B has a Lipschitz gradient for m >= 2, or where
// s > 0 over the box). |grad s| = sin / r and |H s| <= (1 + sin) / r^2 (its eigenvalues are s and
// (s +- sqrt(s^2 + 4 sin^2)) / 2), with the bounds of g (cluster_error), give at the box's least
// distance r, s in [s_lo, s_hi] (s^(m-j) <= s^(m_lo-j) for m >= m_lo):
//   |grad h| <= (2 s^m + m s^(m-1) sin) / r^3,
//   |H h| <= (6 s^m + m s^(m-1) (1 + 5 sin) + |m (m - 1)| s^(m-2) sin^2) / r^4,
// each product at its greatest over [s_lo, s_hi] (lobe_peak): where the lobe is steep, s^m is
// small. The margin covers exp2 and log2's float error, which grows with m. Returns the two
// bounds, or -1 where they do not hold (Blinn-Phong, or m < 2 where s may be <= 0); g's bounds
// need the box in front of every normal, which the caller checks.
vec2 specular_derivative_bounds(TileSurface t, NodeBounds b, FrameParams frame) {
    float m_lo = t.albedo_lo.w, m = t.albedo_hi.w, s_lo = b.lobe.x, s_hi = b.lobe.y, r = b.d_min;
    if (specular_model(frame) != SPECULAR_PHONG || (m > 0.0 && m_lo < 2.0 && s_lo <= 0.0)) return vec2(-1.0);
    float p0 = lobe_peak(s_lo, s_hi, m_lo, 0.0), p1 = lobe_peak(s_lo, s_hi, m_lo - 1.0, 0.0);
    float p1_sine = lobe_peak(s_lo, s_hi, m_lo - 1.0, 1.0), p2_sine2 = lobe_peak(s_lo, s_hi, m_lo - 2.0, 2.0);
    float gradient = (2.0 * p0 + m * p1_sine) / (r * r * r);
    float hessian = (6.0 * p0 + m * (p1 + 5.0 * p1_sine) + max(m * (m - 1.0), 0.25) * p2_sine2) / (r * r * r * r);
    return (1.001 + 1e-6 * m) * vec2(gradient, hessian);
}

// That remainder of node k (colour L), per channel; -1 where it does not hold.
vec3 specular_remainder(TileSurface t, uint k, vec3 color, NodeBounds b, FrameParams frame) {
    if (!spec_specular_term) return vec3(0.0);
    vec2 derivatives = specular_derivative_bounds(t, b, frame);
    if (derivatives.x < 0.0) return vec3(-1.0);
    vec4 first_z = node_spread(k, 6u), third = node_spread(k, 7u);
    vec3 error;
    for (uint ch = 0u; ch < 3u; ++ch) {
        vec4 a = node_spread(k, 2u * ch), c = node_spread(k, 2u * ch + 1u);
        // |F| and tr(S) of the moments before their rounding (|tr| <= sqrt(3) x Frobenius).
        float first = length(vec3(a.w, c.w, first_z[ch])) + first_z.w * color[ch];
        float spread = a.x + a.y + a.z + 1.7320508 * third.w * color[ch];
        error[ch] = derivatives.x * first + 0.5 * derivatives.y * spread;
    }
    error *= frame.weights.z * t.specular_hi.rgb;
    return any(isinf(error)) || any(isnan(error)) ? vec3(-1.0) : error;
}

// The error bound of shade_cluster's estimate of node k (colour L) over the surface t, whose
// bounds `b` are; -1 where it does not hold. The diffuse kernel g is smooth away from x, and is
// the model's (its cosine unclamped, its attenuation uncapped) where the whole box lies in front
// of every normal of t and no nearer than MIN_LIGHT_DISTANCE. Then Taylor's theorem along the
// segment from c to each light (inside the box) leaves, per channel, with r the least distance
// from t to the box,
//   |sum L_i g(p_i) - (L g(c) + grad g . F + tr(H S) / 2)| <= sum L_i |D^3 g| |p_i - c|^3 / 6
//                                                        <= 4 T / r^5:
// g = -n . grad(1 / r), and the k-th derivative of 1 / |x - p| along any line is at most
// k! / r^(k+1) (the Legendre expansion), so |D^3 g| <= 24 / r^5, |H| <= 6 / r^4 and
// |grad g| <= 2 / r^3; the last two bound what the moments' rounding to float changes
// (2 dF / r^3 + 3 sqrt(3) dS / r^4). Times beta rho; the specular part keeps the centroid's light,
// with the smaller of its interval bound and specular_remainder.
//
// For a planar emitter's samples (`planar`, the node's lights facing one way, and `emitter_least`
// the least of their cosine over the boxes, which must be > 0 for the kernel to be smooth), g has
// the emitter's cosine in it: g = -(1/2) d.M.d / r^4, M = n n_e^T + n_e n^T, whose eigenvalues'
// magnitudes sum to 2; for each term (e.d)^2 / r^4, the derivatives of 1 / r^2 along a line,
// at most (k + 1)! / r^(k+2), give |D^3| <= 264 / r^5, |H| <= 38 / r^4, |grad| <= 6 / r^3, so
// the remainder is 44 T / r^5 and the rounding 6 dF / r^3 + 33 dS / r^4. The specular part keeps
// its interval bound.
vec3 cluster_error(TileSurface t, uint k, vec3 color, NodeBounds b, bool planar, float emitter_least,
                   FrameParams frame) {
    if (attenuation_model(frame) != ATTENUATION_INVERSE_SQUARE || b.cosine_dots.x <= 0.0 ||
        b.d_min <= float(MIN_LIGHT_DISTANCE) || (planar && emitter_least <= 0.0))
        return vec3(-1.0);
    float r = b.d_min;
    vec4 third = node_spread(k, 7u);
    vec2 gradient_hessian = planar ? vec2(6.0, 33.0) : vec2(2.0, 5.2);
    vec3 rounding =
        color * ((gradient_hessian.x * node_spread(k, 6u).w + gradient_hessian.y * third.w / r) / (r * r * r));
    vec3 diffuse = (planar ? 44.0 : 4.0) * third.rgb / (r * r * r * r * r) + rounding;
    vec3 specular = color * (b.specular_most - b.specular_least);
    vec3 lobe = planar ? vec3(-1.0) : specular_remainder(t, k, color, b, frame);
    if (lobe.x >= 0.0) specular = min(specular, lobe);
    vec3 error = frame.weights.y * t.albedo_hi.rgb * diffuse + specular;
    return any(isinf(error)) || any(isnan(error)) ? vec3(-1.0) : error;
}

// What a walk of the tree does with node k over the surface t (depth first, from the root):
#define NODE_SKIP 0u    // nothing of it reaches t (empty, out of every light's reach, or behind
                        // every normal): exactly 0
#define NODE_TAKE 1u    // one light, or lights it may stand for: `position_range` and
                        // `color_type` receive the cut's entry, `estimate` what it gives the point
                        // s (seen along v), `error` its error bound over t
#define NODE_REFINE 2u  // walk its children instead
// A node of more lights is taken where, in every channel, its bound (of the better of the two
// estimates, the one with the smaller sum of bounds) is at most `threshold` or `share` x its
// estimate at s. A walk at a fixed threshold refines the nodes of the greatest bounds first, as
// a priority queue would (Lightcuts), and takes nearly the queue's cut: the walks use it to
// spend the budget (walk_cut); `share` alone gives a cut that knows no scale, for a first guess
// of the radiance.
uint judge_node(TileSurface t, Surface s, vec3 v, uint k, vec3 threshold, float share, FrameParams frame,
                out vec4 position_range, out vec4 color_type, out vec3 estimate, out vec3 error) {
    position_range = color_type = vec4(0.0);
    estimate = error = vec3(0.0);
    vec4 lo_reach = node_texel(k, 2u), hi_count = node_texel(k, 3u);
    if (hi_count.w == 0.0) return NODE_SKIP;  // an empty leaf
    // Lights that all end before the surface contribute exactly 0 there.
    if (lo_reach.w > 0.0 && box_distance(t, lo_reach.xyz, hi_count.xyz) >= lo_reach.w) return NODE_SKIP;
    NodeBounds b = radiance_bounds(t, lo_reach.xyz, hi_count.xyz, frame);
    if (all(equal(b.most, vec3(0.0)))) return NODE_SKIP;
    position_range = node_texel(k, 0u);
    color_type = node_texel(k, 1u);
    if (hi_count.w == 1.0) {  // a light: itself, exactly
        uint reached = 0u;
        estimate = shade_light(s, v, position_range, color_type, frame, reached);
        return NODE_TAKE;
    }
    // Oriented lights give between the least and the greatest emitter cosine times that, and so
    // does the representative: of the cone's axis where every light is oriented, else isotropic
    // (cosine 1). Only isotropic lights have the Taylor estimate.
    bool isotropic = true, planar = false;
    vec2 cosine = vec2(1.0);
    if (spec_oriented && cut.oriented != 0u) {  // compiled out where no light is oriented
        vec4 cone = node_cone(k);
        isotropic = cone.w > 1.5;
        planar = cone.w == 1.0;
        cosine = isotropic ? vec2(1.0) : emitter_bounds(t, lo_reach.xyz, hi_count.xyz, cone);
        if (cosine.y <= 0.0) return NODE_SKIP;  // every light faces away from every point of t
        b.most *= cosine.y;
        b.specular_most *= cosine.y;
        b.least *= cosine.x;
        b.specular_least *= cosine.x;
    }
    if (lo_reach.w != TREE_REACH_UNLIMITED) {
        // Lights with a range: the window falls with the distance and rises with the range, so one
        // of these lights anywhere in the box gives between least x w(d_max, shortest range) and
        // most x w(d_min, longest) (1 where some have none), and so does the representative with
        // the shortest range (position_range.w), which the cut takes as a light.
        float most = lo_reach.w > 0.0 ? range_window(b.d_min, lo_reach.w) : 1.0;
        float least = range_window(b.d_max, position_range.w);
        uint reached = 0u;
        estimate = shade_light(s, v, position_range, color_type, frame, reached);
        error = color_type.rgb * (b.most * most - b.least * least);
        return all(lessThanEqual(error, max(threshold, share * estimate))) ? NODE_TAKE : NODE_REFINE;
    }
    vec3 d;
    estimate = point_light(s, v, position_range.xyz, color_type.rgb, frame, d);
    if (!isotropic) estimate *= emitter_cosine(color_type, length(d) > 0.0 ? normalize(d) : s.normal);
    error = color_type.rgb * (b.most - b.least);
    vec3 taylor = isotropic || planar ? cluster_error(t, k, color_type.rgb, b, planar, cosine.x, frame) : vec3(-1.0);
    if (taylor.x >= 0.0 && taylor.x + taylor.y + taylor.z < error.x + error.y + error.z) {
        estimate += cluster_correction(s, k, d, planar ? node_cone(k).xyz : vec3(0.0), frame);
        error = taylor;
        position_range.w = float(k);
        color_type.w = float(LIGHT_CLUSTER);
    }
    return all(lessThanEqual(error, max(threshold, share * estimate))) ? NODE_TAKE : NODE_REFINE;
}

// The node a depth-first walk visits after node k, whose subtree it has done with (taken or
// skipped), or 0 when the walk is over: up past every right child (an odd index), then to the right
// sibling. A complete tree needs no stack for this (llvmpipe keeps an indexed array in memory,
// per lane). A node it refines is followed by its left child, 2k.
uint next_after_subtree(uint k) {
    k >>= uint(findLSB(~k));
    return k == 0u ? 0u : k + 1u;
}

// Walks the tree depth first over the surface t (the point s, seen along v, for the estimates) and
// takes the cut judge_node's rule gives; with `copy`, hands entry i of it to cut_entry(slot + i,
// position_range, color_type) (declared by the includer). Returns the entries taken, or
// capacity + 1 where the cut outgrew `capacity` or the walk `visits` (counted on from its value)
// passed max_visits; `estimate` receives the sum of the estimates at s, `bound` of the bounds.
// The same inputs take the same path: a copy walk takes what a count walk counted.
uint walk_cut(TileSurface t, Surface s, vec3 v, vec3 threshold, float share, bool copy, uint slot, uint capacity,
              inout uint visits, uint max_visits, out vec3 estimate, out vec3 bound) {
    estimate = bound = vec3(0.0);
    if (cut.point_lights == 0u) return 0u;
    uint taken = 0u;
    for (uint k = 1u; k != 0u;) {
        if (++visits > max_visits) return capacity + 1u;
        vec4 position_range, color_type;
        vec3 node_estimate, node_error;
        uint judged = judge_node(t, s, v, k, threshold, share, frame, position_range, color_type, node_estimate, node_error);
        if (judged == NODE_REFINE) {  // the left child is walked first
            k = 2u * k;
            continue;
        }
        if (judged == NODE_TAKE) {
            if (taken == capacity) return capacity + 1u;
            if (copy) cut_entry(slot + taken, position_range, color_type);
            estimate += node_estimate;
            bound += node_error;
            ++taken;
        }
        k = next_after_subtree(k);
    }
    return taken;
}

// Whether a cut whose bounds sum to `bound` is within E at a pixel it estimates at `radiance`
// (the ambient term and the parallel lights included, which are exact): the exact radiance is at
// least radiance - bound, so the relative error is at most bound / (radiance - bound).
bool bound_holds(vec3 radiance, vec3 bound, FrameParams frame) {
    return all(lessThanEqual(bound, tree_error(frame) * (radiance - bound)));
}

// That relative bound, the greatest over the channels (0 for an exact sum).
float relative_bound(vec3 radiance, vec3 bound) {
    vec3 lower = radiance - bound;
    vec3 relative = mix(vec3(0.0), bound / max(lower, vec3(1e-30)), greaterThan(bound, vec3(0.0)));
    return max(relative.x, max(relative.y, relative.z));
}
