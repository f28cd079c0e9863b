#version 330 core
// Anti-aliased grid lines (minor spacing, major every 5), the x and z axes
// through the origin in their axis colours, fading out towards the rim.
in vec3 v_world;
uniform vec3 u_center;
uniform float u_extent;
uniform float u_spacing;
uniform vec3 u_line_color;
out vec4 o_color;

float grid_line(vec2 coord, float width_px) {
    vec2 g = abs(fract(coord - 0.5) - 0.5) / max(fwidth(coord), vec2(1e-6));
    float d = min(g.x, g.y);
    return 1.0 - smoothstep(width_px * 0.5 - 0.5, width_px * 0.5 + 0.5, d);
}

float axis_line(float x, float width_px) {
    float d = abs(x) / max(fwidth(x), 1e-6);
    return 1.0 - smoothstep(width_px * 0.5 - 0.5, width_px * 0.5 + 0.5, d);
}

void main() {
    vec2 xz = v_world.xz;
    float minor = grid_line(xz / u_spacing, 1.0);
    float major = grid_line(xz / (u_spacing * 5.0), 1.6);
    float r = length(xz - u_center.xz) / u_extent;
    float fade = 1.0 - smoothstep(0.55, 1.0, r);
    float a = max(minor * 0.35, major * 0.7) * fade;
    vec3 c = u_line_color;
    float ax = axis_line(v_world.z, 2.0) * fade;   // the x axis (z = 0)
    float az = axis_line(v_world.x, 2.0) * fade;   // the z axis (x = 0)
    if (ax > 0.0) { c = mix(c, vec3(0.80, 0.25, 0.25), ax); a = max(a, ax * 0.8); }
    if (az > 0.0) { c = mix(c, vec3(0.25, 0.40, 0.85), az); a = max(a, az * 0.8); }
    if (a <= 0.002) discard;
    o_color = vec4(c, a);
}
