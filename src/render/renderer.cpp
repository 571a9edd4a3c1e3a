#include "saferl/render.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace saferl {

namespace {

std::string egl_error(const char* what) {
  char text[96];
  std::snprintf(text, sizeof text, "%s failed (EGL error 0x%04x)", what, static_cast<unsigned>(eglGetError()));
  return text;
}

// a display that can be initialised: the default one (a GPU or an X server), else Mesa's
// surfaceless platform (software rendering, no display at all)
EGLDisplay open_display() {
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor) == EGL_TRUE) return display;
  const auto platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform_display != nullptr) {
    display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor) == EGL_TRUE) return display;
  }
  throw std::runtime_error("render: no OpenGL display: " + egl_error("eglInitialize") +
                           " on the default and the surfaceless platform (Mesa's EGL, libegl-mesa0, provides the latter)");
}

// the root of the robot: the first body tree that moves (a child of the world with degrees of
// freedom, not a mocap body); the first body when none does
int robot_root(const mjModel* m) {
  for (int b = 1; b < m->nbody; ++b)
    if (m->body_parentid[b] == 0 && m->body_mocapid[b] < 0 && m->body_dofnum[b] > 0) return b;
  return m->nbody > 1 ? 1 : 0;
}

}  // namespace

struct Renderer::Impl {
  RenderOptions options;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjModel* model = nullptr;  // a copy, with the offscreen buffer sized for the frames
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext gl{};
  int root = 0;
  std::vector<std::uint8_t> rows, frame;

  void make_current() const {
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
      throw std::runtime_error("render: " + egl_error("eglMakeCurrent"));
  }

  ~Impl() {
    if (model != nullptr) {
      if (context != EGL_NO_CONTEXT && eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE)
        mjr_freeContext(&gl);
      mjv_freeScene(&scene);
      mj_deleteModel(model);
    }
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
  }
};

Renderer::Renderer(const Env& env, const RenderOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.options = options;
  const mjModel* m = env.simulation_model();
  const mjData* d = env.simulation_data();
  if (m == nullptr || d == nullptr)
    throw std::invalid_argument("render: " + env.spec().name + " has no MuJoCo simulation to draw");
  if (options.width < 16 || options.height < 16 || options.width > 8192 || options.height > 8192)
    throw std::invalid_argument("render: the frame size must be 16 to 8192 pixels each way, got " +
                                std::to_string(options.width) + " x " + std::to_string(options.height));

  const int camera = options.camera.empty() ? -1 : mj_name2id(m, mjOBJ_CAMERA, options.camera.c_str());
  if (!options.camera.empty() && camera < 0) {
    std::string names;
    for (int c = 0; c < m->ncam; ++c) names += std::string(names.empty() ? "" : ", ") + (m->names + m->name_camadr[c]);
    throw std::invalid_argument("render: " + env.spec().name + " has no camera '" + options.camera + "' (" +
                                (names.empty() ? std::string("its model has no cameras") : "its cameras: " + names) +
                                ")");
  }

  r.display = open_display();
  const EGLint attributes[] = {EGL_RED_SIZE,   8, EGL_GREEN_SIZE,   8,  EGL_BLUE_SIZE,         8,
                               EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE,   24, EGL_STENCIL_SIZE,      8,
                               EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (eglChooseConfig(r.display, attributes, &config, 1, &configs) != EGL_TRUE || configs < 1)
    throw std::runtime_error("render: no OpenGL configuration with 8-bit RGBA and a depth buffer: " +
                             egl_error("eglChooseConfig"));
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) throw std::runtime_error("render: " + egl_error("eglBindAPI"));
  r.context = eglCreateContext(r.display, config, EGL_NO_CONTEXT, nullptr);
  if (r.context == EGL_NO_CONTEXT) throw std::runtime_error("render: " + egl_error("eglCreateContext"));
  r.make_current();

  r.model = mj_copyModel(nullptr, m);
  if (r.model == nullptr) throw std::runtime_error("render: cannot copy the model");
  r.model->vis.global.offwidth = std::max(r.model->vis.global.offwidth, options.width);
  r.model->vis.global.offheight = std::max(r.model->vis.global.offheight, options.height);
  if (m->nlight == 0) {
    // a model without lights of its own gets a brighter headlight than MuJoCo's default
    for (int i = 0; i < 3; ++i) {
      r.model->vis.headlight.ambient[i] = 0.35f;
      r.model->vis.headlight.diffuse[i] = 0.65f;
    }
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.gl);
  mjv_makeScene(r.model, &r.scene, 4000);
  // the overlay's font scaled with the frame: small frames keep their picture
  const int font = options.height < 480 ? mjFONTSCALE_50 : options.height < 960 ? mjFONTSCALE_100 : mjFONTSCALE_150;
  mjr_makeContext(r.model, &r.gl, font);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.gl);
  if (r.gl.currentBuffer != mjFB_OFFSCREEN) throw std::runtime_error("render: the offscreen buffer is not available");

  r.root = robot_root(m);
  // the robot's size: how far its geoms reach from its centre of mass
  double extent = 0.1;
  const mjtNum* com = d->subtree_com + 3 * r.root;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != r.root) continue;
    const mjtNum* p = d->geom_xpos + 3 * g;
    extent = std::max(extent, std::hypot(p[0] - com[0], p[1] - com[1], p[2] - com[2]) + m->geom_rbound[g]);
  }
  if (camera >= 0) {
    r.camera.type = mjCAMERA_FIXED;
    r.camera.fixedcamid = camera;
  } else {
    r.camera.type = mjCAMERA_FREE;
  }
  r.camera.distance = options.distance > 0 ? options.distance : std::max(3.0, 6.0 * extent);
  r.camera.elevation = options.elevation;
  r.camera.azimuth = options.azimuth;
  r.rows.resize(static_cast<std::size_t>(options.width) * options.height * 3);
  r.frame.resize(r.rows.size());
  eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);  // current only while drawing
}

