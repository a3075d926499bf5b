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
using uint = std::uint32_t;
#endif

#define SPECULAR_PHONG 0
#define SPECULAR_BLINN_PHONG 1

#define ATTENUATION_NONE 0
#define ATTENUATION_INVERSE_SQUARE 1
#define ATTENUATION_POLYNOMIAL 2

#define LIGHT_POINT 0
#define LIGHT_DIRECTIONAL 1
// An entry of a deferred-tree cut that stands for a node's lights (light_tree.glsl, shade_cluster):
// its centroid's light plus the second-order term of their spread. position_range.w = the node.
#define LIGHT_CLUSTER 2
// A point light with an emitter normal (scene::PointLight::normal): color_type.w is the float whose
// bits are those of LIGHT_ORIENTED plus its octahedral code a x NORMAL_CODE_STEPS + b
// (scene/area_lights.h): at least LIGHT_ORIENTED, finite (below 1e38), and never converted to an
// integer, only compared as a float and read as bits.
#define LIGHT_ORIENTED 16
#define NORMAL_CODE_STEPS 32000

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
// deferred-tree's cuts are longer (a few hundred entries at E = 0.05 on many_lights): its pool
// holds this many per tile on average.
#define CUT_POOL_PER_TILE 512
// Where a tile's lights are (TileList.list.z). The pool holds the lists of all tiles; a tile that
// finds it full falls back to its coarse tile's list (exact too: a superset, in the same order,
// whose extra lights contribute exactly 0), and only where that overflowed as well to every light.
#define TILE_LIST_POOL 0u    // `count` lights from entry `offset` of the pool
#define TILE_LIST_COARSE 1u  // `count` light indices from entry `offset` of the coarse lists
#define TILE_LIST_ALL 2u     // every light
#define TILE_LIST_TREE 3u    // deferred-tree, from OWN_CUT_MIN_LIGHTS point lights on, a tile
                             // whose cut did not fit: each pixel takes a cut of its own
                             // (lighting.comp), or where that does not fit either every light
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
#define SPEC_ORIENTED 9         // 0 = every point light is isotropic: the emitter cosine is compiled out
#define SPEC_COUNT 10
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
#define VIEW_ERROR_BOUND 9  // deferred-tree's proven bound of |tree - exact| / exact, log scale (heat map)
#define VIEW_COUNT 10
// The heat maps' colours at 0, 1/4, 1/2, 3/4 and 1, dark blue through cyan, green and yellow to
// red, linear between them: present.comp's heat() and the overlay's colour bar.
#define HEAT_STOP_0 0.05, 0.05, 0.45
#define HEAT_STOP_1 0.0, 0.75, 1.0
#define HEAT_STOP_2 0.1, 0.85, 0.2
#define HEAT_STOP_3 1.0, 0.9, 0.0
#define HEAT_STOP_4 0.9, 0.05, 0.05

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
    uvec4 extent;           // x = width, y = height, z = 1 where some point light is oriented
    vec4 far_field;         // x = E, the light tree's per-pixel relative error bound (deferred-tree)
};

#ifndef __cplusplus
// FrameParams' lanes by name, for the shaders (its block keeps vec4-sized members).
uint light_count(FrameParams f) { return f.modes.w; }
bool fog_enabled(FrameParams f) { return f.modes.z != 0u; }
float tree_error(FrameParams f) { return f.far_field.x; }
bool oriented_lights(FrameParams f) { return f.extent.z != 0u; }
#endif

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
    uvec4 counts;  // x = evaluated, y = in range, z = covered pixels, w = deferred-tree's pixels
                   // shaded with every light (their tile's cut or their own did not fit or hold)
    // deferred-tree: the pixels that took a cut of their own (their tile's cut did not fit, or its
    // bound did not hold there), and the nodes they visited
    uint own_cut_pixels;
    uint own_cut_visits;
    uint continued;  // 1 where the tile went on past the first light range (TileContinuation), any method
    uint unused;
};

// The tiles whose pixels go on past the lighting pass's first light range (deferred,
// deferred-tree): the first range lists them, and the later ranges are dispatched over them alone
// (vkCmdDispatchIndirect), so that a frame whose lists and cuts fit in one range costs one
// dispatch, whatever the light count. Followed by the listed tiles' indices (uint each).
struct TileContinuation {
    uvec4 dispatch;  // xyz: VkDispatchIndirectCommand (x = tiles listed, y = z = 1)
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
    vec4 bound;  // deferred-tree, a cut in the pool: rgb = the sum of its nodes' error bounds, which
                 // hold at every pixel of the tile (light_tree.glsl, judge_node)
};

