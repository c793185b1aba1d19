// skin.vert.glsl: GPU skinning (linear blend of four joints), shared by puppet-view (GLSL
// 3.30, where the skinning matrices are a texture buffer) and the web page (GLSL ES 3.00,
// WebGL2, where they are a 4*joints x 1 RGBA32F texture). No #version line: the native
// build prepends "#version 330 core", the web build "#version 300 es" and precisions
// (tools/view/shaders/embed.cmake). u_extrude pushes the surface along its normal (the
// grab outline, drawn with front faces culled).
layout(location=0) in vec3 a_pos;
layout(location=1) in vec3 a_nrm;
layout(location=2) in vec4 a_col;
layout(location=3) in uvec4 a_joints;
layout(location=4) in vec4 a_weights;
layout(location=5) in vec2 a_uv;
#ifdef GL_ES
uniform highp sampler2D u_skin;
#else
uniform samplerBuffer u_skin;
#endif
uniform mat4 u_vp;
uniform float u_extrude;
out vec3 v_nrm; out vec4 v_col; out vec3 v_world; out vec2 v_uv;
mat4 joint(uint j) {
  int b = int(j) * 4;
#ifdef GL_ES
  return mat4(texelFetch(u_skin, ivec2(b, 0), 0), texelFetch(u_skin, ivec2(b + 1, 0), 0),
              texelFetch(u_skin, ivec2(b + 2, 0), 0), texelFetch(u_skin, ivec2(b + 3, 0), 0));
#else
  return mat4(texelFetch(u_skin, b), texelFetch(u_skin, b + 1), texelFetch(u_skin, b + 2), texelFetch(u_skin, b + 3));
#endif
}
void main() {
  mat4 s = a_weights.x * joint(a_joints.x) + a_weights.y * joint(a_joints.y)
         + a_weights.z * joint(a_joints.z) + a_weights.w * joint(a_joints.w);
  vec3 n = normalize(mat3(s) * a_nrm);
  vec4 w = s * vec4(a_pos, 1.0);
  w.xyz += n * u_extrude;
  v_nrm = n; v_col = a_col; v_world = w.xyz; v_uv = a_uv;
  gl_Position = u_vp * w;
}
