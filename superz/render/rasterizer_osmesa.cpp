#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "superz/base/check.h"
#include "superz/render/gl_context.h"
#include "superz/render/rasterizer.h"

namespace superz {
namespace {

constexpr float kClearDepth = 1e30f;  // "no fragment" in the linear-depth attachment

const char* kVertexShader = R"(
layout(location = 0) in vec3 p_B;
layout(location = 1) in vec3 n_B;
uniform mat4 X_WB;
uniform mat4 view_projection;
out vec3 p_W;
out vec3 n_W;
void main() {
  vec4 w = X_WB * vec4(p_B, 1.0);
  p_W = w.xyz;
  n_W = mat3(X_WB) * n_B;
  gl_Position = view_projection * w;
}
)";

// The same shading as ShadeSurface() in volume_geometry.cpp. Compiled twice: without PEEL for the
// nearest layer, which then neither samples nor discards, so that llvmpipe tests depth before
// shading (half the raster time of a frame), and with PEEL for the layers behind it.
const char* kFragmentShader = R"(
in vec3 p_W;
in vec3 n_W;
uniform vec3 eye;
uniform vec3 forward;
uniform float near_mm;
uniform int perspective;
uniform vec3 to_light;
uniform vec3 color;
uniform float opacity;
uniform vec4 shading;  // ambient, diffuse, specular, shininess
uniform float peel_epsilon;
uniform sampler2D previous_depth;
layout(location = 0) out vec4 out_rgba;
layout(location = 1) out float out_depth;
void main() {
  float depth = dot(p_W - eye, forward) - near_mm;
#ifdef PEEL
  float previous = texelFetch(previous_depth, ivec2(gl_FragCoord.xy), 0).r;
  if (depth <= previous + peel_epsilon) discard;
#endif
  vec3 v = perspective != 0 ? normalize(p_W - eye) : forward;
  float len = length(n_W);
  vec3 n = len > 0.0 ? n_W / len : -v;
  if (dot(n, v) > 0.0) n = -n;
  vec3 h = normalize(to_light - v);
  float diffuse = shading.x + shading.y * max(0.0, dot(n, to_light));
  float specular = shading.z * pow(max(0.0, dot(n, h)), shading.w);
  out_rgba = vec4(opacity * (color * diffuse + vec3(specular)), opacity);
  out_depth = depth;
}
)";

GLuint CompileShader(GLenum kind, const char* source, const char* defines = "") {
  const GLuint shader = glCreateShader(kind);
  const char* sources[] = {"#version 330 core\n", defines, source};
  glShaderSource(shader, 3, sources, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("rasterizer: shader does not compile: ") + log);
  }
  return shader;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei indices = 0;
  bool closed_outward = false;  // back faces never show when it is the nearest surface
};

// A closed mesh wound consistently with its normals out (Mesh's CCW convention): each directed
// edge once, its reverse once, and a positive volume. Only such a mesh may drop its back faces.
bool ClosedOutward(const Mesh& mesh) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.num_triangles() * 3);
  double volume6 = 0;
  for (const Eigen::Vector3i& t : mesh.triangles()) {
    for (int k = 0; k < 3; ++k) edges.emplace_back(t[k], t[(k + 1) % 3]);
    const Eigen::Vector3d a = mesh.positions()[t.x()].cast<double>(),
                          b = mesh.positions()[t.y()].cast<double>(),
                          c = mesh.positions()[t.z()].cast<double>();
    volume6 += a.dot(b.cross(c));
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;
  for (const auto& [a, b] : edges)
    if (!std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a))) return false;
  return volume6 > 0;
}

// A linked shader program and the locations of the uniforms that change per object.
struct Program {
  GLuint id = 0;
  GLint model = -1, color = -1, opacity = -1, shading = -1;
};