// The light tree (deferred-tree, docs/methods.md): a complete binary tree over the point lights,
// node k's children 2k and 2k + 1, the root at 1, the leaves from `leaf_base` (a power of two) on,
// one light each or empty. Four RGBA32F texels a node: the first two are a GpuLight, so that a leaf
// the cut takes is copied into a tile's list as it is and shaded by phong.glsl like any light.
struct GpuTreeNode {
    vec4 position_range;  // xyz = intensity-weighted centroid of its lights; w = the light's range
                          // (a leaf), the shortest of its lights' ranges, or 0 where none has one
    vec4 color_type;      // rgb = summed L_i; w = LIGHT_POINT
    vec4 lo_reach;        // xyz = lower corner of its lights' positions; w = TREE_REACH_* or,
                          // when > 0, every light has a range and this is the longest
    vec4 hi_count;        // xyz = upper corner; w = its lights (0: an empty leaf)
};
#define TREE_NODE_TEXELS 4
// What the estimate of node k's lights and its error bound need beyond the box: per channel ch,
// the moments of the lights p_i (colours L_i) about the node's representative c (position_range),
//   first  F_ch = sum L_i,ch (p_i - c)                 (0 at the centroid of lights of one colour)
//   spread S_ch = sum L_i,ch (p_i - c)(p_i - c)^T      (symmetric)
//   third  T_ch = sum L_i,ch |p_i - c|^3
// rounded to float, and what that rounding may change, per unit of the channel's summed colour
// L_ch: `first_z.w` x L_ch bounds |F_ch - float(F_ch)|, `third.w` x L_ch the Frobenius norm of
// S_ch - float(S_ch) (a channel without light has moments of exactly 0). Only for the nodes
// above the leaves (k < leaf_base; a leaf, one light, has none). In the same texel buffer, after
// all the nodes (node_spread): read only for the nodes a walk may take, so the walks' nodes stay
// packed. light_tree.glsl (cluster_correction, cluster_error) says what
// they estimate and bound.
struct GpuNodeSpread {
    vec4 channel[6];  // [2 ch] = (S_ch xx, yy, zz, F_ch.x), [2 ch + 1] = (S_ch xy, xz, yz, F_ch.y)
    vec4 first_z;     // (F_r.z, F_g.z, F_b.z, rounding of F)
    vec4 third;       // (T_r, T_g, T_b, rounding of S)
};
#define TREE_SPREAD_TEXELS 8
// The emitter normals of node k's lights (k < leaf_base; after the spreads, only where some light
// is oriented, TreeCut.oriented): every light's normal is within the angle acos(w) of the unit
// axis xyz (w = 1 exactly: every light faces the axis, a planar emitter's samples), or w is
// CONE_ISOTROPIC (no light is oriented: each emits alike every way) or CONE_ANY (isotropic and
// oriented lights both, or normals every way).
struct GpuNodeCone {
    vec4 cone;
};
#define CONE_ISOTROPIC 2.0
#define CONE_ANY -2.0
#define TREE_REACH_UNLIMITED 0.0  // every light reaches everywhere: the node may stand for them
#define TREE_REACH_MIXED -1.0     // some lights have a range, some not: only ever refined
// Lights a tile's cut may take (nodes, lights, and the parallel lights). A cut that needs more is
// not taken: the tile is shaded with every light, exactly, and counted (tiles.overflow).
#define CUT_CAPACITY 1024
// Nodes each walk of a tile's cut may visit, and the most that all the walks of a pixel's own cut
// may visit together: the loop limit holds.
#define TILE_WALK_VISITS 8192
#define OWN_CUT_VISITS 32768
// And a pixel's walks visit no more nodes than the tree has point lights over this
// (lighting.comp, own_cut_budget): a visit costs about 7.5 light evaluations (OWN_CUT_MIN_LIGHTS),
// so walks that fail cost about twice what the pixel then spends on every light.
#define OWN_CUT_LIGHTS_PER_VISIT 4u
// What a tile's walks may visit together, from its first to its last (not the copy): two nodes a
// point light, as many as one walk of the whole tree (light_cut.comp, tile_walk_budget). A
// visit costs about 7.5 light evaluations (OWN_CUT_MIN_LIGHTS), so the walks of a tile that ends
// up taking every light cost at most a quarter of what its 64 pixels then spend on the lights.
#define TILE_WALK_VISITS_PER_LIGHT 2u
// How the walks spend the bound (light_tree.glsl, walk_cut). A first walk takes each node whose
// bound is at most CUT_GUESS_SHARE x E x its own estimate: a short cut, whose estimate is the
// scale G of the radiance. Then walks at a fixed threshold, CUT_THRESHOLD x E x G per node, and
// a quarter of that in each walk after, until the bounds' sum holds: for a tile, within
// TILE_CUT_MARGIN x E at its middle pixel (so that its dimmer pixels may prove it too), at most
// TILE_CUT_WALKS walks; for a pixel's own cut, within E, at most OWN_CUT_WALKS (the first, where
// its tile's cut was shaded, from that cut's sum as G, without a first walk). A pixel's walks
// may be many: their visits are bounded together, and a pixel whose guess G is far from its
// radiance needs more quarterings than a tile's.
#define CUT_GUESS_SHARE 8.0
#define CUT_THRESHOLD 0.01
#define TILE_CUT_MARGIN 0.5
#define TILE_CUT_WALKS 3
#define OWN_CUT_WALKS 8
// A pixel's own walk judges each node it visits (bounds, estimate): about 7.5 light evaluations a
// node, and 1900 nodes a pixel on many_lights at E = 0.05 (4096 lights, 640x360, lavapipe), 10000
// at 16384 lights. So a tile whose cut fails, and a pixel that cannot prove its tile's cut, take
// every light where there are fewer point lights than this.
#define OWN_CUT_MIN_LIGHTS 65536u

