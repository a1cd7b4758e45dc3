#version 330 core
// Anti-aliasing: add one pass's radiance, clamped to [0, 1], into the accumulation
// target (additive blending). The encode pass scales the sum to the mean.

#if defined VERTEX_SHADER
void main() {
    vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER
uniform sampler2D u_radiance;
out vec4 f_color;
void main() {
    vec3 c = clamp(texelFetch(u_radiance, ivec2(gl_FragCoord.xy), 0).rgb, 0.0, 1.0);
    f_color = vec4(c, 1.0);
}
#endif