// Compiles and links the program (defines: "" or "#define PEEL\n") and sets the uniforms that
// stay for the camera and the light.
Program MakeProgram(const char* defines, const Camera& camera, const Eigen::Vector3d& light_W,
                    double peel_epsilon) {
  Program p;
  p.id = glCreateProgram();
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, kFragmentShader, defines);
  glAttachShader(p.id, vs);
  glAttachShader(p.id, fs);
  glLinkProgram(p.id);
  GLint ok = 0;
  glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (!ok) throw std::runtime_error("rasterizer: shader program does not link");
  auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
  p.model = loc("X_WB");
  p.color = loc("color");
  p.opacity = loc("opacity");
  p.shading = loc("shading");
  glUseProgram(p.id);
  const Eigen::Matrix4f vp = (camera.ProjectionMatrix() * camera.ViewMatrix()).cast<float>();
  glUniformMatrix4fv(loc("view_projection"), 1, GL_FALSE, vp.data());
  const Eigen::Vector3f eye = camera.spec().from.cast<float>();
  const Eigen::Vector3f fwd = camera.forward().cast<float>();
  const Eigen::Vector3f to_light = (-light_W.normalized()).cast<float>();
  glUniform3fv(loc("eye"), 1, eye.data());
  glUniform3fv(loc("forward"), 1, fwd.data());
  glUniform1f(loc("near_mm"), float(camera.spec().near));
  glUniform1i(loc("perspective"), camera.spec().projection == Projection::kPerspective ? 1 : 0);
  glUniform3fv(loc("to_light"), 1, to_light.data());
  glUniform1f(loc("peel_epsilon"), float(peel_epsilon));
  glUniform1i(loc("previous_depth"), 0);
  return p;
}

}  // namespace

struct Rasterizer::Impl {
  Camera camera;
  Eigen::Vector3d light_direction_W;
  std::vector<MeshObject> objects;
  RasterizerOptions options;
  std::unique_ptr<GlContext> context;
  Program nearest, peel;  // the first layer; the layers behind it
  std::vector<GpuMesh> meshes;
  GLuint fbo = 0, color_tex = 0, depth_rb = 0, linear_depth_tex[2] = {0, 0};
  std::vector<float> scratch_rgba, scratch_depth;  // (rect area × 4), (rect area), bottom-up

  explicit Impl(const Camera& c) : camera(c) {}
};

