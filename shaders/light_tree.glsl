// Bounds of what the lights in a box give a surface (TileSurface: a tile's boxes, or one pixel as
// a surface of one point), and the decision of the tree's walks built on them: for the tiles' cuts
// (light_cut.comp), the pixels' lower bounds (tile_surface.comp) and the pixels' own cuts where a
// tile's did not fit (lighting.comp). Include after shared.h and phong.glsl, and after declaring
// `nodes`, the tree (GpuTreeNode, then GpuNodeSpread, in a samplerBuffer), and `cut` (TreeCut).

// Texel `i` of node k, and texel `i` of its spread (after the 2 x leaf_base nodes).
vec4 node_texel(uint k, uint i) { return texelFetch(nodes, int(TREE_NODE_TEXELS * k + i)); }
vec4 node_spread(uint k, uint i) {
    return texelFetch(nodes, int(2u * TREE_NODE_TEXELS * cut.tree.x + TREE_SPREAD_TEXELS * k + i));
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

// The pixel as a surface of one point, read as the lighting pass reads it (lighting.comp's
// shade_pixel): every box is the pixel's own value.
TileSurface pixel_surface(Surface s, vec3 v) {
    TileSurface p;
    p.radiance = vec4(0.0);
    p.lo = p.hi = vec4(s.position, 0.0);
    p.albedo_lo = p.albedo_hi = vec4(s.albedo, s.shininess);
    p.specular_lo = p.specular_hi = vec4(s.specular, 0.0);
    p.normal_lo = p.normal_hi = vec4(s.normal, 0.0);
    p.mirror_lo = p.mirror_hi = vec4(2.0 * dot(s.normal, v) * s.normal - v, 0.0);
    return p;
}

// At least what the pixel `p` receives: its ambient term and, from each node of the tree's level
// `level` whose lights all reach everywhere, the least that a light anywhere in its box gives.
vec3 radiance_lower_bound(TileSurface p, uint level, FrameParams frame) {
    vec3 total = spec_ambient ? frame.weights.x * p.albedo_lo.rgb * frame.ambient.rgb : vec3(0.0);
    if (cut.tree.y == 0u) return total;
    uint first = min(1u << level, cut.tree.x);
    for (uint k = first; k < 2u * first; ++k) {
        vec4 lo_reach = node_texel(k, 2u), hi_count = node_texel(k, 3u);
        if (hi_count.w == 0.0 || lo_reach.w != TREE_REACH_UNLIMITED) continue;
        vec3 least, most;
        radiance_bounds(p, lo_reach.xyz, hi_count.xyz, frame, least, most);
        total += node_texel(k, 1u).rgb * least;
    }
    return total;
}

// The spread of a node's lights (docs/methods.md, "The spread of a node's lights"). One light of
// colour L at p gives the point x with normal n the diffuse radiance L beta rho g(p),
// g(p) = h(r) n.(p - x), r = |p - x|, h(r) = att(r) / r. Lights of summed colour L spread about
// their centroid c with spread S (GpuNodeSpread) give, to second order (the first vanishes at c),
//   L [g(c) + tr(H S) / 2],  H the Hessian of g at c,
//   tr(H S) = 2 h' n.S.l + (n.l) [(r h'' - h') l.S.l + h' tr(S)],  l = (c - x) / r.
// The centroid alone, g(c), lacks the second term, and lacks it alike on neighbouring pixels: a
// bias (darker, with lights over a floor) that FLIP sees before the cut's other errors. For an
// isotropic spread and att = 1 / r^2 the term is 0 (the Lambertian kernel is harmonic); the
// nodes of lights over a floor are flat.

// h'(r) and r h''(r) - h'(r) of h(r) = att(r) / r = 1 / Q(r), Q = r (k0 + k1 r + k2 r^2), for
// r >= MIN_LIGHT_DISTANCE. `att`: att(r), which gives inverse-square's without a division.
vec2 falloff_slopes(float r, float att, FrameParams frame) {
    uint model = attenuation_model(frame);
    if (model == ATTENUATION_INVERSE_SQUARE) return vec2(-3.0, 15.0) * (att * att);  // h = r^-3
    vec3 k = model == ATTENUATION_POLYNOMIAL ? frame.attenuation.xyz : vec3(1.0, 0.0, 0.0);
    float q = r * (k.x + r * (k.y + r * k.z)), q1 = k.x + r * (2.0 * k.y + 3.0 * r * k.z), q2 = 2.0 * k.y + 6.0 * r * k.z;
    return vec2(-q1, 2.0 * r * q1 * q1 / q - r * q2 + q1) / (q * q);
}

// What a point light of colour `color` at c gives the surface point s (seen along v), as
// shade_light shades it; `l` receives the direction to it, `r` its distance (at least
// MIN_LIGHT_DISTANCE) and `att` its attenuation. 0 where c is behind the surface.
vec3 point_light(Surface s, vec3 v, vec3 c, vec3 color, FrameParams frame, out vec3 l, out float r, out float att) {
    vec3 d = c - s.position;
    r = length(d);
    l = r > 0.0 ? d / r : s.normal;  // as shade_light
    r = max(r, float(MIN_LIGHT_DISTANCE));
    att = distance_attenuation(r, frame);
    return shade_direct(s, v, l, att * color, frame);
}

// The spread's term above for node k of colour `color`, whose centroid lies from the surface
// point s in direction l, at distance r and attenuation att (as point_light gives them): 0 behind
// (an empty node, of colour 0, gives 0 too) and for a leaf, which is one light.
vec3 spread_term(Surface s, uint k, vec3 color, vec3 l, float r, float att, FrameParams frame) {
    float n_dot_l = dot(s.normal, l);
    if (n_dot_l <= 0.0 || k >= cut.tree.x) return vec3(0.0);
    vec4 diagonal = node_spread(k, 0u), off = node_spread(k, 1u);
    vec3 spread_l = vec3(dot(vec3(diagonal.x, off.x, off.y), l), dot(vec3(off.x, diagonal.y, off.z), l),
                         dot(vec3(off.y, off.z, diagonal.z), l));
    vec2 h = falloff_slopes(r, att, frame);
    float trace_h_s = 2.0 * h.x * dot(s.normal, spread_l) + n_dot_l * (h.y * dot(l, spread_l) + h.x * diagonal.w);
    if (isnan(trace_h_s) || isinf(trace_h_s)) return vec3(0.0);  // h' or h'' past float's range
    return 0.5 * trace_h_s * frame.weights.y * s.albedo * color;
}

// How many levels below node k cluster_scale reads, asked for `depth`: no deeper than the leaves.
uint scale_depth(uint k, uint depth) { return min(depth, uint(findMSB(cut.tree.x) - findMSB(k))); }

// The factor by which a tile's cut t scales the colour of node k (lights of colour L, summed, at
// centroid c) so that, as a point light at c, it gives the surface point s (seen along v) what its
// lights give: per channel estimate / first, `first` being what c alone gives and `estimate` what
// k's 2^depth descendants `depth` levels down (scale_depth) give as point lights at their own
// centroids. Together they carry the spread, the specular and the clamped cosine of k's parts;
// at depth 0, k's own second-order term (its centroid's light plus spread_term) stands in. Six
// levels of centroids measured closer than four levels of second-order terms for the same cut
// (docs/methods.md, "The scale from a node's descendants"). 1 where c gives s nothing.
// The factor f is held to where the node's error stays within its budget by either of two
// arguments, whichever allows more:
// - |f - 1| <= slack (judge_node's): f L errs by at most L (most - least) + |f - 1| L most;
// - f L at c gives every point of t no less than L least and no more than L most, the bounds of
//   what one light anywhere in k's box gives there (radiance_bounds), which hold what k's lights
//   give too: it errs by at most L (most - least). With c's own bounds over t, least_c and
//   most_c, that is f in [least / least_c, most / most_c] (c lies in k's box, so the range
//   holds 1). It is the wider one for a node near its tile, whose budget the box's own bound
//   may nearly spend; it is computed only where the estimate leaves the first.
// And f >= 0: a node's lights never take light away.
vec3 cluster_scale(TileSurface t, Surface s, vec3 v, uint k, vec3 slack, uint depth, FrameParams frame) {
    vec3 l, c = node_texel(k, 0u).xyz, color = node_texel(k, 1u).rgb;
    float r, att;
    vec3 first = point_light(s, v, c, color, frame, l, r, att);  // 0 behind: factor 1
    if (all(equal(first, vec3(0.0)))) return vec3(1.0);
    vec3 estimate = vec3(0.0);
    if (depth == 0u) {  // k's own second-order light, from its centroid's
        estimate = first + spread_term(s, k, color, l, r, att, frame);
    } else {
        uint below = k << depth;
        for (uint j = below; j < below + (1u << depth); ++j) {
            vec3 l_j;
            float r_j, att_j;
            estimate += point_light(s, v, node_texel(j, 0u).xyz, node_texel(j, 1u).rgb, frame, l_j, r_j, att_j);
        }
    }
    vec3 scale = estimate / max(first, vec3(1e-30));
    if (any(isnan(scale)) || any(isinf(scale))) return vec3(1.0);
    vec3 lo = 1.0 - slack, hi = 1.0 + slack;
    if (any(lessThan(scale, lo)) || any(greaterThan(scale, hi))) {
        vec3 least, most, least_c, most_c;
        radiance_bounds(t, node_texel(k, 2u).xyz, node_texel(k, 3u).xyz, frame, least, most);
        radiance_bounds(t, c, c, frame, least_c, most_c);
        lo = min(lo, mix(vec3(0.0), least / max(least_c, vec3(1e-30)), greaterThan(least_c, vec3(0.0))));
        hi = max(hi, mix(hi, most / max(most_c, vec3(1e-30)), greaterThan(most_c, vec3(0.0))));
    }
    return mix(vec3(1.0), max(clamp(scale, lo, hi), vec3(0.0)), greaterThan(first, vec3(0.0)));
}

// What a walk of the tree does with node k over the surface t (depth first, from the root):
#define NODE_SKIP 0u    // nothing of it reaches t (empty, out of every light's reach, or behind
                        // every normal): exactly 0
#define NODE_TAKE 1u    // one light, or lights it may stand for: its error, at most colour x
                        // (most - least), is at most `budget` in every channel
#define NODE_REFINE 2u  // walk its children instead
// `color_type` receives its second texel, and `slack`, for a node of more lights it takes, how far
// its colour may be scaled (cluster_scale) and its error stay within the budget: a point light of
// colour f L errs by at most L (most - least) + |f - 1| L most.
uint judge_node(TileSurface t, uint k, vec3 budget, FrameParams frame, out vec4 color_type, out vec3 slack) {
    color_type = vec4(0.0);
    slack = vec3(0.0);
    vec4 lo_reach = node_texel(k, 2u), hi_count = node_texel(k, 3u);
    if (hi_count.w == 0.0) return NODE_SKIP;  // an empty leaf
    // Lights that all end before the surface contribute exactly 0 there.
    if (lo_reach.w > 0.0 && box_distance(t, lo_reach.xyz, hi_count.xyz) >= lo_reach.w) return NODE_SKIP;
    vec3 least, most;
    radiance_bounds(t, lo_reach.xyz, hi_count.xyz, frame, least, most);
    if (all(equal(most, vec3(0.0)))) return NODE_SKIP;
    color_type = node_texel(k, 1u);
    // Lights with a range keep their window: a node stands only for lights that reach everywhere.
    if (lo_reach.w != TREE_REACH_UNLIMITED) return hi_count.w == 1.0 ? NODE_TAKE : NODE_REFINE;
    if (hi_count.w == 1.0) return NODE_TAKE;  // a light: itself, exactly
    vec3 spare = budget - color_type.rgb * (most - least);
    if (any(lessThan(spare, vec3(0.0)))) return NODE_REFINE;
    vec3 brightest = color_type.rgb * most;
    slack = mix(vec3(0.0), spare / max(brightest, vec3(1e-30)), greaterThan(brightest, vec3(0.0)));
    return NODE_TAKE;
}

// The node a depth-first walk visits after node k, whose subtree it has done with (taken or
// skipped), or 0 when the walk is over: up past every right child (an odd index), then to the right
// sibling. A complete tree needs no stack for this (llvmpipe keeps an indexed array in memory,
// per lane). A node it refines is followed by its left child, 2k.
uint next_after_subtree(uint k) {
    k >>= uint(findLSB(~k));
    return k == 0u ? 0u : k + 1u;
}