Renderer::~Renderer() = default;

int Renderer::width() const { return impl_->options.width; }
int Renderer::height() const { return impl_->options.height; }

std::array<double, 3> Renderer::lookat() const {
  return {impl_->camera.lookat[0], impl_->camera.lookat[1], impl_->camera.lookat[2]};
}

const std::vector<std::uint8_t>& Renderer::render(const Env& env, const FrameNote* note) {
  Impl& r = *impl_;
  const mjData* d = env.simulation_data();
  const mjModel* m = env.simulation_model();
  if (d == nullptr || m == nullptr || m->nbody != r.model->nbody || m->ngeom != r.model->ngeom)
    throw std::invalid_argument("render: " + env.spec().name + " is not the environment this renderer was made for");
  r.make_current();
  if (r.camera.type == mjCAMERA_FREE)
    for (int i = 0; i < 3; ++i) r.camera.lookat[i] = d->subtree_com[3 * r.root + i];
  // mjv_updateScene reads the data only (its parameter is not const)
  mjv_updateScene(r.model, const_cast<mjData*>(d), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  for (const RenderMarker& marker : env.markers()) {
    if (r.scene.ngeom >= r.scene.maxgeom) break;
    const double c = std::cos(marker.yaw), s = std::sin(marker.yaw);
    const mjtNum rotation[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    const int type = marker.shape == RenderMarker::Shape::box        ? mjGEOM_BOX
                     : marker.shape == RenderMarker::Shape::cylinder ? mjGEOM_CYLINDER
                                                                     : mjGEOM_SPHERE;
    mjv_initGeom(&r.scene.geoms[r.scene.ngeom], type, marker.size.data(), marker.position.data(), rotation,
                 marker.rgba.data());
    r.scene.geoms[r.scene.ngeom].category = mjCAT_DECOR;
    ++r.scene.ngeom;
  }
  const mjrRect viewport = {0, 0, r.options.width, r.options.height};
  mjr_render(viewport, &r.scene, &r.gl);
  if (note != nullptr && r.options.overlay) {
    std::string labels = (note->title.empty() ? env.spec().name : note->title) + "\nepisode\nstep\nreturn",
                values = "\n" + std::to_string(note->episode) +
                                                                              "\n" + std::to_string(note->step) + "\n";
    char number[64];
    std::snprintf(number, sizeof number, "%.2f", note->episode_return);
    values += number;
    const std::vector<std::string>& names = env.spec().cost_names;
    for (Eigen::Index i = 0; i < note->episode_costs.size() && i < static_cast<Eigen::Index>(names.size()); ++i) {
      labels += "\ncost " + names[static_cast<std::size_t>(i)];
      std::snprintf(number, sizeof number, "%.4g%s", note->episode_costs(i),
                    i < note->step_costs.size() && note->step_costs(i) > 0 ? "  (on)" : "");
      values += std::string("\n") + number;
    }
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), &r.gl);
    if (note->step_costs.size() > 0 && note->step_costs.maxCoeff() > 0) {
      // a red frame while the step's cost is on
      const int t = std::max(4, r.options.width / 100), w = r.options.width, h = r.options.height;
      for (const mjrRect edge : {mjrRect{0, 0, w, t}, mjrRect{0, h - t, w, t}, mjrRect{0, 0, t, h}, mjrRect{w - t, 0, t, h}})
        mjr_rectangle(edge, 0.9f, 0.1f, 0.1f, 1.0f);
    }
  }
  mjr_readPixels(r.rows.data(), nullptr, viewport, &r.gl);
  // released again, so that the next frame may come from another thread (Python's, say)
  eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  // OpenGL's rows run bottom to top
  const std::size_t stride = static_cast<std::size_t>(r.options.width) * 3;
  for (int y = 0; y < r.options.height; ++y)
    std::copy_n(r.rows.begin() + static_cast<std::ptrdiff_t>(stride * static_cast<std::size_t>(r.options.height - 1 - y)),
                stride, r.frame.begin() + static_cast<std::ptrdiff_t>(stride * static_cast<std::size_t>(y)));
  return r.frame;
}

FrameRate frame_rate(double dt, double max_fps) {
  if (!(dt > 0) || !(max_fps > 0)) throw std::invalid_argument("frame_rate: dt and max_fps must be > 0");
  const double steps_per_second = 1.0 / dt;
  const int stride = std::max(1, static_cast<int>(std::ceil(steps_per_second / max_fps - 1e-9)));
  return {steps_per_second / stride, stride};
}

}  // namespace saferl
