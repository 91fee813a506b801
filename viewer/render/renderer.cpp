#include "renderer.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "embedded_shaders.h"
#include "gl/gl.h"
#include "gltf/tangents.h"
#include "image/mipmaps.h"
#include "image/srgb.h"
#include "plan/environment_prep.h"

namespace gp {

namespace {

// Whether a shader's compile or a program's link (`status`) failed: then `err` is `what` and
// the info log, and the object is deleted.
template <class GetIv, class GetLog, class Delete>
bool failed(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, Delete del, const std::string& what,
            std::string* err) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return false;
  char log[4096] = {};
  get_log(object, sizeof log, nullptr, log);
  *err = what + log;
  del(object);
  return true;
}

GLuint compile(GLenum type, const std::string& src, std::string* err) {
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  const std::string what = std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: ";
  return failed(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader, what, err) ? 0 : s;
}

glm::mat4 toFloat(const glm::dmat4& m) { return glm::mat4(m); }

// The environment's rotation with --env-rotate composed in, as the lookup rule's matrix: the
// shader reads world d at transpose(R) * F * d, F = diag(-1, 1, 1); turning the environment by
// Ry(a) reads d' = transpose(Ry(a)) * d, and F * transpose(Ry(a)) * F = Ry(a).
glm::mat3 cubeLookupMatrix(const glm::dquat& rotation, double rotate_deg) {
  const glm::dmat3 ry = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(rotate_deg), glm::dvec3(0, 1, 0)));
  return glm::mat3(glm::transpose(glm::mat3_cast(rotation)) * ry);
}

// How a texture's levels are written: into storage allocated once for all of them
// (ARB_texture_storage: immutable, exact), or level by level with the level count set before
// the first (no extension). Left to itself, Mesa sizes a texture from its first level on a
// guess of the levels to come and allocates it again when the rest arrive: 50 MB more at the
// peak for a DamagedHelmet-sized scene (docs/performance.md).
class LevelWriter {
 public:
  // `target`: GL_TEXTURE_2D or GL_TEXTURE_CUBE_MAP, bound; `levels` of a `width` x `height`
  // level 0, each a halving (rounded down, at least 1) of the one above.
  LevelWriter(bool storage, GLenum target, int levels, GLenum internal, int width, int height)
      : storage_(storage), internal_(internal) {
    if (storage_) glTexStorage2D(target, levels, internal, width, height);
    else glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, levels - 1);
  }
  // Level `level` of `face` (GL_TEXTURE_2D, or a cube face's target).
  void write(GLenum face, int level, int width, int height, GLenum format, GLenum type, const void* data) const {
    if (storage_) glTexSubImage2D(face, level, 0, 0, width, height, format, type, data);
    else glTexImage2D(face, level, GLint(internal_), width, height, 0, format, type, data);
  }

 private:
  bool storage_;
  GLenum internal_;
};

// Whether `levels` images (level 0 first) form the chain LevelWriter allocates.
template <class LevelAt>
bool halvingChain(size_t levels, const LevelAt& at) {
  for (size_t l = 1; l < levels; ++l)
    if (at(l).width != std::max(1, at(l - 1).width / 2) || at(l).height != std::max(1, at(l - 1).height / 2))
      return false;
  return true;
}

}  // namespace

unsigned linkProgram(const std::string& vertex_src, const std::string& fragment_src, std::string* err) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_src, err);
  if (!vs) return 0;
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_src, err);
  if (!fs) {
    glDeleteShader(vs);
    return 0;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  return failed(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, "shader link: ", err) ? 0 : p;
}

Renderer::Renderer() = default;
Renderer::~Renderer() = default;

bool Renderer::init(std::string* err) {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    *err = "OpenGL " + std::to_string(major) + "." + std::to_string(minor) +
           " context; 3.3 core or newer is needed";
    return false;
  }
  reversed_z_ = GLAD_GL_ARB_clip_control && glClipControl != nullptr;
  texture_storage_ = GLAD_GL_ARB_texture_storage && glTexStorage2D != nullptr;
  // Cube faces are filtered across their edges.
  glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
  const float quad[] = {-1, -1, 0.999f, 1, -1, 0.999f, -1, 1, 0.999f, 1, 1, 0.999f};
  quad_vao_ = gl::makeVertexArray();
  quad_vbo_ = gl::makeBuffer();
  glBindVertexArray(quad_vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, quad_vbo_.id());
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  // The quad's clip position is both its position and its "normal" (see preview.vert).
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  return glGetError() == GL_NO_ERROR || (*err = "GL error while initialising", false);
}

