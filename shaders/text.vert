#version 330 core
// Glyph quads in pixels (origin top-left of the viewport).
layout(location = 0) in vec4 i_pos_uv;   // x, y pixels; u, v atlas
uniform vec2 u_viewport_size;
out vec2 v_uv;
void main() {
    v_uv = i_pos_uv.zw;
    vec2 p = i_pos_uv.xy / u_viewport_size * 2.0 - 1.0;
    gl_Position = vec4(p.x, -p.y, 0.0, 1.0);
}
