// skin.frag.glsl: the character's surface: sun + hemisphere light over the base colour
// (vertex colour, times the texture when there is one); u_flat.a > 0 draws one flat
// colour instead (the grab outline). Shared by puppet-view and the web page.
in vec3 v_nrm; in vec4 v_col; in vec3 v_world; in vec2 v_uv;
uniform vec4 u_flat;
uniform sampler2D u_tex;
uniform int u_has_tex;
out vec4 o_col;
void main() {
  if (u_flat.a > 0.0) { o_col = vec4(u_flat.rgb, 1.0); return; }
  vec3 n = normalize(v_nrm);
  vec3 sun = normalize(vec3(0.4, 0.85, 0.35));
  float d = max(dot(n, sun), 0.0);
  float hemi = 0.5 + 0.5 * n.y;
  vec3 base = v_col.rgb;
  if (u_has_tex != 0) base *= texture(u_tex, v_uv).rgb;
  vec3 c = base * (0.30 + 0.25 * hemi + 0.65 * d);
  o_col = vec4(pow(c, vec3(1.0 / 1.1)), 1.0);
}