Rasterizer::Rasterizer(const Camera& camera, const Eigen::Vector3d& light_direction_W,
                       std::vector<MeshObject> objects, const RasterizerOptions& options)
    : impl_(std::make_unique<Impl>(camera)) {
  Impl& m = *impl_;
  if (options.max_layers < 1)
    throw InputError("rasterizer: max_layers must be at least 1; got " +
                     std::to_string(options.max_layers));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i].mesh)
      throw InputError("rasterizer: object " + std::to_string(i) + " ('" + objects[i].name +
                       "') has no mesh");
    const double a = objects[i].material.opacity;
    if (!(a >= 0.0 && a <= 1.0))
      throw InputError("rasterizer: object '" + objects[i].name +
                       "' opacity must be in [0, 1]; got " + std::to_string(a));
  }
  m.light_direction_W = light_direction_W;
  m.objects = std::move(objects);
  m.options = options;
  const int w = camera.width(), h = camera.height();
  m.context = std::make_unique<GlContext>(w, h);

  m.nearest = MakeProgram("", camera, light_direction_W, options.peel_epsilon);
  m.peel = MakeProgram("#define PEEL\n", camera, light_direction_W, options.peel_epsilon);

  // Meshes: interleaved position + normal, uint32 triangles.
  for (const MeshObject& object : m.objects) {
    const Mesh& mesh = *object.mesh;
    std::vector<float> vertices;
    vertices.reserve(mesh.num_vertices() * 6);
    for (std::size_t v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3f& p = mesh.positions()[v];
      const Eigen::Vector3f n =
          v < mesh.normals().size() ? mesh.normals()[v] : Eigen::Vector3f::Zero();
      vertices.insert(vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    }
    std::vector<GLuint> indices;
    indices.reserve(mesh.num_triangles() * 3);
    for (const Eigen::Vector3i& t : mesh.triangles())
      indices.insert(indices.end(), {GLuint(t.x()), GLuint(t.y()), GLuint(t.z())});
    GpuMesh g;
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &g.ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(GLuint)),
                 indices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    g.indices = GLsizei(indices.size());
    g.closed_outward = ClosedOutward(mesh);
    m.meshes.push_back(g);
  }
  glBindVertexArray(0);

  // Framebuffer: premultiplied RGBA, linear depth (two, ping-pong for peeling), z-buffer.
  auto make_texture = [&](GLenum internal, GLenum format) {
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), w, h, 0, format, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return tex;
  };
  m.color_tex = make_texture(GL_RGBA32F, GL_RGBA);
  m.linear_depth_tex[0] = make_texture(GL_R32F, GL_RED);
  m.linear_depth_tex[1] = make_texture(GL_R32F, GL_RED);
  glGenRenderbuffers(1, &m.depth_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, m.depth_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glGenFramebuffers(1, &m.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, m.color_tex, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, m.linear_depth_tex[0],
                         0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth_rb);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("rasterizer: framebuffer incomplete");

  // Fixed state: the whole image as viewport, so the projection is the camera's.
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  // A mirroring camera turns outward triangles clockwise on the screen.
  const Eigen::Matrix4d view = camera.ViewMatrix(), projection = camera.ProjectionMatrix();
  const bool mirrored =
      (projection(0, 0) * projection(1, 1) < 0) != (view.topLeftCorner<3, 3>().determinant() < 0);
  glFrontFace(mirrored ? GL_CW : GL_CCW);
  glCullFace(GL_BACK);
  glEnable(GL_SCISSOR_TEST);
  // One clear fills both colour attachments and the z-buffer: the linear depth gets "none"; the
  // colour's value does not matter, as pixels without a fragment are written as zero.
  glClearColor(kClearDepth, 0, 0, 0);
  glClearDepth(1.0);

  // Storage for the largest rectangle, so that no frame allocates.
  const std::size_t area = std::size_t(w) * std::size_t(h);
  m.scratch_rgba.resize(area * 4);
  m.scratch_depth.resize(area);

  // llvmpipe compiles a shader variant the first time it meets a state, such as the clear of a
  // rectangle smaller than the image (a quad): a frame's worth of milliseconds, done here rather
  // than in the first frame that moves.
  if (w > 1 || h > 1) {
    std::vector<Eigen::Isometry3d> poses;
    for (const MeshObject& o : m.objects) poses.push_back(o.X_WB);
    FragmentLayers warm_up;
    Rasterize(poses, PixelRect{0, 0, 1, 1}, &warm_up);
  }
}

Rasterizer::~Rasterizer() {
  if (!impl_ || !impl_->context) return;
  Impl& m = *impl_;
  m.context->MakeCurrent();
  for (GpuMesh& g : m.meshes) {
    glDeleteVertexArrays(1, &g.vao);
    glDeleteBuffers(1, &g.vbo);
    glDeleteBuffers(1, &g.ebo);
  }
  glDeleteFramebuffers(1, &m.fbo);
  glDeleteRenderbuffers(1, &m.depth_rb);
  glDeleteTextures(1, &m.color_tex);
  glDeleteTextures(2, m.linear_depth_tex);
  glDeleteProgram(m.nearest.id);
  glDeleteProgram(m.peel.id);
}

const Camera& Rasterizer::camera() const { return impl_->camera; }
int Rasterizer::num_objects() const { return int(impl_->objects.size()); }
const MeshObject& Rasterizer::object(int i) const { return impl_->objects.at(i); }

void Rasterizer::SetMaterial(int i, const MeshMaterial& material) {
  if (!(material.opacity >= 0.0 && material.opacity <= 1.0))
    throw InputError("rasterizer: object '" + impl_->objects.at(i).name +
                     "' opacity must be in [0, 1]; got " + std::to_string(material.opacity));
  impl_->objects.at(i).material = material;
}

int Rasterizer::layers_needed() const {
  for (const MeshObject& o : impl_->objects)
    if (o.material.opacity < 1.0) return impl_->options.max_layers;
  return 1;
}