Renderer::Program* Renderer::program(const ShaderKey& key, std::string* err) {
  auto it = programs_.find(key);
  if (it != programs_.end()) return &it->second;
  const auto compile_start = std::chrono::steady_clock::now();
  const std::string header = "#version 330 core\n" + key.defines();
  const GLuint p = linkProgram(header + shaders::k_preview_vert, header + shaders::k_preview_frag, err);
  if (!p) return nullptr;
  Program prog;
  prog.program = gl::Program(p);
  auto loc = [&](const char* n) { return glGetUniformLocation(p, n); };
  prog.u_model = loc("u_model");
  prog.u_normal_matrix = loc("u_normal_matrix");
  prog.u_view_proj = loc("u_view_proj");
  prog.u_mtex = loc("u_mtex");
  prog.u_reflective = loc("u_reflective");
  prog.u_eye = loc("u_eye");
  prog.u_base_color_factor = loc("u_base_color_factor");
  prog.u_alpha = loc("u_alpha");
  prog.u_env = loc("u_env");
  prog.u_env_rotation_t = loc("u_env_rotation_t");
  prog.u_env_intensity = loc("u_env_intensity");
  prog.u_background_linear = loc("u_background_linear");
  prog.u_normal_map = loc("u_normal_map");
  prog.u_normal_scale = loc("u_normal_scale");
  prog.u_base_color_map = loc("u_base_color_map");
  prog.u_alpha_cutoff = loc("u_alpha_cutoff");
  prog.u_base_color_uv_transform = loc("u_base_color_uv_transform");
  prog.u_normal_uv_transform = loc("u_normal_uv_transform");
  prog.u_env_rough = loc("u_env_rough");
  prog.u_env_rough_max_lod = loc("u_env_rough_max_lod");
  prog.u_roughness = loc("u_roughness");
  prog.u_exposure_scale = loc("u_exposure_scale");
  prog.u_metallic = loc("u_metallic");
  prog.u_brdf_lut = loc("u_brdf_lut");
  prog.u_sh = loc("u_sh");
  prog.u_ibl_rotation_t = loc("u_ibl_rotation_t");
  prog.u_ibl_intensity = loc("u_ibl_intensity");
  prog.u_metallic_roughness_map = loc("u_metallic_roughness_map");
  prog.u_metallic_roughness_uv_transform = loc("u_metallic_roughness_uv_transform");
  prog.u_occlusion_map = loc("u_occlusion_map");
  prog.u_occlusion_strength = loc("u_occlusion_strength");
  prog.u_occlusion_uv_transform = loc("u_occlusion_uv_transform");
  prog.u_emissive = loc("u_emissive");
  prog.u_emissive_map = loc("u_emissive_map");
  prog.u_emissive_uv_transform = loc("u_emissive_uv_transform");
  glUseProgram(p);
  if (prog.u_env >= 0) glUniform1i(prog.u_env, 0);
  if (prog.u_normal_map >= 0) glUniform1i(prog.u_normal_map, 1);
  if (prog.u_base_color_map >= 0) glUniform1i(prog.u_base_color_map, 2);
  if (prog.u_env_rough >= 0) glUniform1i(prog.u_env_rough, 3);
  if (prog.u_metallic_roughness_map >= 0) glUniform1i(prog.u_metallic_roughness_map, 4);
  if (prog.u_occlusion_map >= 0) glUniform1i(prog.u_occlusion_map, 5);
  if (prog.u_emissive_map >= 0) glUniform1i(prog.u_emissive_map, 6);
  if (prog.u_brdf_lut >= 0) glUniform1i(prog.u_brdf_lut, 7);
  glUseProgram(0);
  shader_compile_ms_ +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - compile_start).count();
  return &programs_.emplace(key, std::move(prog)).first->second;
}

unsigned Renderer::textureId(int image) const {
  auto it = textures_.find(image);
  return it == textures_.end() ? 0u : it->second.id();
}

namespace {

// The GL internal format of the plan's TextureFormat.
GLenum glInternalFormat(TextureFormat f) {
  switch (f) {
    case TextureFormat::R8: return GL_R8;
    case TextureFormat::RG8: return GL_RG8;
    case TextureFormat::RGB8: return GL_RGB8;
    case TextureFormat::RGBA8: return GL_RGBA8;
    case TextureFormat::SRGB8: return GL_SRGB8;
    case TextureFormat::SRGB8_ALPHA8: return GL_SRGB8_ALPHA8;
    case TextureFormat::RGB16F: return GL_RGB16F;
    case TextureFormat::RGBA16F: return GL_RGBA16F;
    case TextureFormat::Unknown: break;
  }
  return GL_RGBA8;
}

// Runs prepare(k) for k in [0, n) on one thread per core, this one included, and upload(k)
// on this thread (the GL context's) as each is ready, so that the CPU work of the next
// overlaps the upload of the last and at most about one per thread waits in memory.
// `meanwhile` runs here first, while the other threads prepare. A k whose prepare runs out
// of memory (std::bad_alloc) is not uploaded: the smallest such k is returned, n when every
// one was uploaded.
template <class Prepare, class Upload>
size_t prepareThenUpload(size_t n, const Prepare& prepare, const Upload& upload,
                         const std::function<void()>& meanwhile) {
  std::atomic<size_t> next{0};
  std::mutex mu;
  std::condition_variable cv;
  std::vector<size_t> ready;
  size_t failed = n;
  auto take = [&] {
    const size_t k = next.fetch_add(1);
    if (k >= n) return false;
    bool made = true;
    try {
      prepare(k);
    } catch (const std::bad_alloc&) {
      made = false;
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      if (!made) failed = std::min(failed, k);
      ready.push_back(made ? k : n);  // n: done, nothing to upload
    }
    cv.notify_one();
    return true;
  };
  std::vector<std::thread> pool;
  const size_t threads = std::min<size_t>(n, std::max(1u, std::thread::hardware_concurrency()));
  for (size_t t = 1; t < threads; ++t) {
    try {
      pool.emplace_back([&] {
        while (take()) {
        }
      });
    } catch (const std::system_error&) {
      break;  // no more threads: the ones there (and this one) prepare the rest
    }
  }
  if (meanwhile) meanwhile();
  for (size_t done = 0; done < n;) {
    std::vector<size_t> batch;
    {
      std::lock_guard<std::mutex> lock(mu);
      batch.swap(ready);
    }
    if (batch.empty()) {
      if (!take()) {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return !ready.empty(); });
      }
      continue;
    }
    for (size_t k : batch)
      if (k < n) upload(k);
    done += batch.size();
  }
  for (std::thread& t : pool) t.join();
  return failed;
}

}  // namespace

