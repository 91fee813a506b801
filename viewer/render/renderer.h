// The renderer: draws a gp::Scene with the worksheet's four parts into a framebuffer it
// is given. It never learns how its context was made (OSMesa, EGL or a window).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gl/objects.h"
#include "image/mipmaps.h"
#include "plan/camera.h"
#include "plan/plan.h"
#include "plan/settings.h"
#include "scene.h"

namespace gp {

// Compiles a vertex and a fragment shader and links them into a program: its id, or 0 and
// `err` (the stage and the driver's log) when a stage does not compile or the link fails.
unsigned linkProgram(const std::string& vertex_src, const std::string& fragment_src, std::string* err);

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Checks the current context (GL 3.3 core, glad loaded) and enables reversed-Z where
  // glClipControl exists. False + `err` when the context is unusable.
  bool init(std::string* err);

  // Uploads `scene`'s geometry (positions, normals, indices of every primitive) and its cube
  // environment (kept where the one uploaded has the same Environment::key), then
  // configure(settings). False + `err` on a GL or shader failure. `scene` must outlive its use.
  bool setScene(const Scene& scene, const RenderSettings& settings, std::string* err);

  // The scene of the last setScene under other settings (the window's part, background,
  // tangent frame and shading keys): selects the variants, compiles the ones not compiled
  // yet, and uploads only what they read that is not uploaded yet (a texture, a vertex
  // attribute, a tangent frame's data, the prefiltered cube, the BRDF table). Geometry,
  // textures and the cube environment already uploaded stay. The front end prepares the
  // scene's environment for `settings` first (prepareEnvironment, as for setScene). The
  // picture is the one a fresh setScene with `settings` draws. False + `err` on failure.
  bool configure(const RenderSettings& settings, std::string* err);

  // For a front end that draws one scene under one set of settings (render, thumbnail): the
  // next setScene of `scene` frees each image's texels once they are copied into its texture
  // (or into the four-channel copy that is uploaded), so that the decoded images and their
  // textures are not all in memory at once (docs/performance.md). configure can then not
  // upload an image that setScene did not: it fails, saying so.
  void freeImagesOnUpload(Scene* scene) { free_images_ = scene; }

  // What setScene and configure have uploaded since init, counted per object.
  struct Uploads {
    int meshes = 0;  // primitives' geometry (positions, normals, indices)
    int vertex_attributes = 0;  // texture coordinates, colours and tangent frames, each once
    int textures = 0;  // 2D textures of scene images
    int environments = 0;  // cube environments
    int prefiltered = 0;  // prefiltered cubes (--roughness, pbr)
    int brdf_tables = 0;  // the split-sum table (pbr)
  };
  const Uploads& uploads() const { return uploads_; }

  // Draws one frame into framebuffer `fbo` (0 = default) of width x height pixels.
  void draw(const CameraMatrices& camera, unsigned fbo, int width, int height);

  bool reversedZ() const { return reversed_z_; }
  int compiledVariants() const { return int(programs_.size()); }
  // Cube environments uploaded since init (a batch's shared --env once).
  int environmentUploads() const { return uploads_.environments; }
  // The keys of the compiled variants, and the active uniforms of one (for tests of what a
  // scene leaves out). Needs the context current.
  std::vector<ShaderKey> compiledKeys() const;
  std::vector<std::string> activeUniforms(const ShaderKey& key) const;
  // Milliseconds the last setScene or configure spent compiling and linking shader variants.
  double shaderCompileMs() const { return shader_compile_ms_; }
  const RenderSettings& settings() const { return settings_; }
  // GL names of the uploaded 2D texture of scene image `image` (0 when not uploaded) and of
  // the environment cube map (0 when none), for tests that query texture state.
  unsigned textureId(int image) const;
  unsigned environmentTexture() const { return env_cube_.id(); }
  unsigned roughEnvironmentTexture() const { return env_rough_.id(); }
  unsigned brdfTableTexture() const { return brdf_lut_.id(); }
  // What environmentNeeds decided for the current scene (what setScene uploaded).
  const EnvironmentNeeds& environmentNeeds() const { return plan_.environment; }

