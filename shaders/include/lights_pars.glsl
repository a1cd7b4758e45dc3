// Declarations: light records (std140, one vec4 per field, see lighteditor/gpu/packing.py)
// and the uniform blocks. DIR_CAP, POINT_CAP, SPOT_CAP, AREA_CAP, CULLED, WINDOWED, HEATMAP, SHADOWS,
// MODEL_BVH, IMPOSTOR, VERTEX_KD, TEXEL_WIDTH and TEX_WIDTH are #defined by the loader; a type with capacity 0 compiles out.

struct DirLight {
    vec4 color;      // rgb: linear colour * intensity, w: occluder mask (shadows.py)
    vec4 L;          // xyz: unit vector towards the light (= -direction), w: 1 if it casts shadows
};
struct PointLight {
    vec4 position;   // xyz: world position relative to the shading origin, w: 1 if it casts shadows
    vec4 color;      // rgb: linear colour * intensity, w: occluder mask (shadows.py)
    vec4 att;        // x: Kc, y: Kl, z: Kq, w: range (the light's own, 1e30 for none; WINDOWED: the smaller
                     // of it and the strategy's range)
};
struct SpotLight {
    vec4 position;
    vec4 color;
    vec4 att;
    vec4 direction;  // xyz: unit spot direction D
    vec4 cone;       // x: cos(outer/2), y: cos(inner/2), z: 1/(y-x) (soft; 0: a hard edge), w: 1 for a smooth (Blender) edge
};
struct AreaLight {
    vec4 position;   // xyz: centre relative to the shading origin, w: shape (0 rect, 1 disk, 2 sphere, 3 tube)
    vec4 color;      // rgb: radiance Le (include/area.glsl)
    vec4 a;          // rect: half-width vector, disk: T r, tube: half axis (w: radius), sphere: w radius
                     // (color.w 1: a spot with a radius, its unit axis in a.xyz and its cone in b)
    vec4 b;          // rect: half-height vector, disk: B r
};

uniform vec3 u_ambient;   // sum of ambient lights (linear rgb)
uniform vec3 u_eye;       // camera position relative to the shading origin
uniform vec3 u_kd;        // the preset's diffuse
vec3 g_kd;                // this fragment's kd: u_kd, the model's own colour (VERTEX_KD) or the G-buffer's
uniform vec3 u_ks;        // the preset's specular
uniform float u_shininess;
vec3 g_ks;                // this fragment's ks and exponent: the preset's, the model's own
float g_shininess;        // (VERTEX_KD: model_specular) or the G-buffer's
#if SURFACE_TEX
float g_occlusion;        // the ambient term's occlusion (include/surface.glsl)
#define AMBIENT_KD (g_kd * g_occlusion)
#else
#define AMBIENT_KD g_kd
#endif

#if LIGHT_TEXTURES
// Beyond what a uniform block holds: the same records, one vec4 field a texel, in RGBA32F
// textures 1024 texels wide (the limit is memory, not GL_MAX_UNIFORM_BLOCK_SIZE).
uniform sampler2D u_dir_tex;
uniform sampler2D u_point_tex;
uniform sampler2D u_spot_tex;
uniform sampler2D u_area_tex;
vec4 light_texel(sampler2D t, int i) {
    return texelFetch(t, ivec2(i & 1023, i >> 10), 0);
}
DirLight get_dir(int i) {
    return DirLight(light_texel(u_dir_tex, 2 * i), light_texel(u_dir_tex, 2 * i + 1));
}
PointLight get_point(int i) {
    int b = 3 * i;
    return PointLight(light_texel(u_point_tex, b), light_texel(u_point_tex, b + 1), light_texel(u_point_tex, b + 2));
}
SpotLight get_spot(int i) {
    int b = 5 * i;
    return SpotLight(light_texel(u_spot_tex, b), light_texel(u_spot_tex, b + 1), light_texel(u_spot_tex, b + 2),
                     light_texel(u_spot_tex, b + 3), light_texel(u_spot_tex, b + 4));
}
AreaLight get_area(int i) {
    int b = 4 * i;
    return AreaLight(light_texel(u_area_tex, b), light_texel(u_area_tex, b + 1), light_texel(u_area_tex, b + 2),
                     light_texel(u_area_tex, b + 3));
}
#if DIR_CAP > 0
uniform int u_num_dir;
#endif
#if POINT_CAP > 0
uniform int u_num_point;
#endif
#if SPOT_CAP > 0
uniform int u_num_spot;
#endif
#if AREA_CAP > 0
uniform int u_num_area;
uniform ivec4 u_area_counts;   // rect, disk, sphere, tube lights (their records in that order)
#endif
#else
#if DIR_CAP > 0
layout(std140) uniform DirBlock { DirLight u_dir[DIR_CAP]; };
uniform int u_num_dir;
DirLight get_dir(int i) { return u_dir[i]; }
#endif
#if POINT_CAP > 0
layout(std140) uniform PointBlock { PointLight u_point[POINT_CAP]; };
uniform int u_num_point;
PointLight get_point(int i) { return u_point[i]; }
#endif
#if SPOT_CAP > 0
layout(std140) uniform SpotBlock { SpotLight u_spot[SPOT_CAP]; };
uniform int u_num_spot;
SpotLight get_spot(int i) { return u_spot[i]; }
#endif
#if AREA_CAP > 0
layout(std140) uniform AreaBlock { AreaLight u_area[AREA_CAP]; };
uniform int u_num_area;
uniform ivec4 u_area_counts;   // rect, disk, sphere, tube lights (their records in that order)
AreaLight get_area(int i) { return u_area[i]; }
#endif
#endif
