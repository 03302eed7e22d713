#include "viewer/viewer.h"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace curious::viewer {
namespace {

constexpr double kRadPerDeg = mjPI / 180.0;
constexpr double kFrameInterval_s = 1.0 / 30.0;
constexpr int kMaxSceneGeoms = 2000;
// The ghost: the robot's moving geoms again, green (unlike the shipped robots) and mostly
// transparent.
constexpr float kGhostRgba[4] = {0.3f, 0.95f, 0.35f, 0.3f};
// Software OpenGL (Mesa under Xvfb) may take tens of milliseconds a frame: frames are
// spaced so that drawing takes at most a quarter of the wall time, and the run goes on
// faster than real time.
constexpr double kMaxDrawingShare = 0.25;
// Events (a close, the mouse) are read this often, however far apart frames are: on a
// loaded machine a software-rendered frame can take seconds, and frames then come tens of
// seconds apart, and a closed window would be noticed only at the next one.
constexpr double kEventInterval_s = 0.1;
// A body whose envelope touches something, in a colour of its own.
constexpr float kTouchingRgba[4] = {1.0f, 0.85f, 0.0f, 1.0f};  // yellow, unlike the shipped robots

std::string g_glfw_error;
void on_glfw_error(int, const char* description) { g_glfw_error = description; }

bool set_in_environment(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && value[0] != '\0';
}

}  // namespace

void require_display() {
  if (!set_in_environment("DISPLAY") && !set_in_environment("WAYLAND_DISPLAY")) {
    throw std::runtime_error(
        "the viewer needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set (xvfb-run "
        "gives one)");
  }
}

struct Viewer::State {
  GLFWwindow* window = nullptr;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjData* ghost = nullptr;
  mjvCamera camera;
  mjvOption option;
  mjvScene scene;
  mjrContext context;
  bool scene_made = false, context_made = false;
  std::vector<int> joint_qpos;  // qpos address of each robot joint
  std::vector<bool> geom_moves;
  bool closed = false;
  std::chrono::steady_clock::time_point last_frame{};
  std::chrono::steady_clock::time_point last_events{};
  double frame_interval_s = kFrameInterval_s;
  // The mouse, as MuJoCo's sample viewer tracks it.
  bool left = false, right = false, middle = false;
  double last_x = 0.0, last_y = 0.0;

  void mouse_move(double x, double y) {
    const double dx = x - last_x, dy = y - last_y;
    last_x = x;
    last_y = y;
    if (!left && !right && !middle) return;
    int width = 0, height = 0;
    glfwGetWindowSize(window, &width, &height);
    const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                       glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    mjtMouse action = mjMOUSE_ZOOM;
    if (right)
      action = shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V;
    else if (left)
      action = shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V;
    mjv_moveCamera(model, action, dx / std::max(1, height), dy / std::max(1, height), &scene,
                   &camera);
  }

  void draw(const std::vector<std::pair<std::string, std::string>>& touching,
            const FrameInfo& info) {
    glfwMakeContextCurrent(window);
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
    // Bodies that touch: every geom of theirs coloured.
    std::vector<bool> body_touches(static_cast<std::size_t>(model->nbody), false);
    for (const auto& [a, b] : touching) {
      for (const std::string* name : {&a, &b}) {
        const int body = mj_name2id(model, mjOBJ_BODY, name->c_str());
        if (body >= 0) body_touches[static_cast<std::size_t>(body)] = true;
      }
    }
    for (int i = 0; i < scene.ngeom; ++i) {
      mjvGeom& geom = scene.geoms[i];
      if (geom.objtype == mjOBJ_GEOM && body_touches[model->geom_bodyid[geom.objid]]) {
        std::copy(std::begin(kTouchingRgba), std::end(kTouchingRgba), geom.rgba);
      }
    }
    // Ghosts: the robot again with each part's joints at its attractor.
    if (!info.ghosts.empty()) {
      mj_copyData(ghost, model, data);
      for (const Ghost& g : info.ghosts) {
        for (std::size_t k = 0; k < g.joints.size() && k < g.attractor_deg.size(); ++k) {
          ghost->qpos[joint_qpos[static_cast<std::size_t>(g.joints[k])]] =
              g.attractor_deg[k] * kRadPerDeg;
        }
      }
      mj_kinematics(model, ghost);
      const int before = scene.ngeom;
      mjv_addGeoms(model, ghost, &option, nullptr, mjCAT_DYNAMIC, &scene);
      int kept = before;
      for (int i = before; i < scene.ngeom; ++i) {
        mjvGeom geom = scene.geoms[i];
        if (geom.objtype != mjOBJ_GEOM || !geom_moves[geom.objid]) continue;
        // Only what the attractor would move: a geom where the robot already is would
        // only tint it.
        const mjtNum* at = ghost->geom_xpos + 3 * geom.objid;
        const mjtNum* now = data->geom_xpos + 3 * geom.objid;
        const mjtNum apart =
            std::abs(at[0] - now[0]) + std::abs(at[1] - now[1]) + std::abs(at[2] - now[2]);
        if (apart < 2e-3) continue;
        std::copy(std::begin(kGhostRgba), std::end(kGhostRgba), geom.rgba);
        geom.segid = -1;
        scene.geoms[kept++] = geom;
      }
      scene.ngeom = kept;
    }
    mjrRect viewport = {0, 0, 0, 0};
    glfwGetFramebufferSize(window, &viewport.width, &viewport.height);
    mjr_render(viewport, &scene, &context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, info.labels.c_str(), info.values.c_str(),
                &context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport,
                "left drag: orbit   right drag: pan   wheel: zoom   close: stop the run", nullptr,
                &context);
    glfwSwapBuffers(window);
  }

