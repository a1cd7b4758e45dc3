#version 330 core
// Forward Phong: one pass, all lights, output linear radiance (unclamped) to a
// float target. Positions are relative to the shading origin (lighteditor/camera.py).

#if defined VERTEX_SHADER
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_model_rel;   // model, then translation by -origin
uniform mat4 u_view_proj;   // origin-relative world to clip
uniform mat3 u_normal_matrix;
out vec3 v_pos;
out vec3 v_normal;
void main() {
    vec4 p = u_model_rel * vec4(in_position, 1.0);
    v_pos = p.xyz;
    v_normal = u_normal_matrix * in_normal;
    gl_Position = u_view_proj * p;
}

#elif defined FRAGMENT_SHADER
#include "include/lights_pars.glsl"
#include "include/culling_pars.glsl"
#include "include/light_terms.glsl"
in vec3 v_pos;
in vec3 v_normal;
out vec4 f_color;
void main() {
    float n = length(v_normal);
    vec3 N = n > 0.0 ? v_normal / n : vec3(0.0, 1.0, 0.0);
#if HEATMAP
    f_color = vec4(light_count_heat(v_pos), 1.0);
#else
    f_color = vec4(shade(v_pos, N), 1.0);
#endif
}
#endif