 private:
  struct Program {
    gl::Program program;
    int u_alpha_cutoff = -1, u_base_color_uv_transform = -1, u_normal_uv_transform = -1;
    int u_env_rough = -1, u_env_rough_max_lod = -1, u_roughness = -1, u_exposure_scale = -1;
    int u_metallic = -1, u_brdf_lut = -1, u_sh = -1, u_ibl_rotation_t = -1, u_ibl_intensity = -1,
        u_metallic_roughness_map = -1, u_metallic_roughness_uv_transform = -1, u_occlusion_map = -1,
        u_occlusion_strength = -1, u_occlusion_uv_transform = -1, u_emissive = -1, u_emissive_map = -1,
        u_emissive_uv_transform = -1;
    int u_model = -1, u_normal_matrix = -1, u_view_proj = -1, u_mtex = -1, u_reflective = -1,
        u_eye = -1, u_base_color_factor = -1, u_alpha = -1, u_env = -1, u_env_rotation_t = -1,
        u_env_intensity = -1, u_background_linear = -1, u_normal_map = -1, u_normal_scale = -1,
        u_base_color_map = -1;
  };
  struct GpuPrimitive {
    gl::VertexArray vao;
    gl::Buffer positions, normals, indices;  // setScene
    gl::Buffer texcoord0, texcoord1, colors;  // configure, when a variant first reads them
    gl::Buffer gltf_tangents, uv_tangents;  // configure: each frame's TANGENT data, once
    int index_count = 0;
    const Primitive* source = nullptr;  // in scene_
    int material = -1;
    ShaderKey key;
    glm::dvec3 center{0.0};  // of its positions' box, object space: the BLEND pass's sort key
  };
  struct GpuMesh {
    std::vector<GpuPrimitive> primitives;
  };

  Program* program(const ShaderKey& key, std::string* err);
  // A new buffer of `bytes` bytes of float data, as attribute `location` of the bound vertex array.
  gl::Buffer uploadAttribute(unsigned location, int components, const void* data, size_t bytes);
  bool uploadEnvironment(const Environment& env, std::string* err);
  bool uploadRoughEnvironment(const Environment& env, std::string* err);
  bool uploadBrdfTable(std::string* err);
  void drawPbrUniforms(const Program& p, const GpuPrimitive& gp, const Material* mat);
  // A texture to upload: its image, how its levels are made (`normal_map`: renormalised,
  // loader/image/mipmaps.h; other linear data averaged as it is) and, once prepared, the levels.
  struct TextureJob {
    TexturePlan plan;
    UploadLevels levels;
  };
  void prepareTexture(TextureJob* job) const;  // CPU only: any thread; may throw std::bad_alloc
  void freeTexels(int image) const;  // of a scene given to freeImagesOnUpload; else nothing
  void uploadTexture(TextureJob* job);  // GL errors: configure's glGetError
  void drawBackground(const CameraMatrices& camera);
  void drawPrimitive(const CameraMatrices& camera, const MeshInstance& inst, const GpuPrimitive& gp);

  bool reversed_z_ = false;
  bool texture_storage_ = false;  // ARB_texture_storage: every texture's levels allocated at once
  RenderSettings settings_;
  const Scene* scene_ = nullptr;
  Scene* free_images_ = nullptr;  // freeImagesOnUpload's scene
  std::map<ShaderKey, Program> programs_;
  std::vector<GpuMesh> meshes_;
  std::map<int, gl::Texture> textures_;  // by image index
  std::map<int, AlphaSource> texture_alpha_;  // by image index: what each texture's alpha carries
  gl::Texture env_cube_;
  gl::Texture env_rough_;  // the prefiltered levels (--roughness, pbr), unit 3
  float env_rough_max_lod_ = 0.0f;
  gl::Texture brdf_lut_;  // the split-sum table (pbr), unit 7
  ScenePlan plan_;  // of the last configure: what is compiled, uploaded and drawn
  std::array<glm::vec3, 9> sh_{};  // irradiance coefficients (pbr), before intensity
  glm::mat3 ibl_rotation_t_{1.0f};  // the lookup matrix of the prefiltered cube
  float ibl_intensity_ = 1.0f;
  gl::VertexArray quad_vao_;
  gl::Buffer quad_vbo_;
  glm::mat3 env_rotation_t_{1.0f};
  float env_intensity_ = 1.0f;
  double shader_compile_ms_ = 0.0;
  std::vector<std::pair<double, std::pair<const MeshInstance*, const GpuPrimitive*>>> blended_;  // draw's BLEND list
  std::string env_key_;  // Environment::key of env_cube_, "" when not shared
  Uploads uploads_;
};

}  // namespace gp