  ~State() {
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (window != nullptr) glfwDestroyWindow(window);
    glfwTerminate();
    if (ghost != nullptr) mj_deleteData(ghost);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

Viewer::Viewer(const robot::MjcfSource& source, const std::vector<std::string>& joint_names,
               const std::optional<experiments::CameraView>& view, const std::string& title)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.model = robot::load_mjcf(source).release();
  s.data = mj_makeData(s.model);
  s.ghost = mj_makeData(s.model);
  for (const std::string& name : joint_names) {
    const int joint = mj_name2id(s.model, mjOBJ_JOINT, name.c_str());
    if (joint < 0) throw std::runtime_error("viewer: joint '" + name + "' is not in the model");
    s.joint_qpos.push_back(s.model->jnt_qposadr[joint]);
  }
  // As the offscreen renderer lights it: MuJoCo's default headlight leaves the robot nearly
  // black where the scene has no light of its own.
  const bool scene_has_lights = s.model->nlight > 0;
  for (int c = 0; c < 3; ++c) {
    s.model->vis.headlight.ambient[c] = scene_has_lights ? 0.25f : 0.35f;
    s.model->vis.headlight.diffuse[c] = scene_has_lights ? 0.6f : 0.75f;
  }
  s.geom_moves.resize(static_cast<std::size_t>(s.model->ngeom));
  for (int g = 0; g < s.model->ngeom; ++g) {
    s.geom_moves[static_cast<std::size_t>(g)] = s.model->body_weldid[s.model->geom_bodyid[g]] != 0;
  }

  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) {
    throw std::runtime_error("the viewer cannot open the display (" + g_glfw_error + ")");
  }
  glfwWindowHint(GLFW_SAMPLES, 4);
  s.window = glfwCreateWindow(1280, 800, title.c_str(), nullptr, nullptr);
  if (s.window == nullptr) {
    throw std::runtime_error("the viewer cannot open a window (" + g_glfw_error + ")");
  }
  glfwMakeContextCurrent(s.window);
  glfwSwapInterval(0);  // the run's loop must not wait for the screen's refresh

  mjv_defaultCamera(&s.camera);
  mjv_defaultOption(&s.option);
  std::fill(std::begin(s.option.sitegroup), std::end(s.option.sitegroup), 0);
  if (view) {
    for (int k = 0; k < 3; ++k) s.camera.lookat[k] = view->lookat_m[static_cast<std::size_t>(k)];
    s.camera.distance = view->distance_m;
    s.camera.azimuth = view->azimuth_deg;
    s.camera.elevation = view->elevation_deg;
  } else {
    for (int k = 0; k < 3; ++k) s.camera.lookat[k] = s.model->stat.center[k];
    s.camera.distance = 2.0 * s.model->stat.extent;
    s.camera.azimuth = -40.0;
    s.camera.elevation = -22.0;
  }
  mjv_defaultScene(&s.scene);
  mjv_makeScene(s.model, &s.scene, kMaxSceneGeoms);
  s.scene_made = true;
  mjr_defaultContext(&s.context);
  mjr_makeContext(s.model, &s.context, mjFONTSCALE_150);
  s.context_made = true;

  glfwSetWindowUserPointer(s.window, &s);
  glfwSetCursorPosCallback(s.window, [](GLFWwindow* w, double x, double y) {
    static_cast<State*>(glfwGetWindowUserPointer(w))->mouse_move(x, y);
  });
  glfwSetMouseButtonCallback(s.window, [](GLFWwindow* w, int, int, int) {
    State& st = *static_cast<State*>(glfwGetWindowUserPointer(w));
    st.left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    st.right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    st.middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    glfwGetCursorPos(w, &st.last_x, &st.last_y);
  });
  glfwSetScrollCallback(s.window, [](GLFWwindow* w, double, double dy) {
    State& st = *static_cast<State*>(glfwGetWindowUserPointer(w));
    // The wheel forward (dy > 0) zooms in, as in MuJoCo's viewer.
    mjv_moveCamera(st.model, mjMOUSE_ZOOM, 0.0, 0.05 * dy, &st.scene, &st.camera);
  });
}

Viewer::~Viewer() = default;

bool Viewer::closed() const { return state_->closed; }

bool Viewer::update(std::span<const double> q_deg,
                    const std::vector<std::pair<std::string, std::string>>& touching,
                    const FrameInfo& info) {
  State& s = *state_;
  if (s.closed) return false;
  const auto now = std::chrono::steady_clock::now();
  const auto since = [&](std::chrono::steady_clock::time_point then) {
    return std::chrono::duration<double>(now - then).count();
  };
  const bool frame_due = since(s.last_frame) >= s.frame_interval_s;
  if (!frame_due && since(s.last_events) < kEventInterval_s) return true;
  s.last_events = now;
  glfwPollEvents();
  if (glfwWindowShouldClose(s.window)) {
    s.closed = true;
    glfwHideWindow(s.window);
    return false;
  }
  if (!frame_due) return true;
  s.last_frame = now;
  for (std::size_t j = 0; j < q_deg.size() && j < s.joint_qpos.size(); ++j) {
    s.data->qpos[s.joint_qpos[j]] = q_deg[j] * kRadPerDeg;
  }
  mj_kinematics(s.model, s.data);
  s.draw(touching, info);
  const double drawing_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - now).count();
  s.frame_interval_s = std::max(kFrameInterval_s, drawing_s / kMaxDrawingShare);
  return true;
}

}  // namespace curious::viewer
