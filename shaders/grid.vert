#version 330 core
// The floor: one quad on the plane y = u_floor_y around u_center.
uniform mat4 u_view_proj;
uniform vec3 u_center;      // world, on the floor
uniform float u_extent;     // half size of the quad
out vec3 v_world;
void main() {
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1) * 2.0 - 1.0;
    v_world = u_center + vec3(corner.x, 0.0, corner.y) * u_extent;
    gl_Position = u_view_proj * vec4(v_world, 1.0);
}
