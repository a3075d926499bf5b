// Struct layouts and constants shared by GLSL and C++: each is defined once, here.
// Included by the shaders (GLSL 4.60) and by src/render (C++20, through GLM).
#ifndef SHADELAB_SHARED_H
#define SHADELAB_SHARED_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
namespace shared {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
#endif

#define SPECULAR_PHONG 0
#define SPECULAR_BLINN_PHONG 1

#define ATTENUATION_NONE 0
#define ATTENUATION_INVERSE_SQUARE 1
#define ATTENUATION_POLYNOMIAL 2

#define LIGHT_POINT 0
#define LIGHT_DIRECTIONAL 1

// A point light closer than this to the shaded point is treated as this far away, so that
// 1/r^2 stays finite (<= 1e8) when a light sits on a surface. The CPU model uses the same value.
#define MIN_LIGHT_DISTANCE 1e-4

// Screen tiles: the lighting pass shades one tile per workgroup, with the tile's light list.
// 8x8 measured best on lavapipe (docs/benchmarks.md): against 16x16 the lists are tighter
// (fewer pairs out of range) and a workgroup's invocations fit in fewer SIMD rows.
#define TILE_SIZE 8
// The culling is hierarchical: a coarse tile is COARSE_TILE_TILES x COARSE_TILE_TILES tiles;
// every light is tested against each coarse tile, and each tile only against its coarse tile's list.
#define COARSE_TILE_TILES 4
// Light indices a coarse tile's list holds. The tiles of a coarse tile reached by more lights are
// tested against every light instead: no light is ever dropped.
#define TILE_LIGHT_CAPACITY 1024
// The pool that holds every tile's list (two texels a light) is sized for this many lights per
// tile on average, 8x the 32 per pixel the many-lights benchmark aims at: on a GPU it must not
// take gigabytes. Lists may be longer than the average (or than TILE_LIGHT_CAPACITY).
#define POOL_LIGHTS_PER_TILE 256
// Where a tile's lights are (TileList.list.z). The pool holds the lists of all tiles; a tile that
// finds it full falls back to its coarse tile's list (exact too: a superset, in the same order,
// whose extra lights contribute exactly 0), and only where that overflowed as well to every light.
#define TILE_LIST_POOL 0u    // `count` lights from entry `offset` of the pool
#define TILE_LIST_COARSE 1u  // `count` light indices from entry `offset` of the coarse lists
#define TILE_LIST_ALL 2u     // every light
#define TILE_LIST_TREE 3u    // deferred-tree, a tile whose cut did not fit: each pixel takes a cut
                             // of its own (lighting.comp), or where that does not fit either
                             // every light (`count`, from 0)
// llvmpipe (lavapipe) stops a shader invocation's loops after this many iterations in total,
// shared by every loop of the shader (LP_MAX_TGSI_LOOP_ITERATIONS in gallivm), without a word:
// the lights after that are silently dropped. No invocation may come near it on any input.
#define LLVMPIPE_LOOP_LIMIT 65535
// So every loop over lights runs over at most this many per dispatch: the lighting pass, the
// coarse and fine culling and the forward pass split the lights into ranges of this size, one
// dispatch or draw each, accumulating (LightRange, FineCullStep). 16384 leaves room below the limit for the culling's
// two walks over a list (count, then copy) and the short loops beside them.
#define LIGHTS_PER_DISPATCH 16384u
// Slices by distance from the camera, each with its own box, per tile: slicing keeps a silhouette
// tile (a sphere in front of a far floor) from becoming one box that spans both.
#define CULL_SLICES 2
// Workgroup of the culling steps that run one invocation per tile or per coarse tile.
#define CULL_GROUP 8

// Specialisation constants (ids): what a scene does not use is compiled out of the lighting pass.
// Each *_RUNTIME value keeps the choice at run time, read from FrameParams (the unspecialised
// pipeline, kept to measure what specialisation buys).
#define SPEC_SPECULAR_MODEL 0   // SPECULAR_PHONG | SPECULAR_BLINN_PHONG | SPECULAR_RUNTIME
#define SPEC_ATTENUATION 1      // ATTENUATION_* | ATTENUATION_RUNTIME
#define SPEC_FOG 2              // 0 = compiled out, 1 = at run time
#define SPEC_SPECULAR_TERM 3    // 0 = gamma or every rho_s is zero: compiled out, 1 = evaluated
#define SPEC_AMBIENT 4          // 0 = alpha or L_indirect is zero: compiled out, 1 = evaluated
#define SPEC_DIRECTIONAL 5      // 0 = no parallel lights: the light-type test is compiled out
#define SPEC_TILED 6            // lighting pass: 0 = every pixel loops over all lights, 1 = over its tile's list
                                // (the culling's, or the light tree's cut)
#define SPEC_FORWARD_MODE 7     // forward pass: FORWARD_FLAT | FORWARD_GOURAUD | FORWARD_PHONG
#define SPEC_ALBEDO_TEXTURE 8   // 0 = no object has a texture: rho is the material's, no sampling
#define SPEC_COUNT 9
#define FORWARD_FLAT 0          // per vertex, the provoking (first) vertex's colour over the triangle
#define FORWARD_GOURAUD 1       // per vertex, colours interpolated
#define FORWARD_PHONG 2         // positions and normals interpolated, per fragment
#define SPECULAR_RUNTIME 2
#define ATTENUATION_RUNTIME 3

// The lights one dispatch or draw of a split pass evaluates (push constant): entries [x, y) of the
// light list (or of a tile's list). z = 1 on the pass's first range, which starts from the ambient
// term and replaces the output; later ranges add to it. w = 1 on the last (the lighting pass applies
// fog there; the forward pass weighs each range by the fog factor instead).
struct LightRange {
    uvec4 range;
};

// One dispatch of the fine culling step (push constant): the candidates of `candidates.range`
// (its z = 1 on the first range), and what it does: CULL_COUNT, CULL_COPY or both.
#define CULL_COUNT 1u
#define CULL_COPY 2u
struct FineCullStep {
    LightRange candidates;
    uvec4 phase;  // x
};

// The viewer's pictures (shaders/present*.comp): the lit image, G-buffer channels, statistics.
#define VIEW_LIT 0
#define VIEW_POSITION 1
#define VIEW_NORMAL 2
#define VIEW_ALBEDO 3
#define VIEW_SPECULAR 4
#define VIEW_SHININESS 5
#define VIEW_EVALUATIONS 6  // light evaluations per covered pixel, per tile (heat map)
#define VIEW_EFFICIENCY 7   // evaluations in range over evaluations, per tile (heat map)
#define VIEW_DIFFERENCE 8   // |method - deferred-naive| over the image's mid level, log scale (heat map)
#define VIEW_COUNT 9

// Per-frame constants, one uniform buffer (std140: only vec4-sized members, no padding rules to trip on).
struct FrameParams {
    mat4 view_proj;         // world -> clip (Vulkan clip space: y down, depth 0..1)
    vec4 camera_position;   // xyz
    vec4 ambient;           // rgb = L_indirect
    vec4 weights;           // x = alpha, y = beta, z = gamma
    vec4 attenuation;       // x = kc, y = kl, z = kq (polynomial model)
    vec4 fog_color;         // rgb
    vec4 fog_range;         // x = start, y = end
    vec4 background;        // rgb
    uvec4 modes;            // x = SPECULAR_*, y = ATTENUATION_*, z = fog enabled (0/1), w = light count
    uvec4 extent;           // x = width, y = height
    vec4 far_field;         // x = E, the light tree's relative error bound (deferred-tree)
};

// One light as two RGBA32F texels of a uniform texel buffer (lavapipe reads texel buffers faster
// than indexed SSBO loads, which it scalarises).
// The first texel is all that the culling tests read.
struct GpuLight {
    vec4 position_range;  // xyz = position (point) or unit direction towards the light (directional);
                          // w = range, 0 = reaches everywhere (unlimited, and every directional light)
    vec4 color_type;      // rgb = L_i (colour x intensity); w = LIGHT_*
};

// Material of one draw in the G-buffer and forward passes (push constant); rho is multiplied by
// the draw's albedo texture (a 1x1 white one when it has none).
struct GpuMaterial {
    vec4 albedo;              // rgb = rho
    vec4 specular_shininess;  // rgb = rho_s, w = m
};

// Push constants of one forward draw: its material and the lights it evaluates.
struct ForwardDraw {
    GpuMaterial material;
    LightRange lights;
};

// Per-workgroup counters of the lighting pass: light–pixel evaluations and, of those, pairs
// where the pixel lies within the light's range; and the pixels with a surface.
struct TileStats {
    uvec4 counts;  // x = evaluated, y = in range, z = covered pixels, w = pixels whose own cut
                   // (TILE_LIST_TREE) did not fit: shaded with every light
};

// The boxes of one tile's surface points (camera-relative), one per depth slice; an empty slice has
// lo > hi, which no light of limited range reaches (the culling steps skip tiles without surface,
// so that the lights of unlimited range are not listed there either).
struct TileBounds {
    vec4 lo[CULL_SLICES];  // xyz
    vec4 hi[CULL_SLICES];  // xyz
};

// One tile's light list (pool entries are two texels per light, as GpuLight).
struct TileList {
    uvec4 list;  // x = offset, y = count, z = TILE_LIST_*; w: the culling's own bookkeeping
};

// The light tree (deferred-tree, docs/methods.md): a complete binary tree over the point lights,
// node k's children 2k and 2k + 1, the root at 1, the leaves from `leaf_base` (a power of two) on,
// one light each or empty. Four RGBA32F texels a node: the first two are a GpuLight, so that a leaf
// the cut takes is copied into a tile's list as it is and shaded by phong.glsl like any light.
struct GpuTreeNode {
    vec4 position_range;  // xyz = intensity-weighted centroid of its lights; w = the light's range
                          // (a leaf), 0 otherwise
    vec4 color_type;      // rgb = summed L_i; w = LIGHT_POINT
    vec4 lo_reach;        // xyz = lower corner of its lights' positions; w = TREE_REACH_* or,
                          // when > 0, every light has a range and this is the longest
    vec4 hi_count;        // xyz = upper corner; w = its lights (0: an empty leaf)
};
#define TREE_NODE_TEXELS 4
// The spread of node k's lights about its centroid c, weighted as the centroid is: the symmetric
// matrix S = sum w (p - c)(p - c)^T / sum w, for the second-order term of their diffuse light
// (light_tree.glsl, cluster_scale); zero for a leaf. In the same texel buffer, after all the
// nodes (node_spread): read only for the nodes a cut takes, so the walks' nodes stay packed.
struct GpuNodeSpread {
    vec4 diagonal;  // xyz = S_xx, S_yy, S_zz; w = trace(S)
    vec4 off;       // xyz = S_xy, S_xz, S_yz; w = 0
};
#define TREE_SPREAD_TEXELS 2
// A tile's cut scales a node's colour by what its descendants this many levels down give the
// tile's middle pixel (light_tree.glsl, cluster_scale), where the node's box is larger than
// CLUSTER_SCALE_RATIO x its centroid's distance from that pixel; elsewhere by the node's own
// spread's term. First each descendant was taken with its own spread's term; so measured on
// many_lights (4096 lights, 640x360, E = 0.3), light cut pass and FLIP against the exact image:
//   the node's own term everywhere                        86 ms   FLIP 0.0139
//   four levels down everywhere                          138 ms        0.0090
//   four levels down where the ratio passes 0.25         121 ms        0.0089
//                                           0.35     112-137 ms        0.0090
//                                           0.5          106 ms        0.0110
//   five levels down (0.25)                              142 ms        0.0084
//   six levels down (0.25)                               163 ms        0.0082
// With the scale's wider range (light_tree.glsl, cluster_scale), at 1280x720 and E = 0.5: FLIP
// 0.0096 four levels down (0.35), 0.0109 three, 0.0122 two; ratio 0.25 0.0094, 0.45 0.0102.
// Descendants as their centroids alone instead of with their own spread's terms (1280x720, FLIP
// against the exact lighting): five levels down 0.0093 at E = 0.7 and 0.0098 at 0.8 (with the
// spread's terms 0.0079, 0.0090 and 0.0096 at 0.5, 0.7 and 0.8); six levels down 0.0069 at 0.5,
// 0.0086 at 0.8 and 0.0095 at 1.0, where the cut is 43 entries instead of four levels' 69 at 0.5.
#define CLUSTER_SCALE_DEPTH 6
#define CLUSTER_SCALE_RATIO 0.35
// At most this many descendants read per tile, for the loop limit (128 near nodes at six levels);
// after them, each node by its own term.
#define CLUSTER_SCALE_EVALUATIONS 8192
#define TREE_REACH_UNLIMITED 0.0  // every light reaches everywhere: the node may stand for them
#define TREE_REACH_MIXED -1.0     // some lights have a range, some not: only ever refined
// Lights a tile's cut may take (nodes, lights, and the parallel lights). A cut that needs more is
// not taken: the tile is shaded with every light, exactly, and counted (tiles.overflow).
#define CUT_CAPACITY 1024
// Nodes one tile's search may visit (it walks twice: the cut counted, then copied): the loop
// limit holds.
#define CUT_VISITS 16384
// The level of the tree whose nodes give the lower bound of a pixel's radiance (8 nodes) for the
// tiles' cuts; the cut pass adds the middle pixel's own, from OWN_CUT_BOUND_LEVEL.
#define CUT_BOUND_LEVEL 3
// The same for a pixel's own cut (TILE_LIST_TREE), walked once, and for a tile's middle pixel
// (128 nodes). For the own cuts on many_lights at 4096 lights, E = 0.02, 640x360, `render
// --frames 3` took 6.8, 4.7, 4.7 and 4.8 s of CPU with levels 5, 7, 8 and 9, and 8.0 s with two
// walks from level 3 as a tile's.
#define OWN_CUT_BOUND_LEVEL 7
// A pixel's own cut takes a node where its error is at most this share of E x the pixel's lower
// bound. That bound is tight (the pixel itself, 128 nodes), so the nodes use their budget as a
// tile's, bounded from a looser reference, do not, and their errors add up. On many_lights the
// largest relative error was, at the full E, 1.5 E (640x360, 4096 lights, E = 0.01); at half,
// 0.75 E at 640x360 (E = 0.02) but 1.13 E at 1280x720 (E = 0.01); at a quarter 0.76 E there,
// as much as the tiles' cuts alone make (the first version's), for 7% more lighting time.
#define OWN_CUT_ERROR_SHARE 0.25

// What the cut needs of one tile's surface (tile_surface.comp): boxes around its points, unit
// normals, mirrored view directions (2 (n.v) n - v) and reflectances, and a lower bound of its
// brightest pixel's radiance; an empty position box (lo > hi) marks a tile without surface, an
// empty normal box one without direct light.
struct TileSurface {
    vec4 radiance;                // rgb: the greatest of its pixels' lower bounds (the cut's reference)
    vec4 lo, hi;                  // xyz, camera-relative positions
    vec4 normal_lo, normal_hi;    // xyz
    vec4 mirror_lo, mirror_hi;    // xyz
    vec4 albedo_lo, albedo_hi;    // rgb = rho; w = shininess m
    vec4 specular_lo, specular_hi;  // rgb = rho_s
    // The covered pixel nearest the tile's middle, as the lighting pass reads it: where the cut
    // scales a node's colour for the spread of its lights (light_tree.glsl, cluster_scale).
    vec4 middle_position;  // xyz; w = 1 (0 where the tile has no surface)
    vec4 middle_normal;    // xyz; w = shininess m
    vec4 middle_albedo;    // rgb = rho
    vec4 middle_specular;  // rgb = rho_s
};

// Push constant of both steps of the cut pass, and part of the lighting pass's.
struct TreeCut {
    uvec4 tree;  // x = leaf_base, y = point lights (in the tree), z = lights in all (the parallel
                 // ones follow the point lights in the light buffer)
};

// Push constant of one dispatch of the lighting pass.
struct LightingStep {
    LightRange range;
    TreeCut cut;  // deferred-tree's tree, for the pixels' own cuts; zero for the other methods
};

#ifdef __cplusplus
static_assert(sizeof(GpuTreeNode) == 16 * TREE_NODE_TEXELS, "GpuTreeNode is four RGBA32F texels");
static_assert(sizeof(GpuNodeSpread) == 16 * TREE_SPREAD_TEXELS, "GpuNodeSpread is two RGBA32F texels");
static_assert(sizeof(TileSurface) == 240, "TileSurface");
static_assert(sizeof(TreeCut) == 16, "TreeCut push constant");
// (Two walks, the middle pixel's lower bound, the copy of the parallel lights, and the scale_nodes
// loop: CUT_CAPACITY entries, each one estimate or its share of CLUSTER_SCALE_EVALUATIONS.)
static_assert(2 * CUT_VISITS + (1 << OWN_CUT_BOUND_LEVEL) + 3 * CUT_CAPACITY + CLUSTER_SCALE_EVALUATIONS + 256 <
                  LLVMPIPE_LOOP_LIMIT,
              "the cut stays under the loop limit");
static_assert(TILE_SIZE * TILE_SIZE * ((1 << CUT_BOUND_LEVEL) + 2) < LLVMPIPE_LOOP_LIMIT,
              "the tile's lower bound stays under the loop limit");
static_assert(CUT_CAPACITY <= LIGHTS_PER_DISPATCH, "a cut is lit in one dispatch");
static_assert((1 << OWN_CUT_BOUND_LEVEL) + CUT_VISITS + CUT_CAPACITY + LIGHTS_PER_DISPATCH < LLVMPIPE_LOOP_LIMIT,
              "a pixel's own cut (its lower bound, the walk, the parallel lights) and the fallback to "
              "every light of the first range stay under the loop limit");
static_assert(sizeof(LightingStep) == 32, "LightingStep push constant");
static_assert(sizeof(TileBounds) == 32 * CULL_SLICES, "TileBounds");
static_assert(sizeof(TileList) == 16, "TileList");
static_assert(sizeof(TileStats) == 16, "TileStats");
static_assert(sizeof(FrameParams) == 64 + 9 * 16 + 16, "FrameParams layout must match std140");
static_assert(sizeof(GpuLight) == 32, "GpuLight is two RGBA32F texels");
static_assert(sizeof(GpuMaterial) == 32, "GpuMaterial push constant");
static_assert(sizeof(LightRange) == 16, "LightRange push constant");
static_assert(sizeof(ForwardDraw) == 48, "ForwardDraw push constant");
static_assert(sizeof(FineCullStep) == 32, "FineCullStep push constant");
// The longest loops: the fine culling walks a range twice when one dispatch counts and copies;
// the rest of each shader loops a few hundred times at most (the per-light loop over the
// CULL_SLICES boxes is unrolled: tests/test_light_count_limits.cpp walks 16384 candidates at once).
static_assert(2 * LIGHTS_PER_DISPATCH + 1024 < LLVMPIPE_LOOP_LIMIT, "the fine culling stays under the loop limit");
}  // namespace shared
#endif

#endif
