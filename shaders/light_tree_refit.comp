#version 460
#extension GL_GOOGLE_include_directive : require
// The light tree refitted to lights that moved, its topology kept (render/light_tree_refit_pass.h):
// one dispatch a level, from the leaves up, one invocation a node. Each node gets what the host's
// build gives it (render/light_tree.cpp, TreeBuilder::summarise) from the lights its leaves hold
// now: box, summed colour, representative, count, ranges, and the moments about the
// representative in double, rounded to float with what the rounding may change. A node of at most
// 2^TREE_REFIT_DIRECT_HEIGHT leaves sums over its leaves, as the host does; a higher one moves its
// children's moments (kept in double) to its own representative: F and S exactly, and T, which
// does not move, bounded from above by |d + e|^3 <= (|d| + |e|)^3 (docs/methods.md).
#include "shared.h"

layout(local_size_x = TREE_REFIT_GROUP) in;

layout(set = 0, binding = 0) uniform samplerBuffer lights;  // GpuLight: two texels a light
layout(set = 0, binding = 1, std430) readonly buffer LeafLights {
    uint leaf_light[];  // leaf slot -> light index; NO_LIGHT for an empty leaf
};
// The tree's texel buffer as two storage buffers, each within maxStorageBufferRange (128 MiB on
// lavapipe: the nodes of a million lights fill it).
layout(set = 0, binding = 2, std430) buffer TreeNodes {
    vec4 node[];  // GpuTreeNode
};
layout(set = 0, binding = 3, std430) buffer TreeSpreads {
    vec4 spread[];  // GpuNodeSpread, after the nodes
};
layout(set = 0, binding = 4, std430) buffer Moments {
    double moment[];  // TREE_REFIT_RECORD a node, for the nodes at TREE_REFIT_DIRECT_HEIGHT and above
};
layout(push_constant) uniform Push {
    TreeRefitLevel level;
};

const uint NO_LIGHT = 0xFFFFFFFFu;

uint node_texel(uint k, uint i) { return TREE_NODE_TEXELS * k + i; }
uint spread_texel(uint k, uint i) { return TREE_SPREAD_TEXELS * k + i; }

// The nearest float at or above x >= 0, as render/light_tree.cpp's rounded_up.
float rounded_up(double x) {
    float f = float(x);
    return double(f) < x ? uintBitsToFloat(floatBitsToUint(f) + 1u) : f;
}

// What a node's lights add up to, before their moments.
struct Sums {
    vec3 lo, hi;
    dvec3 color, weighted, plain;
    double weight;
    uint count;
    float reach, shortest;  // the longest and the shortest range of the lights that have one
    bool limited, unlimited;
    vec4 single_position, single_color;  // the light, where there is one
};

Sums no_sums() {
    Sums s;
    s.lo = vec3(3e38);
    s.hi = vec3(-3e38);
    s.color = s.weighted = s.plain = dvec3(0.0);
    s.weight = 0.0;
    s.count = 0u;
    s.reach = 0.0;
    s.shortest = 3e38;
    s.limited = s.unlimited = false;
    s.single_position = s.single_color = vec4(0.0);
    return s;
}

void add_light(inout Sums s, uint light) {
    vec4 position = texelFetch(lights, int(2u * light)), color = texelFetch(lights, int(2u * light + 1u));
    s.lo = min(s.lo, position.xyz);
    s.hi = max(s.hi, position.xyz);
    dvec3 c = dvec3(color.rgb);
    double w = c.r + c.g + c.b;
    s.color += c;
    s.weighted += w * dvec3(position.xyz);
    s.plain += dvec3(position.xyz);
    s.weight += w;
    if (position.w > 0.0) {
        s.reach = max(s.reach, position.w);
        s.shortest = min(s.shortest, position.w);
        s.limited = true;
    } else {
        s.unlimited = true;
    }
    s.count += 1u;
    s.single_position = position;
    s.single_color = color;
}

// The intensity-weighted centroid clamped into the box (the light itself for one).
vec3 representative(Sums s) {
    if (s.count == 1u) return s.single_position.xyz;
    dvec3 centre = s.weight > 0.0 ? s.weighted / s.weight : s.plain / double(s.count);
    return clamp(vec3(centre), s.lo, s.hi);
}

struct Moments3 {
    dvec3 first[3], diagonal[3], off[3];
    dvec3 third;
};

Moments3 no_moments() {
    Moments3 m;
    for (uint ch = 0u; ch < 3u; ++ch) m.first[ch] = m.diagonal[ch] = m.off[ch] = dvec3(0.0);
    m.third = dvec3(0.0);
    return m;
}

