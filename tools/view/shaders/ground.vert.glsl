// ground.vert.glsl: the floor quad (world positions). Shared by puppet-view and the web page.
layout(location=0) in vec3 a_pos;
uniform mat4 u_vp;
out vec3 v_world;
void main() { v_world = a_pos; gl_Position = u_vp * vec4(a_pos, 1.0); }
