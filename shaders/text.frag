#version 330 core
// Glyph coverage from the font atlas, with an optional halo (the coverage
// dilated by a texel ring) so labels stay readable over the scene.
in vec2 v_uv;
uniform sampler2D u_atlas;
uniform vec4 u_color;
uniform vec4 u_halo;          // rgb, a = halo opacity (0: none)
uniform vec2 u_texel;         // 1 / atlas size
out vec4 o_color;
void main() {
    float a = texture(u_atlas, v_uv).r;
    float h = a;
    if (u_halo.a > 0.0) {
        for (int i = 0; i < 8; ++i) {
            float ang = float(i) * 0.7853982;
            h = max(h, texture(u_atlas, v_uv + vec2(cos(ang), sin(ang)) * u_texel * 1.6).r);
        }
    }
    float halo = h * u_halo.a;
    float alpha = a * u_color.a + (1.0 - a * u_color.a) * halo;
    vec3 c = mix(u_halo.rgb, u_color.rgb, alpha > 0.0 ? a * u_color.a / alpha : 0.0);
    if (alpha <= 0.0) discard;
    o_color = vec4(c, alpha);
}
