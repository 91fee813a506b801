// preview.vert: the one vertex shader of the mesh and the background quad.
// Defines honoured: HAS_TEXCOORD (a_texcoord0 is read), HAS_TEXCOORD1 (a_texcoord1 is read),
// HAS_TANGENT (a_tangent is read), VERTEX_COLOR (a_color, COLOR_0, is read), BENCH_PER_VERTEX_NORMALS (benchmark only: the normal is
// normalised here instead of per fragment).
// World positions are camera-relative (the eye is subtracted on the CPU in double).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
#ifdef HAS_TEXCOORD
layout(location = 2) in vec2 a_texcoord0;
out vec2 v_texcoord0;
#endif
#ifdef HAS_TANGENT
layout(location = 3) in vec4 a_tangent;
out vec4 v_tangent;
#endif
#ifdef HAS_TEXCOORD1
layout(location = 4) in vec2 a_texcoord1;
out vec2 v_texcoord1;
#endif
#ifdef VERTEX_COLOR
layout(location = 5) in vec4 a_color;
out vec4 v_color;
#endif

uniform mat4 u_model;          // object to camera-relative world (identity for the quad)
uniform mat3 u_normal_matrix;  // inverse transpose of mat3(u_model)
uniform mat4 u_view_proj;      // P * rotation part of V (identity for the quad)
uniform mat4 u_mtex;           // texture-coordinate matrix: identity, or R^-1 P^-1 for the quad

out vec3 v_texdir;    // M_tex * (world normal, 1): the cube-map texture coordinate
out vec3 v_position;  // camera-relative world position

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  gl_Position = u_view_proj * world;
  v_position = world.xyz;
  // The quad carries its clip position as its normal, so one M_tex rule serves both:
  // the sphere's texture coordinate is its world normal, the quad's is R^-1 P^-1 p_clip.
  vec4 t = u_mtex * vec4(u_normal_matrix * a_normal, 1.0);
  // A homogeneous direction: its sign follows w, and w is never divided by (w = 0 at infinity).
  v_texdir = t.w < 0.0 ? -t.xyz : t.xyz;
#ifdef BENCH_PER_VERTEX_NORMALS
  // Benchmark only: normalised here, not per fragment (the quad never takes this variant).
  v_texdir = normalize(v_texdir);
#endif
#ifdef HAS_TEXCOORD
  v_texcoord0 = a_texcoord0;
#endif
#ifdef HAS_TANGENT
  v_tangent = vec4(mat3(u_model) * a_tangent.xyz, a_tangent.w);
#endif
#ifdef HAS_TEXCOORD1
  v_texcoord1 = a_texcoord1;
#endif
#ifdef VERTEX_COLOR
  v_color = a_color;
#endif
}
