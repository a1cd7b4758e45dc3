#version 330 core
// Light gizmos: coloured lines and points in camera-relative world space.

#if defined VERTEX_SHADER
in vec3 in_position;   // camera-relative world position
in vec4 in_color;
uniform mat4 u_view_proj;
out vec4 v_color;
void main() {
    v_color = in_color;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
    gl_PointSize = 10.0;
}

#elif defined FRAGMENT_SHADER
in vec4 v_color;
out vec4 f_color;
void main() {
    f_color = v_color;
}
#endif