void Rasterizer::Rasterize(std::span<const Eigen::Isometry3d> X_WB, const PixelRect& rect_in,
                           FragmentLayers* out) {
  Impl& m = *impl_;
  SUPERZ_CHECK(X_WB.size() == m.objects.size(), "Rasterize: " + std::to_string(X_WB.size()) +
                                                    " poses for " +
                                                    std::to_string(m.objects.size()) + " objects");
  const int W = m.camera.width(), H = m.camera.height();
  const PixelRect rect = rect_in.Intersect(PixelRect::Full(W, H));
  const int layers = layers_needed();
  const std::size_t area = std::size_t(rect.area());
  out->rect = rect;
  out->layers = 0;
  out->fragments = 0;
  if (out->depth.capacity() < std::size_t(W) * H * std::size_t(layers)) {
    // Every page written once now, so that no later frame faults on its first touch.
    out->depth.reserve(std::size_t(W) * H * std::size_t(layers));
    out->rgba.reserve(std::size_t(W) * H * 4 * std::size_t(layers));
    out->depth.resize(out->depth.capacity());
    out->rgba.resize(out->rgba.capacity());
  }
  out->depth.resize(area * std::size_t(layers));
  out->rgba.resize(area * 4 * std::size_t(layers));
  if (rect.empty()) return;

  m.context->MakeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, W, H);  // the camera's projection spans the whole image
  // Window rows count from the bottom: image row y is window row H - 1 - y.
  const GLint wx = rect.x0, wy = H - rect.y1;
  const GLsizei ww = rect.width(), wh = rect.height();
  glScissor(wx, wy, ww, wh);
  const bool any_wire = [&] {
    for (const MeshObject& o : m.objects)
      if (o.material.wireframe) return true;
    return false;
  }();
  for (int layer = 0; layer < layers; ++layer) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D,
                           m.linear_depth_tex[layer % 2], 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, m.linear_depth_tex[(layer + 1) % 2]);
    const Program& program = layer > 0 ? m.peel : m.nearest;
    glUseProgram(program.id);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    for (std::size_t i = 0; i < m.objects.size(); ++i) {
      const MeshObject& o = m.objects[i];
      // With one layer only the nearest surface counts, which on a closed mesh faces the eye:
      // dropping the back faces halves llvmpipe's triangles and changes no pixel.
      if (layers == 1 && m.meshes[i].closed_outward && !o.material.wireframe)
        glEnable(GL_CULL_FACE);
      else
        glDisable(GL_CULL_FACE);
      const Eigen::Matrix4f model = X_WB[i].matrix().cast<float>();
      glUniformMatrix4fv(program.model, 1, GL_FALSE, model.data());
      const Eigen::Vector3f c = o.material.color;
      glUniform3fv(program.color, 1, c.data());
      glUniform1f(program.opacity, float(o.material.opacity));
      const Shading& s = o.material.shading;
      glUniform4f(program.shading, float(s.ambient), float(s.diffuse), float(s.specular),
                  float(s.shininess));
      if (any_wire) glPolygonMode(GL_FRONT_AND_BACK, o.material.wireframe ? GL_LINE : GL_FILL);
      glBindVertexArray(m.meshes[i].vao);
      glDrawElements(GL_TRIANGLES, m.meshes[i].indices, GL_UNSIGNED_INT, nullptr);
    }
    if (any_wire) glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(wx, wy, ww, wh, GL_RED, GL_FLOAT, m.scratch_depth.data());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(wx, wy, ww, wh, GL_RGBA, GL_FLOAT, m.scratch_rgba.data());
    // Flip rows into image order and mark the empty pixels.
    long covered = 0;
    for (int r = 0; r < wh; ++r) {
      const int y = rect.y1 - 1 - r;
      const float* src_d = &m.scratch_depth[std::size_t(r) * ww];
      const float* src_c = &m.scratch_rgba[std::size_t(r) * ww * 4];
      const std::size_t dst = out->Index(layer, rect.x0, y);
      float* dst_d = &out->depth[dst];
      float* dst_c = &out->rgba[dst * 4];
      for (int x = 0; x < ww; ++x) {
        const bool hit = src_d[x] < 0.5f * kClearDepth;
        covered += hit;
        dst_d[x] = hit ? src_d[x] : FragmentLayers::kNone;
        for (int c = 0; c < 4; ++c) dst_c[4 * x + c] = hit ? src_c[4 * x + c] : 0.0f;
      }
    }
    if (covered == 0) break;
    out->layers = layer + 1;
    out->fragments += covered;
  }
  glBindVertexArray(0);
}

}  // namespace superz
