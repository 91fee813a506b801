// Numerics issue, item 1 on the GPU path: the shader's own rotate_to_normal, cut out of the
// embedded shaders/preview.frag text, compiled into a tiny program and run into an RGBA32F
// framebuffer, so the test exercises the real shader code on the GL implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "embedded_shaders.h"
#include "gl/gl.h"
#include "gl_support.h"

namespace gp {
namespace {

constexpr double kU = 1.0 / 16777216.0;  // 2^-24

// The text of `vec3 rotate_to_normal(...) { ... }` in the embedded fragment shader.
std::string rotateToNormalSource() {
  const std::string src = shaders::k_preview_frag;
  const size_t begin = src.find("vec3 rotate_to_normal(");
  if (begin == std::string::npos) return {};
  const size_t end = src.find("\n}", begin);
  return end == std::string::npos ? std::string() : src.substr(begin, end + 2 - begin) + "\n";
}

// Runs rotate_to_normal(n_i, e_k) for k = x, y, z and every normal of `normals` (one pixel
// each, three colour attachments) and returns the frame columns per normal.
struct FrameColumns {
  std::vector<glm::vec3> b1, b2, b3;  // images of e_x, e_y, e_z
};
FrameColumns runShader(const std::vector<glm::vec3>& normals) {
  FrameColumns out;
  const std::string fn = rotateToNormalSource();
  if (fn.empty()) {
    ADD_FAILURE() << "rotate_to_normal not found in shaders/preview.frag";
    return out;
  }
  const int width = 1024, height = int((normals.size() + width - 1) / width);
  const std::string vs =
      "#version 330 core\nvoid main() {\n"
      "  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
      "  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n}\n";
  const std::string fs =
      "#version 330 core\nuniform sampler2D u_normals;\n"
      "layout(location = 0) out vec4 o_b1;\nlayout(location = 1) out vec4 o_b2;\n"
      "layout(location = 2) out vec4 o_b3;\n" +
      fn +
      "void main() {\n"
      "  vec3 n = texelFetch(u_normals, ivec2(gl_FragCoord.xy), 0).xyz;\n"
      "  o_b1 = vec4(rotate_to_normal(n, vec3(1.0, 0.0, 0.0)), 1.0);\n"
      "  o_b2 = vec4(rotate_to_normal(n, vec3(0.0, 1.0, 0.0)), 1.0);\n"
      "  o_b3 = vec4(rotate_to_normal(n, vec3(0.0, 0.0, 1.0)), 1.0);\n}\n";
  std::string err;
  const GLuint prog = linkProgram(vs, fs, &err);
  if (!prog) ADD_FAILURE() << err << "\n"
                           << fs;

  std::vector<float> texels(size_t(width) * size_t(height) * 4, 0.0f);
  for (size_t i = 0; i < normals.size(); ++i)
    for (int c = 0; c < 3; ++c) texels[4 * i + size_t(c)] = normals[i][c];
  GLuint tex = 0, fbo = 0, rb[3] = {0, 0, 0}, vao = 0;
  glGenTextures(1, &tex);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(3, rb);
  for (int i = 0; i < 3; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, rb[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i), GL_RENDERBUFFER, rb[i]);
  }
  const GLenum bufs[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, bufs);
  EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glUseProgram(prog);
  glUniform1i(glGetUniformLocation(prog, "u_normals"), 0);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  std::vector<float> px(size_t(width) * size_t(height) * 4);
  for (int i = 0; i < 3; ++i) {
    glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + i));
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, px.data());
    std::vector<glm::vec3>& col = i == 0 ? out.b1 : i == 1 ? out.b2
                                                           : out.b3;
    for (size_t k = 0; k < normals.size(); ++k) col.emplace_back(px[4 * k], px[4 * k + 1], px[4 * k + 2]);
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  glUseProgram(0);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteVertexArrays(1, &vao);
  glDeleteRenderbuffers(3, rb);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &tex);
  glDeleteProgram(prog);
  return out;
}

// Orthonormality error of (b1, b2, n) in units of 2^-24 (largest entry of |B^T B - I|).
double frameError(glm::vec3 n, glm::vec3 b1, glm::vec3 b2) {
  const glm::dvec3 b[3] = {glm::dvec3(b1), glm::dvec3(b2), glm::dvec3(n)};
  double e = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) e = std::max(e, std::abs(glm::dot(b[i], b[j]) - (i == j ? 1.0 : 0.0)));
  return std::isfinite(e) ? e / kU : 1e30;
}

TEST(NumericsShader, TinyNegativeZKeepsTheFrame) {
  ASSERT_TRUE(test::ensureContext());
  const float z = -1.0e-12f;
  const std::vector<glm::vec3> normals = {{1, 0, z}, {-1, 0, z}, {0.6f, 0.8f, z}, {0, 0, 1}, {0, 0, -1}};
  const FrameColumns f = runShader(normals);
  ASSERT_EQ(f.b1.size(), normals.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    const double e = frameError(normals[i], f.b1[i], f.b2[i]);
    std::printf("[numerics] shader rotate_to_normal at n = (%g, %g, %g): error %.3g u\n", normals[i].x,
                normals[i].y, normals[i].z, e);
    EXPECT_LE(e, 8.0) << "n = " << normals[i].x << "," << normals[i].y << "," << normals[i].z << " b1 = "
                      << f.b1[i].x << "," << f.b1[i].y << "," << f.b1[i].z;
  }
}

TEST(NumericsShader, UniformNormalsAndSouthCap) {
  ASSERT_TRUE(test::ensureContext());
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uz(-1.0, 1.0), uphi(0.0, 6.283185307179586), uh(6e-8, 1e-3);
  std::vector<glm::vec3> normals;
  const size_t kUniform = 1 << 20, kCap = 1 << 16;
  for (size_t i = 0; i < kUniform + kCap; ++i) {
    const double z = i < kUniform ? uz(rng) : -1.0 + uh(rng);
    const double phi = uphi(rng), r = std::sqrt(std::max(0.0, 1.0 - z * z));
    normals.push_back(glm::vec3(glm::dvec3(r * std::cos(phi), r * std::sin(phi), z)));
  }
  const FrameColumns f = runShader(normals);
  ASSERT_EQ(f.b1.size(), normals.size());
  double worst = 0.0, worst_cap = 0.0;
  for (size_t i = 0; i < normals.size(); ++i) {
    const double e = frameError(normals[i], f.b1[i], f.b2[i]);
    (i < kUniform ? worst : worst_cap) = std::max(i < kUniform ? worst : worst_cap, e);
  }
  std::printf("[numerics] shader rotate_to_normal on this GL: %zu uniform normals max %.2f u, south cap max %.2f u\n",
              kUniform, worst, worst_cap);
  EXPECT_LE(worst, 8.0);
  EXPECT_LE(worst_cap, 2.0);
}

TEST(NumericsShader, MapsZToNormalWithOrthonormalFrame) {
  ASSERT_TRUE(test::ensureContext());
  const std::vector<glm::vec3> normals = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, {0.48f, 0.6f, 0.64f}, {0.48f, -0.6f, -0.64f}};
  const FrameColumns f = runShader(normals);
  ASSERT_EQ(f.b3.size(), normals.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    EXPECT_LE(glm::length(f.b3[i] - normals[i]), 1e-7f) << i;
    EXPECT_LE(frameError(normals[i], f.b1[i], f.b2[i]), 8.0) << i;
  }
}

}  // namespace
}  // namespace gp