// The CPU side of a texture: the levels to upload (loader/image/mipmaps.h uploadLevels). The
// levels are made on the CPU: glGenerateMipmap would have llvmpipe compile a blit shader in
// every process.
void Renderer::prepareTexture(TextureJob* job) const {
  const Image& img = scene_->images[size_t(job->plan.image)];
  const MipFilter filter = job->plan.srgb ? MipFilter::SrgbColor : job->plan.normal_map ? MipFilter::NormalMap
                                                                                        : MipFilter::Linear;
  // A packed map's channel (plan.h): read here, on any thread (a metallicRoughness image by
  // two hosts at once), freed by configure once every job is done.
  const AlphaSource& from = job->plan.alpha;
  AlphaChannel alpha;
  if (from.image >= 0) {
    const Image& a = scene_->images[size_t(from.image)];
    alpha = {&a, packedChannel(*scene_, from)};
  }
  job->levels = uploadLevels(img, filter, job->plan.mipmaps, alpha);
  if (job->levels.widened.width > 0) freeTexels(job->plan.image);  // the widened copy is uploaded
}

void Renderer::freeTexels(int image) const {
  if (!free_images_ || free_images_ != scene_) return;
  // Each job has an image of its own (the plan keys textures by image): no other thread reads it.
  Image& img = free_images_->images[size_t(image)];
  std::vector<uint8_t>().swap(img.pixels8);
  std::vector<float>().swap(img.pixelsf);
}

void Renderer::uploadTexture(TextureJob* job) {
  const Image& img = job->levels.level0(scene_->images[size_t(job->plan.image)]);
  gl::Texture tex = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, tex.id());
  static const GLenum kFormats[5] = {0, GL_RED, GL_RG, GL_RGB, GL_RGBA};
  const GLenum format = kFormats[img.channels];
  // The plan's format rule (plan/plan.h), on the level as uploaded.
  const GLenum internal = glInternalFormat(textureFormatFor(img.channels, img.isFloat(), job->plan.srgb));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const std::vector<Image>& below = job->levels.below;
  // Uploaded unflipped: texture coordinate (0, 0) is the image's first row.
  const LevelWriter writer(texture_storage_, GL_TEXTURE_2D, int(below.size()) + 1, internal, img.width, img.height);
  auto upload = [&](int level, const Image& l) {
    writer.write(GL_TEXTURE_2D, level, l.width, l.height, format, l.isFloat() ? GL_FLOAT : GL_UNSIGNED_BYTE,
                 l.isFloat() ? static_cast<const void*>(l.pixelsf.data()) : l.pixels8.data());
  };
  upload(0, img);
  for (size_t l = 0; l < below.size(); ++l) upload(int(l + 1), below[l]);
  if (img.first_channel > 0) {
    // Channels the loader kept of an RGB(A) image, put back where the shader reads them
    // (a metallicRoughness map's green and blue); the others read 0, alpha 1.
    GLint swz[4];
    for (int k = 0; k < 4; ++k)
      swz[k] = k >= img.first_channel && k < img.first_channel + img.channels ? GLint(GL_RED + (k - img.first_channel))
               : k == 3                                                       ? GL_ONE
                                                                              : GL_ZERO;
    glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, swz);
  } else if (img.channels < 3) {
    // A grey image (or the red the loader kept of an occlusion map) reads as grey in R, G
    // and B, as glTF viewers expand it; a second channel is alpha.
    const GLint swz[4] = {GL_RED, GL_RED, GL_RED, img.channels == 2 ? GL_GREEN : GL_ONE};
    glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, swz);
  }
  const Sampler& sampler = job->plan.sampler;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, sampler.min_filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, sampler.mag_filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, sampler.wrap_s);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, sampler.wrap_t);
  textures_.insert_or_assign(job->plan.image, std::move(tex));
  texture_alpha_[job->plan.image] = job->plan.alpha;
  ++uploads_.textures;
  job->levels = UploadLevels();  // the CPU copies are not kept
  freeTexels(job->plan.image);
}