// What the cut needs of one tile's surface (tile_surface.comp): boxes around its points, unit
// normals, mirrored view directions (2 (n.v) n - v) and reflectances; an empty position box
// (lo > hi) marks a tile without surface, an empty normal box one without direct light.
struct TileSurface {
    vec4 lo, hi;                    // xyz, camera-relative positions
    vec4 normal_lo, normal_hi;      // xyz
    vec4 mirror_lo, mirror_hi;      // xyz
    vec4 albedo_lo, albedo_hi;      // rgb = rho; w = shininess m
    vec4 specular_lo, specular_hi;  // rgb = rho_s
    // The covered pixel nearest the tile's middle, as the lighting pass reads it: where the cut's
    // walks estimate what a node gives the tile (light_cut.comp).
    vec4 middle_position;  // xyz; w = 1 (0 where the tile has no surface)
    vec4 middle_normal;    // xyz; w = shininess m
    vec4 middle_albedo;    // rgb = rho
    vec4 middle_specular;  // rgb = rho_s
};

// Push constant of one level of the light tree's refit (light_tree_refit.comp): the `count` nodes
// from `first` on, `height` levels above the leaves, of a tree of `leaf_base` leaves.
struct TreeRefitLevel {
    uint leaf_base;
    uint first;
    uint count;
    uint height;
};
// The refit sums a node of up to 2^TREE_REFIT_DIRECT_HEIGHT leaves over its leaves, as the host's
// build does (two passes of at most 1024 lights: far below llvmpipe's loop limit); a higher node
// from its children's moments in double (TREE_REFIT_RECORD doubles a node: the colour, the weight,
// the weighted and the plain sums of positions, then F, the diagonal and the off-diagonal of S
// per channel, and T).
#define TREE_REFIT_DIRECT_HEIGHT 10u
#define TREE_REFIT_RECORD 40u
#define TREE_REFIT_GROUP 64u

// Push constant of both steps of the cut pass, and part of the lighting pass's.
struct TreeCut {
    uint leaf_base;     // the node index of the first leaf
    uint point_lights;  // the lights in the tree
    uint lights;        // lights in all: the parallel ones follow the point lights in the light buffer
    uint oriented;      // 1: some light is oriented, and the tree holds its nodes' cones (GpuNodeCone)
};

// Push constant of one dispatch of the lighting pass.
struct LightingStep {
    LightRange range;
    TreeCut cut;  // deferred-tree's tree, for the pixels' own cuts; zero for the other methods
    uvec4 workgroups;  // x = 1: workgroup k shades the k-th tile TileContinuation lists; 0: tile k
};

#ifdef __cplusplus
static_assert(sizeof(GpuTreeNode) == 16 * TREE_NODE_TEXELS, "GpuTreeNode is four RGBA32F texels");
static_assert(sizeof(GpuNodeSpread) == 16 * TREE_SPREAD_TEXELS, "GpuNodeSpread is eight RGBA32F texels");
static_assert(sizeof(TileSurface) == 224, "TileSurface");
static_assert(sizeof(TreeCut) == 16, "TreeCut push constant");
// (The first walk, the threshold walks, the copy walk; the parallel lights at the middle pixel,
// and their copy.)
static_assert((2 + TILE_CUT_WALKS) * TILE_WALK_VISITS + 2 * CUT_CAPACITY + 256 < LLVMPIPE_LOOP_LIMIT,
              "the cut stays under the loop limit");
static_assert(CUT_CAPACITY <= LIGHTS_PER_DISPATCH, "a cut is lit in one dispatch");
static_assert(2 * CUT_CAPACITY + OWN_CUT_VISITS + LIGHTS_PER_DISPATCH + 256 < LLVMPIPE_LOOP_LIMIT,
              "a pixel's tile's cut, its parallel lights, its own walks and the fallback to every light "
              "of the first range stay under the loop limit");
static_assert(sizeof(LightingStep) == 48, "LightingStep push constant");
static_assert(sizeof(TileContinuation) == 16, "TileContinuation");
static_assert(sizeof(TileBounds) == 32 * CULL_SLICES, "TileBounds");
static_assert(sizeof(TileList) == 32, "TileList");
static_assert(sizeof(TileStats) == 32, "TileStats");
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
