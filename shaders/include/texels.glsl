// The model's texture atlas (lighteditor/io/surface_table.py Atlas): every texture one after
// another, TEXEL_WIDTH texels a row, RGBA8. A texture is (first texel, width, height) and a
// sampler: bits 0-1 wrap s, 2-3 wrap t (0 REPEAT, 1 CLAMP_TO_EDGE, 2 MIRRORED_REPEAT), bit 4
// nearest. Bilinear: texel centres at half-integers, each texel decoded (sRGB colour) before
// it is weighted. Mirrored in lighteditor/reference/texels.py.
#ifndef TEXELS_GLSL
#define TEXELS_GLSL

uniform sampler2D u_texels;

vec3 srgb_decode(vec3 c) {
    return mix(pow((c + 0.055) / 1.055, vec3(2.4)), c / 12.92, vec3(lessThanEqual(c, vec3(0.04045))));
}

// Texel (x, y) (y from the top row) of the texture whose first texel is tex.x and width tex.y,
// raw (0..1), or with srgb its rgb decoded to linear.
vec4 atlas_texel(ivec4 tex, int x, int y, bool srgb) {
    int i = tex.x + y * tex.y + x;
    vec4 t = texelFetch(u_texels, ivec2(i & (TEXEL_WIDTH - 1), i >> TEXEL_SHIFT), 0);
    return srgb ? vec4(srgb_decode(t.rgb), t.a) : t;
}

int wrap(float i, int n) {
    return int(i - float(n) * floor(i / float(n)));
}

// Texel index i of n under wrap mode `mode`.
int wrap_mode(float i, int n, int mode) {
    if (mode == 1) {
        return int(clamp(i, 0.0, float(n - 1)));
    }
    if (mode == 2) {
        int m = wrap(i, 2 * n);
        return m < n ? m : 2 * n - 1 - m;
    }
    return wrap(i, n);
}

// The texture (first, width, height) with `sampler` at uv (v up: images are top row first).
vec4 sample_texture(ivec4 tex, int sampler, vec2 uv, bool srgb) {
    float x = uv.x * float(tex.y);
    float y = (1.0 - uv.y) * float(tex.z);
    int ws = sampler & 3;
    int wt = (sampler >> 2) & 3;
    if ((sampler & 16) != 0) {
        return atlas_texel(tex, wrap_mode(floor(x), tex.y, ws), wrap_mode(floor(y), tex.z, wt), srgb);
    }
    x -= 0.5;
    y -= 0.5;
    float fx = floor(x);
    float fy = floor(y);
    float tx = x - fx;
    float ty = y - fy;
    int x0 = wrap_mode(fx, tex.y, ws);
    int x1 = wrap_mode(fx + 1.0, tex.y, ws);
    int y0 = wrap_mode(fy, tex.z, wt);
    int y1 = wrap_mode(fy + 1.0, tex.z, wt);
    return mix(mix(atlas_texel(tex, x0, y0, srgb), atlas_texel(tex, x1, y0, srgb), tx),
               mix(atlas_texel(tex, x0, y1, srgb), atlas_texel(tex, x1, y1, srgb), tx), ty);
}
#endif
