#version 330 core
// Ray-cast impostor of a tapered capsule (the convex hull of two spheres;
// a sphere when both ends coincide): one screen-space quad per instance that
// bounds the shape's projection. The fragment shader finds the exact surface.
layout(location = 0) in vec4 i_a;      // end A: centre (world), radius
layout(location = 1) in vec4 i_b;      // end B: centre (world), radius
layout(location = 2) in vec4 i_color;  // rgb, a = unused

uniform mat4 u_view;
uniform mat4 u_proj;
uniform vec2 u_viewport_size;   // pixels

flat out vec4 v_a;        // view-space centre A, radius
flat out vec4 v_b;        // view-space centre B, radius
flat out vec3 v_color;

// Bounding box (NDC) of a sphere's projection: the tangent lines from the eye
// in the xz and yz planes (t = x / -z). False when the sphere reaches the
// near plane, where the quad falls back to the whole viewport.
bool sphere_box(vec3 c, float r, out vec4 box) {
    float p00 = u_proj[0][0], p11 = u_proj[1][1];
    if (u_proj[2][3] == 0.0) {  // orthographic
        box = vec4(vec2(c.x - r, c.y - r) * vec2(p00, p11), vec2(c.x + r, c.y + r) * vec2(p00, p11));
        return true;
    }
    float near = u_proj[3][2] / (u_proj[2][2] - 1.0);
    if (-c.z - r < near * 1.01) return false;
    float a = c.z * c.z - r * r;
    float sx = r * sqrt(max(c.x * c.x + c.z * c.z - r * r, 0.0));
    float sy = r * sqrt(max(c.y * c.y + c.z * c.z - r * r, 0.0));
    float x0 = (-c.x * c.z - sx) / a, x1 = (-c.x * c.z + sx) / a;
    float y0 = (-c.y * c.z - sy) / a, y1 = (-c.y * c.z + sy) / a;
    box = vec4(min(x0, x1) * p00, min(y0, y1) * p11, max(x0, x1) * p00, max(y0, y1) * p11);
    return true;
}

void main() {
    v_a = vec4((u_view * vec4(i_a.xyz, 1.0)).xyz, i_a.w);
    v_b = vec4((u_view * vec4(i_b.xyz, 1.0)).xyz, i_b.w);
    v_color = i_color.rgb;
    vec2 corner = vec2(gl_VertexID & 1, gl_VertexID >> 1);   // triangle strip 0..3
    vec4 ba, bb;
    bool ok = sphere_box(v_a.xyz, v_a.w, ba) && sphere_box(v_b.xyz, v_b.w, bb);
    if (!ok) {
        gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
        return;
    }
    // Each end's projection lies in a circle around its box centre: the
    // ellipse's semi-major axis is at most the larger box half-size divided
    // by the cosine of the sphere's angle off the view axis. The quad is the
    // rectangle along the projected axis that holds both circles, widened by
    // a pixel and a half for the anti-aliased rim.
    vec2 half_px = 0.5 * u_viewport_size;
    vec2 ca = 0.5 * (ba.xy + ba.zw) * half_px, cb = 0.5 * (bb.xy + bb.zw) * half_px;
    vec2 ha = 0.5 * (ba.zw - ba.xy) * half_px, hb = 0.5 * (bb.zw - bb.xy) * half_px;
    float cos_a = u_proj[2][3] == 0.0 ? 1.0 : max(-v_a.z / length(v_a.xyz), 0.2);
    float cos_b = u_proj[2][3] == 0.0 ? 1.0 : max(-v_b.z / length(v_b.xyz), 0.2);
    float Ra = max(ha.x, ha.y) / cos_a * 1.01, Rb = max(hb.x, hb.y) / cos_b * 1.01;
    vec2 d = cb - ca;
    vec2 u = dot(d, d) > 1e-6 ? normalize(d) : vec2(1.0, 0.0);
    vec2 v = vec2(-u.y, u.x);
    float ua = dot(ca, u), ub = dot(cb, u), vc = dot(ca, v);
    vec2 lo = vec2(min(ua - Ra, ub - Rb), vc - max(Ra, Rb)) - 1.5;
    vec2 hi = vec2(max(ua + Ra, ub + Rb), vc + max(Ra, Rb)) + 1.5;
    vec2 q = mix(lo, hi, corner);
    vec2 p = (u * q.x + v * q.y) / half_px;
    gl_Position = vec4(p, 0.0, 1.0);
}