bool Renderer::uploadEnvironment(const Environment& env, std::string* err) {
  env_cube_ = gl::makeTexture();
  glBindTexture(GL_TEXTURE_CUBE_MAP, env_cube_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Faces go to +X + i in the file's order, top row first, unflipped (conventions.md);
  // their levels are made on the CPU, each face on its own, in linear light, on one thread
  // per core. Every face has the full chain of its (square, shared) size; 8-bit faces are
  // uploaded widened to four channels (uploadLevels).
  int levels = 1;
  for (int w = env.faces[0].width; w > 1; w /= 2) ++levels;
  const bool is_float = env.faces[0].isFloat();
  bool one_format = true;
  for (const Image& face : env.faces) one_format = one_format && face.isFloat() == is_float;
  // (Faces of mixed kinds leave the cube incomplete, as before: each level takes its own format.)
  const LevelWriter writer(texture_storage_ && one_format, GL_TEXTURE_CUBE_MAP, levels,
                           is_float ? GL_RGB16F : GL_SRGB8_ALPHA8, env.faces[0].width, env.faces[0].height);
  std::array<UploadLevels, 6> faces;
  const size_t failed = prepareThenUpload(
      6, [&](size_t f) { faces[f] = uploadLevels(env.faces[f], MipFilter::SrgbColor, true); },
      [&](size_t f) {
        const std::vector<Image>& below = faces[f].below;
        for (size_t level = 0; level <= below.size(); ++level) {
          const Image& img = level == 0 ? faces[f].level0(env.faces[f]) : below[level - 1];
          const GLenum face = GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f);
          if (one_format)
            writer.write(face, GLint(level), img.width, img.height, img.channels == 4 ? GL_RGBA : GL_RGB,
                         img.isFloat() ? GL_FLOAT : GL_UNSIGNED_BYTE,
                         img.isFloat() ? static_cast<const void*>(img.pixelsf.data()) : img.pixels8.data());
          else if (img.isFloat())
            glTexImage2D(face, GLint(level), GL_RGB16F, img.width, img.height, 0,
                         img.channels == 4 ? GL_RGBA : GL_RGB, GL_FLOAT, img.pixelsf.data());
          else
            glTexImage2D(face, GLint(level), img.channels == 4 ? GL_SRGB8_ALPHA8 : GL_SRGB8, img.width, img.height, 0,
                         img.channels == 4 ? GL_RGBA : GL_RGB, GL_UNSIGNED_BYTE, img.pixels8.data());
        }
        faces[f] = UploadLevels();
      },
      nullptr);
  if (failed < 6) {
    *err = "out of memory while making the environment's levels";
    return false;
  }
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_CUBE_MAP, w, GL_CLAMP_TO_EDGE);
  env_intensity_ = env.intensity;
  ++uploads_.environments;
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    *err = "GL error " + std::to_string(e) + " while uploading the environment";
    return false;
  }
  return true;
}

bool Renderer::uploadRoughEnvironment(const Environment& env, std::string* err) {
  env_rough_ = gl::makeTexture();
  glBindTexture(GL_TEXTURE_CUBE_MAP, env_rough_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const int levels = int(env.rough_levels.size());
  // Every level as RGB16F: a light may mix RGBD (float) and sRGB mips, and a cube map's
  // levels must share one format to be complete.
  const Image& top = env.rough_levels[0][0];
  const bool chain = halvingChain(size_t(levels), [&](size_t l) -> const Image& { return env.rough_levels[l][0]; });
  const LevelWriter writer(texture_storage_ && chain, GL_TEXTURE_CUBE_MAP, levels, GL_RGB16F, top.width, top.height);
  for (int level = 0; level < levels; ++level)
    for (int f = 0; f < 6; ++f) {
      const Image& img = env.rough_levels[size_t(level)][size_t(f)];
      std::vector<float> linear;
      if (!img.isFloat()) {
        linear.resize(img.pixels8.size());
        for (size_t i = 0; i < linear.size(); ++i) {
          linear[i] = srgbToLinear(img.pixels8[i] / 255.0f);
        }
      }
      writer.write(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), level, img.width, img.height, GL_RGB, GL_FLOAT,
                   img.isFloat() ? img.pixelsf.data() : linear.data());
    }
  // Level i is roughness i / (levels - 1): a chain that may stop above 1x1.
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_CUBE_MAP, w, GL_CLAMP_TO_EDGE);
  env_rough_max_lod_ = float(levels - 1);
  ++uploads_.prefiltered;
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    *err = "GL error " + std::to_string(e) + " while uploading the prefiltered environment";
    return false;
  }
  return true;
}

bool Renderer::uploadBrdfTable(std::string* err) {
  // The process's table (environment_prep.h): prepareEnvironment read or computed it with
  // the front end's cache folder; computed here, uncached, when nothing prepared it.
  const BrdfTable& t = brdfTable("");
  brdf_lut_ = gl::makeTexture();
  glBindTexture(GL_TEXTURE_2D, brdf_lut_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RG16F, t.size, t.size, 0, GL_RG, GL_FLOAT, t.ab.data());
  ++uploads_.brdf_tables;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    *err = "GL error " + std::to_string(e) + " while uploading the BRDF table";
    return false;
  }
  return true;
}

