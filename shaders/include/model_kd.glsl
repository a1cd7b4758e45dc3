// The model's own colours (VERTEX_KD, lighteditor/io/models.py): kd per fragment from its
// mesh's base colour factor, times its base colour texture where it has one, sampled
// bilinearly (texel centres at half-integers, wrapping: glTF's default REPEAT) from the
// sRGB bytes, each texel decoded to linear before it is weighted. Mirrored function by
// function in lighteditor/reference/model_kd.py.

#include "include/model_specular.glsl"

uniform sampler2D u_texels;   // RGBA8, every texture one after another, TEXEL_WIDTH texels a row

vec3 srgb_decode(vec3 c) {
    return mix(pow((c + 0.055) / 1.055, vec3(2.4)), c / 12.92, vec3(lessThanEqual(c, vec3(0.04045))));
}

// Texel (x, y) (y from the top row) of the texture whose first texel is tex.x and width tex.y.
vec3 texel(ivec4 tex, int x, int y) {
    int i = tex.x + y * tex.y + x;
    return srgb_decode(texelFetch(u_texels, ivec2(i & (TEXEL_WIDTH - 1), i >> TEXEL_SHIFT), 0).rgb);
}

int wrap(float i, int n) {
    return int(i - float(n) * floor(i / float(n)));
}

vec3 base_color_texture(vec2 uv, ivec4 tex) {
    float x = uv.x * float(tex.y) - 0.5;
    float y = (1.0 - uv.y) * float(tex.z) - 0.5;     // v up, images top row first
    float fx = floor(x);
    float fy = floor(y);
    float tx = x - fx;
    float ty = y - fy;
    int x0 = wrap(fx, tex.y);
    int x1 = wrap(fx + 1.0, tex.y);
    int y0 = wrap(fy, tex.z);
    int y1 = wrap(fy + 1.0, tex.z);
    return mix(mix(texel(tex, x0, y0), texel(tex, x1, y0), tx), mix(texel(tex, x0, y1), texel(tex, x1, y1), tx), ty);
}

// kd: the vertex colour (the mesh's factor; the preset's u_kd where its mesh has no
// material, tex.w = 0) times the texture where there is one (tex.y > 0).
vec3 model_kd(vec3 color, vec2 uv, ivec4 tex) {
    vec3 kd = tex.w != 0 ? color : u_kd;
    if (tex.y > 0) {
        kd *= base_color_texture(uv, tex);
    }
    return kd;
}