void write_node(uint k, Sums s, vec3 rep) {
    if (s.count == 0u) {
        for (uint i = 0u; i < TREE_NODE_TEXELS; ++i) node[node_texel(k, i)] = vec4(0.0);
        return;
    }
    float reach_w = s.limited && s.unlimited ? TREE_REACH_MIXED : s.limited ? s.reach : TREE_REACH_UNLIMITED;
    float type = s.count == 1u ? s.single_color.w : float(LIGHT_POINT);
    vec3 color = s.count == 1u ? s.single_color.rgb : vec3(s.color);
    node[node_texel(k, 0u)] = vec4(rep, s.limited ? s.shortest : 0.0);
    node[node_texel(k, 1u)] = vec4(color, type);
    node[node_texel(k, 2u)] = vec4(s.lo, reach_w);
    node[node_texel(k, 3u)] = vec4(s.hi, float(s.count));
}

// GpuNodeSpread of node k (k < leaf_base): the moments in float and the rounding's bounds per unit
// of each channel's colour; zero for fewer than two lights.
void write_spread(uint k, Sums s, Moments3 m) {
    if (s.count < 2u) {
        for (uint i = 0u; i < TREE_SPREAD_TEXELS; ++i) spread[spread_texel(k, i)] = vec4(0.0);
        return;
    }
    double first_rounding = 0.0, spread_rounding = 0.0;
    vec3 first_z;
    for (uint ch = 0u; ch < 3u; ++ch) {
        vec3 f = vec3(m.first[ch]), dg = vec3(m.diagonal[ch]), of = vec3(m.off[ch]);
        spread[spread_texel(k, 2u * ch)] = vec4(dg, f.x);
        spread[spread_texel(k, 2u * ch + 1u)] = vec4(of, f.y);
        first_z[ch] = f.z;
        if (s.color[ch] <= 0.0) continue;
        first_rounding = max(first_rounding, length(dvec3(f) - m.first[ch]) / s.color[ch]);
        dvec3 e = dvec3(dg) - m.diagonal[ch], o = dvec3(of) - m.off[ch];
        spread_rounding = max(spread_rounding, sqrt(dot(e, e) + 2.0 * dot(o, o)) / s.color[ch]);
    }
    spread[spread_texel(k, 6u)] = vec4(first_z, rounded_up(first_rounding));
    spread[spread_texel(k, 7u)] =
        vec4(rounded_up(m.third.x), rounded_up(m.third.y), rounded_up(m.third.z), rounded_up(spread_rounding));
}

void write_record(uint k, Sums s, Moments3 m) {
    uint at = TREE_REFIT_RECORD * k;
    for (uint i = 0u; i < 3u; ++i) {
        moment[at + i] = s.color[i];
        moment[at + 4u + i] = s.weighted[i];
        moment[at + 7u + i] = s.plain[i];
        moment[at + 37u + i] = m.third[i];
    }
    moment[at + 3u] = s.weight;
    for (uint ch = 0u; ch < 3u; ++ch)
        for (uint i = 0u; i < 3u; ++i) {
            moment[at + 10u + 3u * ch + i] = m.first[ch][i];
            moment[at + 19u + 3u * ch + i] = m.diagonal[ch][i];
            moment[at + 28u + 3u * ch + i] = m.off[ch][i];
        }
}

// A leaf: its light as the light buffer holds it, or empty.
void refit_leaf(uint k) {
    uint light = leaf_light[k - level.leaf_base];
    Sums s = no_sums();
    if (light != NO_LIGHT) add_light(s, light);
    write_node(k, s, s.single_position.xyz);
}

// A node of at most 2^TREE_REFIT_DIRECT_HEIGHT leaves: two passes over them, as the host's build.
void refit_from_leaves(uint k) {
    uint first = k << level.height, last = (k + 1u) << level.height;
    Sums s = no_sums();
    for (uint leaf = first; leaf < last; ++leaf) {
        uint light = leaf_light[leaf - level.leaf_base];
        if (light != NO_LIGHT) add_light(s, light);
    }
    vec3 rep = representative(s);
    Moments3 m = no_moments();
    if (s.count > 1u)
        for (uint leaf = first; leaf < last; ++leaf) {
            uint light = leaf_light[leaf - level.leaf_base];
            if (light == NO_LIGHT) continue;
            vec3 p = texelFetch(lights, int(2u * light)).xyz;
            dvec3 c = dvec3(texelFetch(lights, int(2u * light + 1u)).rgb);
            dvec3 d = dvec3(p) - dvec3(rep);
            double d2 = dot(d, d);
            for (uint ch = 0u; ch < 3u; ++ch) {
                m.first[ch] += c[ch] * d;
                m.diagonal[ch] += c[ch] * d * d;
                m.off[ch] += c[ch] * dvec3(d.x * d.y, d.x * d.z, d.y * d.z);
            }
            m.third += c * (d2 * sqrt(d2));
        }
    write_node(k, s, rep);
    write_spread(k, s, m);
    if (level.height == TREE_REFIT_DIRECT_HEIGHT) write_record(k, s, m);
}