bool Renderer::setScene(const Scene& scene, const RenderSettings& settings, std::string* err) {
  scene_ = &scene;
  meshes_.clear();
  textures_.clear();
  texture_alpha_.clear();
  brdf_lut_.reset();
  // An environment with the key of the one uploaded (a batch's shared --env,
  // loader/environment/env_cache.h) stays uploaded, its prefiltered levels too where they are read.
  const Environment* env = scene.env_kind == EnvKind::Cube && scene.environment ? &*scene.environment : nullptr;
  const bool keep_env = env && !env->key.empty() && env->key == env_key_ && env_cube_;
  const bool keep_rough = keep_env && gp::environmentNeeds(scene, settings).prefiltered && env_rough_;
  if (!keep_env) {
    env_cube_.reset();
    env_key_.clear();
  }
  if (!keep_rough) env_rough_.reset();
  if (env && !keep_env) {
    if (!uploadEnvironment(*env, err)) return false;
    env_key_ = env->key;
  }
  // The geometry every variant reads: positions, normals and indices. What only some
  // variants read (texture coordinates, colours, tangents) is uploaded by configure.
  for (const Mesh& mesh : scene.meshes) {
    GpuMesh gm;
    for (const Primitive& prim : mesh.primitives) {
      GpuPrimitive gp;
      gp.source = &prim;
      gp.material = prim.material;
      gp.vao = gl::makeVertexArray();
      glBindVertexArray(gp.vao.id());
      gp.positions = uploadAttribute(0, 3, prim.positions.data(), prim.positions.size() * sizeof(glm::vec3));
      gp.normals = uploadAttribute(1, 3, prim.normals.data(), prim.normals.size() * sizeof(glm::vec3));
      gp.indices = gl::makeBuffer();
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gp.indices.id());
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(prim.indices.size() * sizeof(uint32_t)),
                   prim.indices.data(), GL_STATIC_DRAW);
      gp.index_count = GLsizei(prim.indices.size());
      glBindVertexArray(0);
      if (!prim.positions.empty()) {
        glm::vec3 lo = prim.positions[0], hi = prim.positions[0];
        for (const auto& v : prim.positions) lo = glm::min(lo, v), hi = glm::max(hi, v);
        gp.center = 0.5 * (glm::dvec3(lo) + glm::dvec3(hi));
      }
      ++uploads_.meshes;
      gm.primitives.push_back(std::move(gp));
    }
    meshes_.push_back(std::move(gm));
  }
  return configure(settings, err);
}

gl::Buffer Renderer::uploadAttribute(unsigned location, int components, const void* data, size_t bytes) {
  // Into the vertex array bound by the caller.
  gl::Buffer b = gl::makeBuffer();
  glBindBuffer(GL_ARRAY_BUFFER, b.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
  return b;
}

bool Renderer::configure(const RenderSettings& settings, std::string* err) {
  if (!scene_) {
    *err = "no scene to configure (setScene first)";
    return false;
  }
  const Scene& scene = *scene_;
  settings_ = settings;
  shader_compile_ms_ = 0.0;
  // What the variants read, decided by the plan (settings.h) for the renderer, the front
  // ends' prepareEnvironment and `info` alike.
  const EnvironmentNeeds needs = gp::environmentNeeds(scene, settings);
  const Environment* env = scene.env_kind == EnvKind::Cube && scene.environment ? &*scene.environment : nullptr;
  // The built-in sky reads world directions unflipped: --env-rotate alone, as transpose(Ry).
  env_rotation_t_ = glm::transpose(cubeLookupMatrix(glm::dquat(1.0, 0.0, 0.0, 0.0), settings.env_rotate_deg));
  // Its baked cube (pbr) is read with the lookup rule of an unrotated light.
  ibl_rotation_t_ = cubeLookupMatrix(glm::dquat(1.0, 0.0, 0.0, 0.0), settings.env_rotate_deg);
  ibl_intensity_ = 1.0f;
  if (env) {
    env_intensity_ = env->intensity;
    env_rotation_t_ = cubeLookupMatrix(env->rotation, settings.env_rotate_deg);
    ibl_rotation_t_ = env_rotation_t_;
    ibl_intensity_ = env->intensity;
  }
  // The prefiltered cube, once uploaded, stays for the scene (settings that do not read it
  // leave it alone); the front end prepares its levels before the settings that need them.
  if (needs.prefiltered && !env_rough_ && scene.environment && !scene.environment->rough_levels.empty() &&
      !uploadRoughEnvironment(*scene.environment, err))
    return false;
  const bool pbr_ibl = needs.irradiance_sh;
  if (pbr_ibl && (!scene.environment || scene.environment->rough_levels.empty() || !scene.environment->irradiance_sh)) {
    *err = "the pbr shading's environment was not prepared (prepareEnvironment: prefiltered levels and irradiance)";
    return false;
  }
  if (pbr_ibl)
    for (size_t i = 0; i < 9; ++i) sh_[i] = glm::vec3((*scene.environment->irradiance_sh)[i]);
  if (needs.brdf_table && !brdf_lut_ && !uploadBrdfTable(err)) return false;
  // The variants read the prefiltered cube where these settings read it and it is uploaded,
  // as a fresh setScene decides.
  const bool rough_uploaded = needs.prefiltered && env_rough_;
  // The plan (viewer/plan/plan.h, as `info` prints it), read from the prefiltered cube
  // actually uploaded: each primitive's variant and tangents, the textures, the background.
  plan_ = planFor(scene, settings, rough_uploaded);
  size_t next_plan = 0;
  for (GpuMesh& gm : meshes_)
    for (GpuPrimitive& gp : gm.primitives) {
      const Primitive& prim = *gp.source;
      const PrimitivePlan& pp = plan_.primitives.at(next_plan++);
      gp.key = pp.key;
      glBindVertexArray(gp.vao.id());
      auto attribute = [&](gl::Buffer* b, GLuint loc, int comps, const void* data, size_t bytes) {
        if (*b) return;
        *b = uploadAttribute(loc, comps, data, bytes);
        ++uploads_.vertex_attributes;
      };
      if (gp.key.texcoord)
        attribute(&gp.texcoord0, 2, 2, prim.texcoords0.data(), prim.texcoords0.size() * sizeof(glm::vec2));
      if (gp.key.texcoord1)
        attribute(&gp.texcoord1, 4, 2, prim.texcoords1.data(), prim.texcoords1.size() * sizeof(glm::vec2));
      if (gp.key.vertex_color)
        attribute(&gp.colors, 5, 4, prim.colors0.data(), prim.colors0.size() * sizeof(glm::vec4));
      if (gp.key.tangent_attribute) {
        // The frame's TANGENT data: each uploaded once, the one these settings read attached.
        const bool uv_frame = pp.tangent_frame == TangentFrame::Uv;
        gl::Buffer* b = uv_frame ? &gp.uv_tangents : &gp.gltf_tangents;
        if (!*b) {
          // From the set the normal map reads.
          const std::vector<glm::vec4> generated =
              pp.generate_tangents ? generateUvTangents(prim, gp.key.normal_uv1 ? 1 : 0) : std::vector<glm::vec4>();
          const std::vector<glm::vec4>& t =
              !uv_frame ? prim.tangents : prim.uv_tangents.empty() ? generated
                                                                   : prim.uv_tangents;
          attribute(b, 3, 4, t.data(), t.size() * sizeof(glm::vec4));
        } else {
          glBindBuffer(GL_ARRAY_BUFFER, b->id());
          glEnableVertexAttribArray(3);
          glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
        }
      }
      glBindVertexArray(0);
    }
  std::vector<TextureJob> jobs;  // the plan's textures not uploaded yet
  for (const TexturePlan& t : plan_.textures) {
    // Uploaded already, unless this plan packs into its alpha what the upload did not (a plan
    // that packs nothing there reads no alpha of it).
    const auto uploaded = texture_alpha_.find(t.image);
    if (uploaded != texture_alpha_.end() && (t.alpha.image < 0 || uploaded->second == t.alpha)) continue;
    const Image& img = scene.images[size_t(t.image)];
    if (free_images_ == scene_ && img.pixels8.empty() && img.pixelsf.empty()) {
      *err = "image " + std::to_string(t.image) + " was freed after the first upload (freeImagesOnUpload)";
      return false;
    }
    if (t.alpha.image >= 0) {
      // The plan packs by the headers; the decoded images must agree (uploadLevels' rule).
      const Image& a = scene.images[size_t(t.alpha.image)];
      if (!alphaChannelFits(img, {&a, packedChannel(scene, t.alpha)})) {
        *err = "image " + std::to_string(t.alpha.image) +
               (a.pixels8.empty() && a.pixelsf.empty()
                    ? ", which the plan packs into the alpha of image " + std::to_string(t.image) +
                          ", has no decoded texels (not decoded, or freed after the first upload)"
                    : " does not match image " + std::to_string(t.image) + ", whose texture's alpha the plan packs it into");
        return false;
      }
    }
    jobs.push_back({t, {}});
  }
  // The textures' levels are made on the other cores while this one compiles the variants,
  // then on all of them; each is uploaded here as it is ready.
  bool compiled = true;
  const size_t failed = prepareThenUpload(
      jobs.size(), [&](size_t k) { prepareTexture(&jobs[k]); },
      [&](size_t k) { uploadTexture(&jobs[k]); },
      [&] {
        for (const GpuMesh& gm : meshes_)
          for (const GpuPrimitive& gp : gm.primitives) compiled = compiled && program(gp.key, err);
        if (compiled && plan_.background_pass) compiled = program(plan_.background_key, err);
      });
  for (const TextureJob& job : jobs)
    if (job.plan.alpha.image >= 0) freeTexels(job.plan.alpha.image);
  if (failed < jobs.size()) {
    *err = "out of memory while making the levels of image " + std::to_string(jobs[failed].plan.image);
    return false;
  }
  if (!compiled) return false;
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    *err = "GL error " + std::to_string(e) + " while uploading the scene";
    return false;
  }
  return true;
}

