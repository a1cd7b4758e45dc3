// The model's own colours (VERTEX_KD, lighteditor/io/models.py): kd per fragment from its
// mesh's base colour factor (times COLOR_0), times its base colour texture where it has one,
// sampled as its sampler says (include/texels.glsl; glTF's default: REPEAT, bilinear) from the
// sRGB bytes. Mirrored function by function in lighteditor/reference/model_kd.py.

#include "include/model_specular.glsl"
#include "include/texels.glsl"

vec3 base_color_texture(vec2 uv, ivec4 tex) {
    return sample_texture(tex, tex.w >> 2, uv, true).rgb;
}

// kd: the vertex colour (the mesh's factor; the preset's u_kd where its mesh has no
// material, tex.w bit 0 clear, times the colour where bit 1 says COLOR_0 tints it) times the
// texture where there is one (tex.y > 0).
vec3 model_kd(vec3 color, vec2 uv, ivec4 tex) {
    vec3 kd = (tex.w & 1) != 0 ? color : ((tex.w & 2) != 0 ? u_kd * color : u_kd);
    if (tex.y > 0) {
        kd *= base_color_texture(uv, tex);
    }
    return kd;
}
