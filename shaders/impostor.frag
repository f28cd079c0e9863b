#version 330 core
// Exact ray cast of a tapered capsule (two spheres and the cone tangent to
// both), Blinn-Phong shading with a hemisphere ambient, depth written from
// the hit point, and an analytic edge coverage for anti-aliasing: pass 0
// draws the opaque interior (coverage 1), pass 1 the one-pixel rim with the
// coverage as alpha, pass 2 hard edges (no anti-aliasing).
flat in vec4 v_a;
flat in vec4 v_b;
flat in vec3 v_color;

uniform mat4 u_proj;
uniform mat4 u_inv_proj;
uniform vec4 u_viewport;       // x, y, width, height (pixels)
uniform vec3 u_light_dir;      // view space, toward the light, unit
uniform vec4 u_ghost;          // rgb ghost colour, a = 1 for ghost shading
uniform int u_pass;            // 0 interior, 1 rim, 2 hard edges
uniform float u_alpha;         // opacity (ghosts < 1)

out vec4 o_color;

float sphere_hit(vec3 ro, vec3 rd, vec3 c, float r) {
    vec3 oc = ro - c;
    float b = dot(oc, rd);
    float h = b * b - (dot(oc, oc) - r * r);
    return h < 0.0 ? 1e30 : -b - sqrt(h);
}

void main() {
    vec2 ndc = (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw * 2.0 - 1.0;
    vec4 pn = u_inv_proj * vec4(ndc, -1.0, 1.0);
    vec4 pf = u_inv_proj * vec4(ndc, 1.0, 1.0);
    vec3 ro = pn.xyz / pn.w;
    vec3 rd = normalize(pf.xyz / pf.w - ro);

    vec3 A = v_a.xyz, B = v_b.xyz;
    float ra = v_a.w, rb = v_b.w;
    vec3 axis = B - A;
    float L = length(axis);

    // Closest points of the ray and the axis segment: an estimate of the
    // ray's distance to the surface, in pixels, decides early which
    // fragments can be skipped (outside, or inside the rim pass's ring).
    float s_seg = 0.0;
    if (L > 1e-6) {
        vec3 uu = axis / L;
        vec3 w = ro - A;
        float b = dot(rd, uu), d = dot(rd, w), e = dot(uu, w);
        float den = 1.0 - b * b;
        s_seg = den > 1e-9 ? (e - b * d) / den : 0.0;
        s_seg = clamp(s_seg, 0.0, L);
    }
    vec3 Q = A + (L > 1e-6 ? axis / L : vec3(0.0)) * s_seg;
    float tr = max(dot(Q - ro, rd), 0.0);
    vec3 P = ro + rd * tr;
    float sd = length(P - Q) - mix(ra, rb, L > 1e-6 ? s_seg / L : 0.0);
    float px_world = 2.0 / (u_proj[1][1] * u_viewport.w) * (u_proj[2][3] == 0.0 ? 1.0 : max(-P.z, 1e-6));
    float est = sd / px_world;            // about the signed distance in pixels
    if (est > 1.5) discard;               // clearly outside
    if (u_pass == 1 && est < -1.5) discard;  // clearly inside: the interior pass drew it

    float t = 1e30;
    vec3 n = vec3(0.0);
    float ta = sphere_hit(ro, rd, A, ra);
    if (ta < t) { t = ta; n = normalize(ro + rd * ta - A); }
    if (L > 1e-6) {
        float tb = sphere_hit(ro, rd, B, rb);
        if (tb < t) { t = tb; n = normalize(ro + rd * tb - B); }
        if (L > abs(ra - rb)) {
            // Cone tangent to both spheres: radius k0 - k1*h at height h
            // along the axis, between the tangent circles h_a..h_b.
            vec3 u = axis / L;
            float sa = (ra - rb) / L, ca = sqrt(1.0 - sa * sa);
            float k1 = sa / ca, k0 = ra / ca;
            float h_a = ra * sa, h_b = L + rb * sa;
            vec3 w = ro - A;
            float h0 = dot(w, u), hd = dot(rd, u);
            vec3 q0 = w - h0 * u, qd = rd - hd * u;
            float m0 = k0 - k1 * h0, m1 = k1 * hd;
            float qa = dot(qd, qd) - m1 * m1;
            float qb = dot(q0, qd) + m0 * m1;
            float qc = dot(q0, q0) - m0 * m0;
            float disc = qb * qb - qa * qc;
            if (disc >= 0.0 && abs(qa) > 1e-12) {
                float s = sqrt(disc);
                for (int i = 0; i < 2; ++i) {
                    float tc = (-qb + (i == 0 ? -s : s)) / qa;
                    float h = h0 + tc * hd;
                    if (tc < t && h >= h_a && h <= h_b && m0 - m1 * tc >= 0.0) {
                        t = tc;
                        vec3 radial = normalize(q0 + tc * qd);
                        n = normalize(radial * ca + u * sa);
                    }
                }
            }
        }
    }
    // Edge coverage: a miss near the silhouette is drawn as the closest
    // point (a partial rim pixel), a hit counts as at least half covered.
    if (t > 1e29) {
        sd = max(sd, 0.0);
        n = normalize(P - Q);
        t = tr;
    } else {
        sd = min(sd, 0.0);
    }
    vec3 hit = ro + rd * t;
    float coverage = clamp(0.5 - sd / px_world, 0.0, 1.0);
    if (u_pass == 0 && coverage < 1.0) discard;
    if (u_pass == 1 && (coverage >= 1.0 || coverage <= 0.0)) discard;
    if (u_pass == 2 && coverage < 0.5) discard;

    vec4 clip = u_proj * vec4(hit, 1.0);
    gl_FragDepth = clamp(clip.z / clip.w * 0.5 + 0.5, 0.0, 1.0);

    vec3 V = -rd;
    if (dot(n, V) < 0.0) n = normalize(n - V * dot(n, V) * 1.001);
    float diff = max(dot(n, u_light_dir), 0.0);
    float hemi = 0.5 + 0.5 * n.y;
    vec3 H = normalize(u_light_dir + V);
    float spec = pow(max(dot(n, H), 0.0), 48.0);
    float rim = pow(1.0 - max(dot(n, V), 0.0), 3.0);
    vec3 base = u_ghost.a > 0.5 ? u_ghost.rgb : v_color;
    vec3 c = base * (0.30 + 0.18 * hemi + 0.62 * diff) + vec3(0.22) * spec - base * 0.18 * rim;
    o_color = vec4(clamp(c, 0.0, 1.0), (u_pass == 1 ? coverage : 1.0) * u_alpha);
}