void Renderer::drawBackground(const CameraMatrices& camera) {
  Program* p = program(plan_.background_key, nullptr);
  glUseProgram(p->program.id());
  const glm::mat4 identity(1.0f);
  glUniformMatrix4fv(p->u_model, 1, GL_FALSE, glm::value_ptr(identity));
  const glm::mat3 identity3(1.0f);
  glUniformMatrix3fv(p->u_normal_matrix, 1, GL_FALSE, glm::value_ptr(identity3));
  // The quad's clip depth on the far plane (0 with reversed-Z, else 1 in [-1, 1]): drawn
  // after the opaque surfaces, it passes the depth test only where none was drawn. Its
  // "normal", which M_tex maps to the direction, keeps the quad's own z.
  glm::mat4 to_far(1.0f);
  to_far[2][2] = 0.0f;
  to_far[3][2] = reversed_z_ ? 0.0f : 1.0f;
  glUniformMatrix4fv(p->u_view_proj, 1, GL_FALSE, glm::value_ptr(to_far));
  // M_tex = R_view^-1 * P^-1, computed in double for this camera and frame.
  const glm::mat4 mtex = toFloat(camera.mtex);
  glUniformMatrix4fv(p->u_mtex, 1, GL_FALSE, glm::value_ptr(mtex));
  glUniform1i(p->u_reflective, 0);
  glUniform1f(p->u_alpha, 1.0f);
  if (p->u_env_rotation_t >= 0) glUniformMatrix3fv(p->u_env_rotation_t, 1, GL_FALSE, glm::value_ptr(env_rotation_t_));
  if (p->u_env_intensity >= 0) glUniform1f(p->u_env_intensity, env_intensity_);
  if (p->u_exposure_scale >= 0) glUniform1f(p->u_exposure_scale, std::exp2(settings_.exposure));
  // Drawn after the opaque and MASK surfaces, without depth writes: where they cover a
  // sample, its depth is nearer than the far plane and the quad is not shaded there.
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(reversed_z_ ? GL_GEQUAL : GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glBindVertexArray(quad_vao_.id());
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glDepthMask(GL_TRUE);
  glDepthFunc(reversed_z_ ? GL_GREATER : GL_LESS);
}

void Renderer::drawPrimitive(const CameraMatrices& camera, const MeshInstance& inst, const GpuPrimitive& gp) {
  // Camera-relative: the eye is subtracted in double before the cast to float.
  glm::dmat4 model = inst.world;
  model[3] -= glm::dvec4(camera.eye, 0.0);
  const glm::mat4 model_f = toFloat(model);
  const glm::mat3 normal_matrix(glm::transpose(glm::inverse(glm::dmat3(inst.world))));
  const glm::mat4 view_proj = toFloat(camera.proj * camera.view_rel);
  const Background& bg = settings_.background;
  const glm::vec3 clear = bg.mode == BackgroundMode::Color ? bg.color : glm::vec3(0.0f);
  const glm::vec3 bg_linear(srgbToLinear(clear.x), srgbToLinear(clear.y), srgbToLinear(clear.z));
  // glTF: a node whose world matrix mirrors (negative determinant) reverses the winding.
  glFrontFace(glm::determinant(glm::dmat3(inst.world)) < 0.0 ? GL_CW : GL_CCW);
  if (gp.key.double_sided) glDisable(GL_CULL_FACE);
  else glEnable(GL_CULL_FACE);
  Program* p = program(gp.key, nullptr);
  glUseProgram(p->program.id());
  glUniformMatrix4fv(p->u_model, 1, GL_FALSE, glm::value_ptr(model_f));
  glUniformMatrix3fv(p->u_normal_matrix, 1, GL_FALSE, glm::value_ptr(normal_matrix));
  glUniformMatrix4fv(p->u_view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
  const glm::mat4 identity(1.0f);
  glUniformMatrix4fv(p->u_mtex, 1, GL_FALSE, glm::value_ptr(identity));
  glUniform1i(p->u_reflective, settings_.part >= 3 ? 1 : 0);
  glm::vec3 eye(0.0f);
  if (camera.proj[2][3] == 0.0) {
    // Orthographic: every view ray runs along the forward axis, from an eye at infinity;
    // 1e7 m behind stands in for it (float error well below 1e-6 rad for scenes under 1 km).
    const glm::dvec3 forward = -glm::normalize(glm::dvec3(glm::inverse(camera.view)[2]));
    eye = glm::vec3(-forward * 1.0e7);
  }
  glUniform3fv(p->u_eye, 1, glm::value_ptr(eye));
  const Material* mat = gp.material >= 0 ? &scene_->materials[size_t(gp.material)] : nullptr;
  const glm::vec4 base = mat ? mat->base_color_factor : glm::vec4(1.0f);
  if (p->u_base_color_factor >= 0) glUniform4fv(p->u_base_color_factor, 1, glm::value_ptr(base));
  glUniform1f(p->u_alpha, 1.0f);
  if (p->u_env_rotation_t >= 0) glUniformMatrix3fv(p->u_env_rotation_t, 1, GL_FALSE, glm::value_ptr(env_rotation_t_));
  if (p->u_env_intensity >= 0) glUniform1f(p->u_env_intensity, env_intensity_);
  if (p->u_background_linear >= 0) glUniform3fv(p->u_background_linear, 1, glm::value_ptr(bg_linear));
  if (gp.key.normal_map) {
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, textures_.at(mat->normal_texture.image).id());
    glUniform1f(p->u_normal_scale, mat->normal_scale);
    if (p->u_normal_uv_transform >= 0)
      glUniformMatrix3fv(p->u_normal_uv_transform, 1, GL_FALSE, glm::value_ptr(mat->normal_texture.uv_transform));
  }
  if (gp.key.base_color_map) {
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, textures_.at(mat->base_color_texture.image).id());
    if (p->u_base_color_uv_transform >= 0)
      glUniformMatrix3fv(p->u_base_color_uv_transform, 1, GL_FALSE,
                         glm::value_ptr(mat->base_color_texture.uv_transform));
  }
  if (p->u_alpha_cutoff >= 0) glUniform1f(p->u_alpha_cutoff, mat ? mat->alpha_cutoff : 0.5f);
  if (p->u_exposure_scale >= 0) glUniform1f(p->u_exposure_scale, std::exp2(settings_.exposure));
  if (gp.key.env_rough) {
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_CUBE_MAP, env_rough_.id());
    glUniform1f(p->u_env_rough_max_lod, env_rough_max_lod_);
    glUniform1f(p->u_roughness, std::clamp(mat->roughness_factor, 0.0f, 1.0f));
  }
  if (gp.key.pbr) drawPbrUniforms(*p, gp, mat);
  glBindVertexArray(gp.vao.id());
  glDrawElements(GL_TRIANGLES, gp.index_count, GL_UNSIGNED_INT, nullptr);
}

