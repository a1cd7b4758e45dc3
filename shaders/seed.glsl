#version 330 core
// The seed course's design, kept as the benchmark baseline (lighteditor bench --strategy
// seed): one Light struct array, one loop over every light with a branch on its type,
// world-space lighting, every field set by name from the host each frame.

#if defined VERTEX_SHADER
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_model;
uniform mat4 u_view_proj;     // projection * view (world space)
uniform mat3 u_normal_matrix;
out vec3 v_world_position;
out vec3 v_normal;
void main() {
    vec4 p = u_model * vec4(in_position, 1.0);
    v_world_position = p.xyz;
    v_normal = u_normal_matrix * in_normal;
    gl_Position = u_view_proj * p;
}

#elif defined FRAGMENT_SHADER
struct Light {
    int type;              // 0 ambient, 1 directional, 2 point, 3 spot
    vec3 color;
    vec3 position;
    vec3 direction;
    float constant;
    float linear;
    float quadratic;
    float cos_inner;
    float cos_outer;
};
uniform Light u_lights[MAX_LIGHTS];
uniform int u_num_lights;
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform float u_shininess;
uniform vec3 u_eye;
in vec3 v_world_position;
in vec3 v_normal;
out vec4 f_color;
#if ENCODE_OUT
// as the deck draws: straight into an 8-bit framebuffer, the output encoding in this pass
// (1 linear, 2 sRGB: encode.glsl's arithmetic), times 2^exposure_ev
#include "include/encode_srgb.glsl"
uniform float u_out_scale;
#endif

void main() {
    vec3 N = normalize(v_normal);
    vec3 V = normalize(u_eye - v_world_position);
    vec3 result = vec3(0.0);
    for (int i = 0; i < u_num_lights; i++) {
        if (u_lights[i].type == 0) {
            result += u_lights[i].color * u_kd;
            continue;
        }
        vec3 L;
        float attenuation = 1.0;
        float spot_cone_intensity = 1.0;
        if (u_lights[i].type == 1) {
            L = normalize(-u_lights[i].direction);
        } else {
            vec3 to_light = u_lights[i].position - v_world_position;
            float d = length(to_light);
            if (d < 1e-5) {
                L = N;
                attenuation = 1.0 / u_lights[i].constant;
            } else {
                L = to_light / d;
                attenuation = 1.0 / (u_lights[i].constant + u_lights[i].linear * d
                                     + u_lights[i].quadratic * d * d);
            }
            if (u_lights[i].type == 3) {
                float cos_theta = dot(-L, normalize(u_lights[i].direction));
                float width = u_lights[i].cos_inner - u_lights[i].cos_outer;
                if (width < 1e-6) {
                    spot_cone_intensity = cos_theta >= u_lights[i].cos_outer ? 1.0 : 0.0;
                } else {
                    spot_cone_intensity = clamp((cos_theta - u_lights[i].cos_outer) / width, 0.0, 1.0);
                }
            }
        }
        float NdotL = dot(N, L);
        if (NdotL > 0.0) {
            vec3 R = reflect(-L, N);
            float RdotV = max(dot(R, V), 0.0);
            float spec = RdotV > 0.0 ? pow(RdotV, u_shininess) : 0.0;
            result += u_lights[i].color * (u_kd * NdotL + u_ks * spec) * attenuation * spot_cone_intensity;
        }
    }
#if ENCODE_OUT
    vec3 c = clamp(result * u_out_scale, 0.0, 1.0);
#if ENCODE_OUT == 2
    c = encode_srgb(c);
#endif
    f_color = vec4(c, 1.0);
#else
    f_color = vec4(result, 1.0);
#endif
}
#endif
