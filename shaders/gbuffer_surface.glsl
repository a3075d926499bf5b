// The G-buffer as the passes that shade from it read it (lighting.comp, tile_surface.comp): its
// four images at bindings 1-4 (after the frame's uniform block at 0), and a pixel's Surface decoded
// from them in one place, so that the light cut bounds exactly what the lighting pass shades.
// Include after shared.h and phong.glsl, with GBUFFER_GEOMETRY_FORMAT defined (rgba32f or
// rgba16f: the G-buffer precision of the variant, CMakeLists.txt compiles both).
#ifndef GBUFFER_SURFACE_GLSL
#define GBUFFER_SURFACE_GLSL

#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 2, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_normal;
layout(set = 0, binding = 3, rgba16) uniform readonly image2D g_albedo;
layout(set = 0, binding = 4, rgba16) uniform readonly image2D g_specular;

// The surface at `pixel`, whose position (w: coverage, nonzero here) the caller has read.
Surface gbuffer_surface(vec4 position, ivec2 pixel) {
    vec4 normal_m = imageLoad(g_normal, pixel);
    Surface s;
    s.position = position.xyz;
    s.normal = usable_normal(normal_m.xyz);
    s.albedo = imageLoad(g_albedo, pixel).rgb;
    s.specular = imageLoad(g_specular, pixel).rgb;
    s.shininess = normal_m.w;
    return s;
}

#endif