// The pbr model's uniforms and textures (glTF's defaults without a material: metal 1, rough 1).
void Renderer::drawPbrUniforms(const Program& p, const GpuPrimitive& gp, const Material* mat) {
  if (p.u_metallic >= 0) glUniform1f(p.u_metallic, mat ? mat->metallic_factor : 1.0f);
  if (p.u_roughness >= 0) glUniform1f(p.u_roughness, std::clamp(mat ? mat->roughness_factor : 1.0f, 0.0f, 1.0f));
  if (p.u_brdf_lut >= 0) {
    glActiveTexture(GL_TEXTURE7);
    glBindTexture(GL_TEXTURE_2D, brdf_lut_.id());
  }
  if (p.u_sh >= 0) glUniform3fv(p.u_sh, 9, glm::value_ptr(sh_[0]));
  if (p.u_ibl_rotation_t >= 0) glUniformMatrix3fv(p.u_ibl_rotation_t, 1, GL_FALSE, glm::value_ptr(ibl_rotation_t_));
  if (p.u_ibl_intensity >= 0) glUniform1f(p.u_ibl_intensity, ibl_intensity_);
  if (p.u_env_rough >= 0) {
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_CUBE_MAP, env_rough_.id());
    glUniform1f(p.u_env_rough_max_lod, env_rough_max_lod_);
  }
  auto bind = [&](bool on, GLenum unit, const TextureRef& t, int transform) {
    if (!on) return;
    glActiveTexture(unit);
    glBindTexture(GL_TEXTURE_2D, textures_.at(t.image).id());
    if (transform >= 0) glUniformMatrix3fv(transform, 1, GL_FALSE, glm::value_ptr(t.uv_transform));
  };
  if (!mat) return;
  bind(gp.key.metallic_roughness_map, GL_TEXTURE4, mat->metallic_roughness_texture, p.u_metallic_roughness_uv_transform);
  bind(gp.key.occlusion_map && !gp.key.occlusion_from_mr && gp.key.occlusion_host == AlphaHost::Own, GL_TEXTURE5, mat->occlusion_texture, p.u_occlusion_uv_transform);
  bind(gp.key.emissive_map, GL_TEXTURE6, mat->emissive_texture, p.u_emissive_uv_transform);
  if (p.u_occlusion_strength >= 0) glUniform1f(p.u_occlusion_strength, mat->occlusion_strength);
  if (p.u_emissive >= 0) {
    const glm::vec3 e = mat->emissive_factor * mat->emissive_strength;
    glUniform3fv(p.u_emissive, 1, glm::value_ptr(e));
  }
}

