// IEC 61966-2-1 transfer function, linear [0, 1] -> sRGB [0, 1].
// Mirrored in lighteditor/reference/encode.py as encode_srgb.
vec3 encode_srgb(vec3 c) {
    vec3 lo = c * 12.92;
    vec3 hi = 1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055;
    return mix(lo, hi, step(vec3(0.0031308), c));
}