// A higher node: its children's sums, and their moments moved from their representatives to its.
void refit_from_children(uint k) {
    Sums s = no_sums();
    uint child_count[2];
    vec3 child_rep[2];
    for (uint i = 0u; i < 2u; ++i) {
        uint c = 2u * k + i;
        vec4 position_range = node[node_texel(c, 0u)], lo_reach = node[node_texel(c, 2u)];
        vec4 hi_count = node[node_texel(c, 3u)];
        child_count[i] = uint(hi_count.w);
        child_rep[i] = position_range.xyz;
        if (child_count[i] == 0u) continue;
        s.lo = min(s.lo, lo_reach.xyz);
        s.hi = max(s.hi, hi_count.xyz);
        if (lo_reach.w == TREE_REACH_MIXED) {
            s.limited = s.unlimited = true;
            s.shortest = min(s.shortest, position_range.w);
        } else if (lo_reach.w > 0.0) {
            s.limited = true;
            s.reach = max(s.reach, lo_reach.w);
            s.shortest = min(s.shortest, position_range.w);
        } else {
            s.unlimited = true;
        }
        s.count += child_count[i];
        s.single_position = position_range;
        s.single_color = node[node_texel(c, 1u)];
        uint at = TREE_REFIT_RECORD * c;
        for (uint j = 0u; j < 3u; ++j) {
            s.color[j] += moment[at + j];
            s.weighted[j] += moment[at + 4u + j];
            s.plain[j] += moment[at + 7u + j];
        }
        s.weight += moment[at + 3u];
    }
    vec3 rep = representative(s);
    Moments3 m = no_moments();
    if (s.count > 1u)
        for (uint i = 0u; i < 2u; ++i) {
            if (child_count[i] == 0u) continue;
            uint at = TREE_REFIT_RECORD * (2u * k + i);
            dvec3 e = dvec3(child_rep[i]) - dvec3(rep);  // each light's d = p - rep is its d_child + e
            double e_length = length(e);
            for (uint ch = 0u; ch < 3u; ++ch) {
                double c = moment[at + ch];
                dvec3 f = dvec3(moment[at + 10u + 3u * ch], moment[at + 11u + 3u * ch], moment[at + 12u + 3u * ch]);
                dvec3 dg = dvec3(moment[at + 19u + 3u * ch], moment[at + 20u + 3u * ch], moment[at + 21u + 3u * ch]);
                dvec3 of = dvec3(moment[at + 28u + 3u * ch], moment[at + 29u + 3u * ch], moment[at + 30u + 3u * ch]);
                m.first[ch] += f + c * e;
                m.diagonal[ch] += dg + 2.0 * e * f + c * e * e;
                m.off[ch] += of + dvec3(e.y * f.x + e.x * f.y, e.z * f.x + e.x * f.z, e.z * f.y + e.y * f.z) +
                             c * dvec3(e.x * e.y, e.x * e.z, e.y * e.z);
                // sum L |d + e|^3 <= sum L (|d| + |e|)^3 = T + 3|e| tr S + 3|e|^2 sum L|d| + L |e|^3,
                // sum L|d| <= sqrt(L tr S) (Cauchy-Schwarz).
                double trace = dg.x + dg.y + dg.z;
                m.third[ch] += moment[at + 37u + ch] + 3.0 * e_length * trace +
                               3.0 * e_length * e_length * sqrt(max(c * trace, 0.0)) + c * e_length * e_length * e_length;
            }
        }
    write_node(k, s, rep);
    write_spread(k, s, m);
    write_record(k, s, m);
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= level.count) return;
    uint k = level.first + i;
    if (level.height == 0u)
        refit_leaf(k);
    else if (level.height <= TREE_REFIT_DIRECT_HEIGHT)
        refit_from_leaves(k);
    else
        refit_from_children(k);
}