void Renderer::draw(const CameraMatrices& camera, unsigned fbo, int width, int height) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, width, height);
  if (reversed_z_) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  const Background& bg = settings_.background;
  const bool transparent = bg.mode == BackgroundMode::Transparent;
  const glm::vec3 clear = bg.mode == BackgroundMode::Color ? bg.color : glm::vec3(0.0f);
  // The clear colour is written as is: it is already sRGB-encoded.
  glClearColor(clear.x, clear.y, clear.z, transparent ? 0.0f : 1.0f);
  glClearDepth(reversed_z_ ? 0.0 : 1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  const bool background_pass = plan_.background_pass;
  if (env_cube_) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_CUBE_MAP, env_cube_.id());
  }
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(reversed_z_ ? GL_GREATER : GL_LESS);
  // Opaque and MASK surfaces first, then the background where they left the far plane;
  // BLEND ones after them, back to front by the distance of each primitive's centre from
  // the eye, reading depth without writing it. The list is kept: no allocation per frame.
  std::vector<std::pair<double, std::pair<const MeshInstance*, const GpuPrimitive*>>>& blended = blended_;
  blended.clear();
  for (const MeshInstance& inst : scene_->instances)
    for (const GpuPrimitive& gp : meshes_[size_t(inst.mesh)].primitives) {
      if (gp.key.alpha_mode == AlphaMode::Blend) {
        const glm::dvec3 c = glm::dvec3(inst.world * glm::dvec4(gp.center, 1.0));
        blended.push_back({glm::length(c - camera.eye), {&inst, &gp}});
        continue;
      }
      drawPrimitive(camera, inst, gp);
    }
  if (background_pass) drawBackground(camera);
  if (!blended.empty()) {
    std::stable_sort(blended.begin(), blended.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    // Straight alpha out of the shader; "over" in the framebuffer leaves colour times alpha
    // over a transparent background, which OffscreenTarget::readRgba turns back to straight.
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    for (const auto& [distance, item] : blended) drawPrimitive(camera, *item.first, *item.second);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glEnable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
  glUseProgram(0);
}

std::vector<ShaderKey> Renderer::compiledKeys() const {
  std::vector<ShaderKey> keys;
  for (const auto& [key, program] : programs_) keys.push_back(key);
  return keys;
}

std::vector<std::string> Renderer::activeUniforms(const ShaderKey& key) const {
  std::vector<std::string> names;
  auto it = programs_.find(key);
  if (it == programs_.end()) return names;
  const GLuint p = it->second.program.id();
  GLint count = 0;
  glGetProgramiv(p, GL_ACTIVE_UNIFORMS, &count);
  for (GLint i = 0; i < count; ++i) {
    char name[256];
    GLsizei len = 0;
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(p, GLuint(i), sizeof name, &len, &size, &type, name);
    names.emplace_back(name, size_t(len));
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace gp
