// ground.frag.glsl: the floor with its grid, the blob shadows (u_shadows: xyz = the
// joint, w = radius; softer and wider the higher the joint, paper Fig. 6) and fog.
// u_shadow_only != 0 (the AR page over the camera image) draws the shadows alone: black
// with the shadow's darkness as alpha, for blending over the real floor. Shared by
// puppet-view (which never sets u_shadow_only: 0) and the web page.
in vec3 v_world;
uniform vec4 u_shadows[8];
uniform int u_shadow_count;
uniform vec3 u_eye;
uniform vec3 u_sky;
uniform float u_size;
uniform int u_shadow_only;
out vec4 o_col;
float grid(vec2 p, float step, float width) {
  vec2 g = abs(fract(p / step - 0.5) - 0.5) / (fwidth(p / step) + 1e-6);
  return 1.0 - clamp(min(g.x, g.y) - width, 0.0, 1.0);
}
void main() {
  vec2 p = v_world.xz;
  vec3 c = vec3(0.56, 0.58, 0.55);
  c = mix(c, vec3(0.42, 0.44, 0.42), grid(p, 0.1, 0.0) * 0.35);
  c = mix(c, vec3(0.25, 0.27, 0.26), grid(p, 1.0, 0.5) * 0.8);
  float shade = 1.0;
  for (int i = 0; i < u_shadow_count; ++i) {
    vec3 s = u_shadows[i].xyz; float hy = max(s.y, 0.0) / u_size;
    float r = u_shadows[i].w * (1.0 + 0.6 * hy);
    float d = length(p - s.xz) / r;
    float k = exp(-2.5 * d * d) * clamp(1.0 - 0.35 * hy, 0.15, 1.0);
    shade *= 1.0 - 0.55 * k;
  }
  if (u_shadow_only != 0) { o_col = vec4(0.0, 0.0, 0.0, 1.0 - shade); return; }
  c *= shade;
  float dist = length(v_world - u_eye);
  float fog = clamp((dist - 15.0) / 60.0, 0.0, 1.0);
  o_col = vec4(mix(c, u_sky, fog), 1.0);
}
