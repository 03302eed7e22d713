#include "render/renderer.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "render/geom_extent.h"
#include "render/stand.h"
#include "robot/mjcf.h"

namespace curious::render {
namespace {

constexpr double kRadPerDeg = mjPI / 180.0;
constexpr int kMaxBufferSize = 4096;
constexpr int kMaxSupersampling = 4;
// Room for the robot's 18 geoms, a table and whatever a scene file adds.
constexpr int kMaxSceneGeoms = 1000;
// What OpenGL leaves in the depth buffer where nothing was drawn.
constexpr float kClearedDepth = 1.0f;

void check_camera(const Camera& camera) {
  for (const double value :
       {camera.lookat_m[0], camera.lookat_m[1], camera.lookat_m[2], camera.distance_m,
        camera.azimuth_deg, camera.elevation_deg, camera.fovy_deg}) {
    if (!std::isfinite(value)) throw std::invalid_argument("camera has a non-finite parameter");
  }
  if (!(camera.distance_m > 0.0) || !(camera.fovy_deg > 0.0 && camera.fovy_deg < 180.0)) {
    throw std::invalid_argument("camera distance must be > 0 and fovy within (0, 180) deg");
  }
}

bool same_camera(const Camera& a, const Camera& b) {
  return a.lookat_m == b.lookat_m && a.distance_m == b.distance_m &&
         a.azimuth_deg == b.azimuth_deg && a.elevation_deg == b.elevation_deg &&
         a.fovy_deg == b.fovy_deg;
}

mjModel* load_model(const robot::MjcfSource& model) { return robot::load_mjcf(model).release(); }

// Hinge joints with names, and their ids.
void list_hinge_joints(const mjModel* model, std::vector<std::string>& names,
                       std::vector<int>& ids) {
  for (int j = 0; j < model->njnt; ++j) {
    const char* name = mj_id2name(model, mjOBJ_JOINT, j);
    if (model->jnt_type[j] == mjJNT_HINGE && name != nullptr) {
      names.emplace_back(name);
      ids.push_back(j);
    }
  }
}

// The longest line of `text` in the context's normal font, in pixels.
int text_width(const mjrContext& context, const std::string& text) {
  int widest = 0, width = 0;
  for (const char c : text) {
    if (c == '\n') {
      widest = std::max(widest, width);
      width = 0;
    } else if (c > 0) {
      width += context.charWidth[static_cast<int>(c)];
    }
  }
  return std::max(widest, width);
}

// Where mjr_overlay puts a two-column caption at the top left, with a margin around it.
mjrRect caption_box(const mjrContext& context, const std::string& labels, const std::string& values,
                    const mjrRect& viewport) {
  const int lines = 1 + static_cast<int>(std::max(std::count(labels.begin(), labels.end(), '\n'),
                                                  std::count(values.begin(), values.end(), '\n')));
  const int h = context.charHeight;
  const int width = text_width(context, labels) + text_width(context, values) + 2 * h;
  const int height = lines * h + h / 2 + h / 4;
  return {viewport.left, viewport.bottom + viewport.height - height,
          std::min(width, viewport.width), height};
}

Image blank_image(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.assign(3 * image.pixel_count(), 0);
  return image;
}

}  // namespace

struct Renderer::State {
  std::string model_path;
  int width = 0;  // of the pictures handed out
  int height = 0;
  int supersampling = 1;
  int buffer_width = 0;  // of the buffer drawn into
  int buffer_height = 0;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  // OSMesa wants a client buffer to make a context current, although MuJoCo draws into
  // its own framebuffer object of offwidth x offheight.
  std::vector<unsigned char> osmesa_buffer;
  OSMesaContext gl = nullptr;
  bool mjr_made = false;
  mjrContext context;
  bool scene_made = false;
  mjvScene scene;
  mjvOption option;
  std::vector<std::string> joint_names;
  std::vector<int> joint_ids;  // parallel to joint_names
  RenderStyle style;
  Bounds style_bounds;
  Stand stand;  // drawn when style.stand
  // Geoms on bodies that joints move: what "the robot" is.
  std::vector<bool> geom_moves;

  // The last drawing, at buffer size, rows bottom-up as OpenGL reads them.
  std::vector<unsigned char> drawn_rgb;
  // The same with a caption over it, when it has one: where the two differ the caption
  // is drawn, also over the background, whose depth the caption leaves cleared.
  std::vector<unsigned char> captioned_rgb;
  std::vector<float> drawn_depth;
  // Depth of the scene without the robot for `static_camera`: where a pose's depth is
  // nearer, the robot is in front of everything else.
  bool has_static_depth = false;
  Camera static_camera;
  std::vector<float> static_depth;

  void make_current() {
    if (!OSMesaMakeCurrent(gl, osmesa_buffer.data(), GL_UNSIGNED_BYTE, buffer_width,
                           buffer_height)) {
      throw std::runtime_error("cannot make the OSMesa context current");
    }
  }

  // Draws the scene for the current mj_forward'ed data into drawn_rgb and drawn_depth, and
  // with a caption into captioned_rgb (else it is emptied).
  void draw(const Camera& camera, bool with_robot, const std::string* labels = nullptr,
            const std::string* values = nullptr, bool shadows = true) {
    mjvCamera view;
    mjv_defaultCamera(&view);
    view.type = mjCAMERA_FREE;
    for (int i = 0; i < 3; ++i) view.lookat[i] = camera.lookat_m[i];
    view.distance = camera.distance_m;
    view.azimuth = camera.azimuth_deg;
    view.elevation = camera.elevation_deg;
    model->vis.global.fovy = static_cast<float>(camera.fovy_deg);

    make_current();
    mjv_updateScene(model, data, &option, nullptr, &view, mjCAT_ALL, &scene);
    if (style.stand) add_stand();
    if (style.floor && !style.transparent) add_floor_and_lights(shadows, camera.elevation_deg);
    if (!with_robot) {
      int kept = 0;
      for (int i = 0; i < scene.ngeom; ++i) {
        const mjvGeom& geom = scene.geoms[i];
        if (!(geom.objtype == mjOBJ_GEOM && geom_moves[geom.objid])) scene.geoms[kept++] = geom;
      }
      scene.ngeom = kept;
    }
    const mjrRect viewport = {0, 0, buffer_width, buffer_height};
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    mjr_render(viewport, &scene, &context);
    mjr_readPixels(drawn_rgb.data(), drawn_depth.data(), viewport, &context);
    captioned_rgb.clear();
    if (labels != nullptr) {
      // MuJoCo's caption is white, and its own shade is lost over a cleared background:
      // a dark box of our own behind it keeps it readable over the light one.
      const mjrRect box = caption_box(context, *labels, *values, viewport);
      mjr_rectangle(box, 0.12f, 0.12f, 0.14f, 0.78f);
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels->c_str(), values->c_str(),
                  &context);
      captioned_rgb.resize(drawn_rgb.size());
      mjr_readPixels(captioned_rgb.data(), nullptr, viewport, &context);
    }
  }

  // The pedestal and legs (stand.h), as static geoms of no model object: the picture
  // without the robot keeps them, and no robot pixel is taken for them.
  void add_stand() {
    const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (const StandPiece& piece : stand.pieces) {
      if (scene.ngeom >= scene.maxgeom) return;
      mjvGeom& geom = scene.geoms[scene.ngeom++];
      const bool cylinder = piece.shape == StandPiece::Shape::kCylinder;
      // mjv_initGeom reads a cylinder's size as (radius, half height), a box's as half sizes.
      const mjtNum size[3] = {piece.half_m[0], cylinder ? piece.half_m[2] : piece.half_m[1],
                              piece.half_m[2]};
      const mjtNum center[3] = {piece.center_m[0], piece.center_m[1], piece.center_m[2]};
      mjv_initGeom(&geom, cylinder ? mjGEOM_CYLINDER : mjGEOM_BOX, size, center, identity,
                   piece.rgba.data());
      geom.category = mjCAT_STATIC;
      geom.objtype = mjOBJ_UNKNOWN;
      geom.objid = -1;
    }
  }

  // The floor: a plane just under the workspace, wide enough to fill any view's ground,
  // and the shadow lights above the workspace's front, a little apart from each other so
  // that their shadows' edges blend into a penumbra.
  void add_floor_and_lights(bool shadows, double elevation_deg) {
    const Bounds& b = style_bounds;
    // A scene with lights of its own (the table's) is lit enough already: ours add half.
    const float share = model->nlight > 0 ? 0.5f : 1.0f;
    // Looking down, the headlight and the scene's top lights fall square on the floor and
    // the table top and wash them out: dimmed by as much as the camera looks down.
    const float down = static_cast<float>(std::abs(std::sin(elevation_deg * kRadPerDeg)));
    for (int i = 0; i < scene.nlight; ++i) {
      for (int k = 0; k < 3; ++k) {
        scene.lights[i].diffuse[k] *= 1.0f - 0.55f * down;
        scene.lights[i].specular[k] *= 1.0f - 0.9f * down;
      }
    }
    const double size = 3.0 * std::max({b.upper[0] - b.lower[0], b.upper[1] - b.lower[1],
                                        b.upper[2] - b.lower[2], 0.5});
    const mjtNum center[3] = {0.5 * (b.lower[0] + b.upper[0]), 0.5 * (b.lower[1] + b.upper[1]),
                              b.lower[2] - 1e-3};
    if (scene.ngeom < scene.maxgeom) {
      mjvGeom& floor = scene.geoms[scene.ngeom++];
      const mjtNum half[3] = {size, size, 0.05};
      const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      // Light grey once lit by the headlight and the shadow lights together.
      const float rgba[4] = {0.56f, 0.56f, 0.55f, 1.0f};
      mjv_initGeom(&floor, mjGEOM_PLANE, half, center, identity, rgba);
      floor.category = mjCAT_STATIC;
      floor.objtype = mjOBJ_UNKNOWN;
      floor.objid = -1;
      floor.reflectance = 0.0f;
      floor.shininess = 0.0f;
      floor.specular = 0.0f;
      // Seen at a grazing angle the headlight hardly lights the floor, from above it lights
      // it fully: light of its own, as much as the headlight leaves out, keeps it about the
      // same light grey from the front as from above.
      floor.emission =
          share * static_cast<float>(0.45 * (1.0 - std::abs(std::sin(elevation_deg * kRadPerDeg))));
    }
    const int lights = std::clamp(style.shadow_lights, 1, 8);
    const double height = 3.0 * std::max(b.upper[2] - b.lower[2], 0.5);
    for (int i = 0; i < lights && scene.nlight < mjMAXLIGHT; ++i) {
      mjvLight& light = scene.lights[scene.nlight++];
      light = mjvLight{};
      const double angle = 2.0 * mjPI * i / lights;
      const double spread = 0.025 * height;  // the lights' circle: the penumbra's width
      light.pos[0] = static_cast<float>(center[0] + spread * std::cos(angle) - 0.3 * height);
      light.pos[1] = static_cast<float>(center[1] + spread * std::sin(angle) + 0.2 * height);
      light.pos[2] = static_cast<float>(b.upper[2] + height);
      float dir[3] = {static_cast<float>(center[0]) - light.pos[0],
                      static_cast<float>(center[1]) - light.pos[1],
                      static_cast<float>(center[2]) - light.pos[2]};
      const float norm = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (int k = 0; k < 3; ++k) light.dir[k] = dir[k] / norm;
      light.directional = 1;
      light.castshadow = shadows ? 1 : 0;
      light.headlight = 0;
      for (int k = 0; k < 3; ++k) {
        light.diffuse[k] = share * 0.5f / static_cast<float>(lights);
        light.specular[k] = share * 0.1f / static_cast<float>(lights);
        light.ambient[k] = 0.0f;
      }
      light.attenuation[0] = 1.0f;
      light.cutoff = 90.0f;
      light.exponent = 0.0f;
    }
  }

  void ensure_static_depth(const Camera& camera) {
    if (has_static_depth && same_camera(camera, static_camera)) return;
    draw(camera, false, nullptr, nullptr, false);
    static_depth = drawn_depth;
    static_camera = camera;
    has_static_depth = true;
  }

  // Averages the last drawing down to picture size, top row first, with the background
  // colour where nothing was drawn. With `frame`, also the robot's coverage and colour.
  void downsample(Image& image, Frame* frame) const {
    image = blank_image(width, height);
    if (style.transparent) image.alpha.assign(image.pixel_count(), 0);
    if (frame != nullptr) {
      frame->robot_coverage.assign(image.pixel_count(), 0.0f);
      frame->robot_rgb = blank_image(width, height);
    }
    const int n = supersampling;
    const float samples = static_cast<float>(n * n);
    for (int row = 0; row < height; ++row) {
      for (int col = 0; col < width; ++col) {
        float all[3] = {0, 0, 0};
        float robot[3] = {0, 0, 0};
        int robot_samples = 0;
        int drawn_samples = 0;
        for (int k = 0; k < n; ++k) {
          const std::size_t drawn_row = static_cast<std::size_t>(buffer_height - 1 - (row * n + k));
          for (int j = 0; j < n; ++j) {
            const std::size_t sample = drawn_row * static_cast<std::size_t>(buffer_width) +
                                       static_cast<std::size_t>(col * n + j);
            const bool captioned = !captioned_rgb.empty() &&
                                   (captioned_rgb[3 * sample] != drawn_rgb[3 * sample] ||
                                    captioned_rgb[3 * sample + 1] != drawn_rgb[3 * sample + 1] ||
                                    captioned_rgb[3 * sample + 2] != drawn_rgb[3 * sample + 2]);
            const bool empty = drawn_depth[sample] >= kClearedDepth && !captioned;
            const bool is_robot = frame != nullptr && drawn_depth[sample] < static_depth[sample];
            const unsigned char* drawn = captioned ? captioned_rgb.data() : drawn_rgb.data();
            for (int c = 0; c < 3; ++c) {
              const float value = empty ? kBackgroundRgb[c] : drawn[3 * sample + c];
              all[c] += value;
              if (is_robot) robot[c] += value;
            }
            robot_samples += is_robot ? 1 : 0;
            drawn_samples += empty ? 0 : 1;
          }
        }
        const std::size_t pixel = static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                                  static_cast<std::size_t>(col);
        for (int c = 0; c < 3; ++c) {
          image.rgb[3 * pixel + c] = static_cast<std::uint8_t>(std::lround(all[c] / samples));
        }
        if (!image.alpha.empty() && drawn_samples > 0) {
          // Transparent: the colour of what was drawn alone, its coverage as the opacity.
          const float covered = static_cast<float>(drawn_samples);
          for (int c = 0; c < 3; ++c) {
            const float background = kBackgroundRgb[c] * (samples - covered);
            image.rgb[3 * pixel + c] = static_cast<std::uint8_t>(
                std::lround(std::clamp((all[c] - background) / covered, 0.0f, 255.0f)));
          }
          image.alpha[pixel] = static_cast<std::uint8_t>(std::lround(255.0f * covered / samples));
        }
        if (frame != nullptr && robot_samples > 0) {
          frame->robot_coverage[pixel] = static_cast<float>(robot_samples) / samples;
          for (int c = 0; c < 3; ++c) {
            frame->robot_rgb.rgb[3 * pixel + c] = static_cast<std::uint8_t>(
                std::lround(robot[c] / static_cast<float>(robot_samples)));
          }
        }
      }
    }
  }

  ~State() {
    // MuJoCo frees GL objects, so its context must be current while it does.
    if (gl != nullptr && mjr_made) {
      if (OSMesaMakeCurrent(gl, osmesa_buffer.data(), GL_UNSIGNED_BYTE, buffer_width,
                            buffer_height)) {
        mjr_freeContext(&context);
      }
    }
    if (gl != nullptr) OSMesaDestroyContext(gl);
    if (scene_made) mjv_freeScene(&scene);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }
};

Renderer::Renderer(const robot::MjcfSource& model, int width, int height, int supersampling)
    : state_(std::make_unique<State>()) {
  if (supersampling < 1 || supersampling > kMaxSupersampling) {
    throw std::invalid_argument("supersampling " + std::to_string(supersampling) +
                                " is outside 1.." + std::to_string(kMaxSupersampling));
  }
  if (width < 1 || height < 1 || width * supersampling > kMaxBufferSize ||
      height * supersampling > kMaxBufferSize) {
    throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " times supersampling " +
                                std::to_string(supersampling) + " is outside 1..4096");
  }
  State& s = *state_;
  s.model_path = model.path;
  s.width = width;
  s.height = height;
  s.supersampling = supersampling;
  s.buffer_width = width * supersampling;
  s.buffer_height = height * supersampling;
  s.model = load_model(model);
  s.data = mj_makeData(s.model);
  list_hinge_joints(s.model, s.joint_names, s.joint_ids);
  s.geom_moves.resize(s.model->ngeom);
  for (int g = 0; g < s.model->ngeom; ++g) {
    // weldid 0: the body is welded to the world, so no joint moves it.
    s.geom_moves[g] = s.model->body_weldid[s.model->geom_bodyid[g]] != 0;
  }

  // The offscreen framebuffer takes its size from the model; this copy is ours to change.
  s.model->vis.global.offwidth = s.buffer_width;
  s.model->vis.global.offheight = s.buffer_height;
  // Supersampling anti-aliases; multisampling would blend edges with MuJoCo's black clear
  // colour before the background colour replaces it.
  s.model->vis.quality.offsamples = 0;
  // MuJoCo's default headlight (ambient 0.1, diffuse 0.4) leaves the robot nearly black
  // where the scene has no light of its own, and dull under the table's top light.
  const bool scene_has_lights = s.model->nlight > 0;
  for (int c = 0; c < 3; ++c) {
    s.model->vis.headlight.ambient[c] = scene_has_lights ? 0.25f : 0.35f;
    s.model->vis.headlight.diffuse[c] = scene_has_lights ? 0.6f : 0.75f;
  }

  const std::size_t samples =
      static_cast<std::size_t>(s.buffer_width) * static_cast<std::size_t>(s.buffer_height);
  s.osmesa_buffer.resize(4 * samples);
  s.drawn_rgb.resize(3 * samples);
  s.drawn_depth.resize(samples);
  s.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (s.gl == nullptr) throw std::runtime_error("cannot create an OSMesa context");
  s.make_current();

  mjr_defaultContext(&s.context);
  // The caption's font scales with the drawing, so that it keeps its size in the picture.
  const int font_scale = std::min(
      300, 50 * static_cast<int>(std::lround(2.0 * supersampling * std::max(1.0, height / 600.0))));
  mjr_makeContext(s.model, &s.context, font_scale);
  s.mjr_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  if (s.context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("OpenGL offers no offscreen framebuffer");
  }
  if (s.context.offWidth != s.buffer_width || s.context.offHeight != s.buffer_height) {
    throw std::runtime_error("offscreen framebuffer is " + std::to_string(s.context.offWidth) +
                             "x" + std::to_string(s.context.offHeight) + ", not the requested " +
                             std::to_string(s.buffer_width) + "x" +
                             std::to_string(s.buffer_height));
  }

  mjv_defaultScene(&s.scene);
  mjv_makeScene(s.model, &s.scene, kMaxSceneGeoms);
  s.scene_made = true;
  mjv_defaultOption(&s.option);
  // Sites mark frames for the controllers (the hand's DH frame); a figure shows bodies.
  std::fill(std::begin(s.option.sitegroup), std::end(s.option.sitegroup), 0);
}

Camera Renderer::framing() const {
  const mjModel* m = state_->model;
  Camera camera;
  for (int k = 0; k < 3; ++k) camera.lookat_m[k] = m->stat.center[k];
  // stat.extent is about the model's size; twice it keeps all of it in a 45-degree view.
  camera.distance_m = 2.0 * m->stat.extent;
  return camera;
}

Bounds Renderer::workspace(const std::vector<JointPose>& poses_deg) {
  State& s = *state_;
  const mjModel* m = s.model;
  Bounds bounds;
  bool any = false;
  auto include = [&](const mjtNum* center, const mjtNum* rotation, const mjtNum* half) {
    for (int corner = 0; corner < 8; ++corner) {
      std::array<double, 3> point;
      for (int k = 0; k < 3; ++k) {
        point[k] = center[k];
        for (int j = 0; j < 3; ++j) {
          point[k] += rotation[3 * k + j] * ((corner >> j) & 1 ? half[j] : -half[j]);
        }
      }
      bounds.corners.push_back(point);
    }
    for (int k = 0; k < 3; ++k) {
      // The extent along world axis k of a box with these half sizes and this rotation.
      const double reach = std::abs(rotation[3 * k]) * half[0] +
                           std::abs(rotation[3 * k + 1]) * half[1] +
                           std::abs(rotation[3 * k + 2]) * half[2];
      const double lo = center[k] - reach, hi = center[k] + reach;
      bounds.lower[k] = any ? std::min(bounds.lower[k], lo) : lo;
      bounds.upper[k] = any ? std::max(bounds.upper[k], hi) : hi;
    }
    any = true;
  };
  auto include_geoms = [&](bool moving) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (s.geom_moves[g] != moving || m->geom_type[g] == mjGEOM_PLANE) continue;
      if (m->geom_rgba[4 * g + 3] == 0.0f) continue;  // invisible: not in the picture
      const std::array<mjtNum, 3> half = geom_half_extents(m, g);
      include(s.data->geom_xpos + 3 * g, s.data->geom_xmat + 9 * g, half.data());
    }
  };
  mj_resetData(s.model, s.data);
  mj_kinematics(s.model, s.data);
  include_geoms(false);
  for (const JointPose& pose : poses_deg) {
    set_pose(pose, Camera{});
    include_geoms(true);
  }
  if (!any) {
    for (int k = 0; k < 3; ++k) {
      bounds.lower[k] = m->stat.center[k] - m->stat.extent;
      bounds.upper[k] = m->stat.center[k] + m->stat.extent;
    }
  }
  return bounds;
}

Camera Renderer::fit(const Bounds& bounds, double azimuth_deg, double elevation_deg,
                     double fovy_deg) const {
  Camera camera;
  camera.azimuth_deg = azimuth_deg;
  camera.elevation_deg = std::clamp(elevation_deg, -89.0, 89.0);
  camera.fovy_deg = fovy_deg;
  const double az = azimuth_deg * kRadPerDeg, el = camera.elevation_deg * kRadPerDeg;
  // MuJoCo's free camera looks along f from lookat - distance * f, its up in the plane of f
  // and z.
  const double f[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  double r[3] = {f[1], -f[0], 0.0};
  const double rn = std::hypot(r[0], r[1]);
  for (double& v : r) v /= rn;
  const double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
                       r[0] * f[1] - r[1] * f[0]};
  const double tan_y = std::tan(0.5 * fovy_deg * kRadPerDeg);
  const double tan_x = tan_y * state_->width / state_->height;
  std::array<double, 3> center;
  for (int k = 0; k < 3; ++k) center[k] = 0.5 * (bounds.lower[k] + bounds.upper[k]);
  // The corners in the camera's frame, then the distance at which every corner is within
  // the frame; then the lookat moved so that the corners' picture is centred, twice, as
  // moving it changes what fits.
  constexpr double kMargin = 1.06;
  double distance = 0.0;
  for (int pass = 0; pass < 4; ++pass) {
    double needed = 0.0;
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    std::vector<std::array<double, 3>> box;
    if (bounds.corners.empty()) {
      for (int corner = 0; corner < 8; ++corner) {
        std::array<double, 3> point;
        for (int k = 0; k < 3; ++k)
          point[k] = (corner >> k) & 1 ? bounds.upper[k] : bounds.lower[k];
        box.push_back(point);
      }
    }
    for (const auto& point : bounds.corners.empty() ? box : bounds.corners) {
      double p[3];
      for (int k = 0; k < 3; ++k) p[k] = point[k] - center[k];
      const double x = p[0] * r[0] + p[1] * r[1] + p[2] * r[2];
      const double y = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
      const double z = p[0] * f[0] + p[1] * f[1] + p[2] * f[2];
      needed =
          std::max({needed, kMargin * std::abs(x) / tan_x - z, kMargin * std::abs(y) / tan_y - z});
      if (distance > 0.0) {
        const double depth = distance + z;
        lo_x = std::min(lo_x, x / depth);
        hi_x = std::max(hi_x, x / depth);
        lo_y = std::min(lo_y, y / depth);
        hi_y = std::max(hi_y, y / depth);
      }
    }
    if (distance > 0.0) {
      const double shift_x = 0.5 * (lo_x + hi_x) * distance;
      const double shift_y = 0.5 * (lo_y + hi_y) * distance;
      for (int k = 0; k < 3; ++k) center[k] += shift_x * r[k] + shift_y * u[k];
    }
    distance = std::max(needed, 1e-3);
  }
  camera.lookat_m = center;
  camera.distance_m = distance;
  return camera;
}

Bounds Renderer::set_style(const RenderStyle& style, const Bounds& bounds) {
  State& s = *state_;
  s.style = style;
  s.style_bounds = bounds;
  s.has_static_depth = false;
  s.stand = Stand{};
  if (style.stand) {
    mj_resetData(s.model, s.data);
    mj_kinematics(s.model, s.data);
    s.stand = derive_stand(s.model, s.data, bounds.lower[2]);
    // The floor goes under the stand, and a camera fitted to these bounds shows it whole.
    Bounds& b = s.style_bounds;
    for (const StandPiece& piece : s.stand.pieces) {
      for (int corner = 0; corner < 8; ++corner) {
        std::array<double, 3> point;
        for (int k = 0; k < 3; ++k) {
          point[k] = piece.center_m[k] + ((corner >> k) & 1 ? piece.half_m[k] : -piece.half_m[k]);
          b.lower[k] = std::min(b.lower[k], point[k]);
          b.upper[k] = std::max(b.upper[k], point[k]);
        }
        b.corners.push_back(point);
      }
    }
    b.lower[2] = std::min(b.lower[2], s.stand.floor_z_m);
  }
  return s.style_bounds;
}

const Stand& Renderer::stand() const { return state_->stand; }

std::vector<std::string> hinge_joint_names(const robot::MjcfSource& source) {
  mjModel* model = load_model(source);
  std::vector<std::string> names;
  std::vector<int> ids;
  list_hinge_joints(model, names, ids);
  mj_deleteModel(model);
  return names;
}

Renderer::~Renderer() = default;

int Renderer::width() const { return state_->width; }
int Renderer::height() const { return state_->height; }
const std::vector<std::string>& Renderer::joint_names() const { return state_->joint_names; }

bool Renderer::has_joint(const std::string& name) const {
  const auto& names = state_->joint_names;
  return std::find(names.begin(), names.end(), name) != names.end();
}

Image Renderer::render(const JointPose& pose_deg, const Camera& camera) {
  State& s = *state_;
  set_pose(pose_deg, camera);
  s.draw(camera, true);
  Image image;
  s.downsample(image, nullptr);
  return image;
}

Image Renderer::render_captioned(const JointPose& pose_deg, const Camera& camera,
                                 const std::string& labels, const std::string& values) {
  State& s = *state_;
  set_pose(pose_deg, camera);
  s.draw(camera, true, &labels, &values);
  Image image;
  s.downsample(image, nullptr);
  return image;
}

void Renderer::set_pose(const JointPose& pose_deg, const Camera& camera) {
  State& s = *state_;
  // Check the whole pose before touching the data, so a bad pose changes nothing.
  std::vector<std::pair<int, double>> qpos_rad;
  qpos_rad.reserve(pose_deg.size());
  for (const auto& [name, angle_deg] : pose_deg) {
    const auto it = std::find(s.joint_names.begin(), s.joint_names.end(), name);
    if (it == s.joint_names.end()) {
      throw std::invalid_argument("unknown joint '" + name + "' in model '" + s.model_path + "'");
    }
    if (!std::isfinite(angle_deg)) {
      throw std::invalid_argument("joint '" + name + "': angle is not a finite number");
    }
    const int joint = s.joint_ids[it - s.joint_names.begin()];
    qpos_rad.emplace_back(s.model->jnt_qposadr[joint], angle_deg * kRadPerDeg);
  }
  check_camera(camera);

  mj_resetData(s.model, s.data);
  for (const auto& [address, value] : qpos_rad) s.data->qpos[address] = value;
  mj_forward(s.model, s.data);
}

Frame Renderer::render_frame(const JointPose& pose_deg, const Camera& camera) {
  State& s = *state_;
  set_pose(pose_deg, camera);
  s.ensure_static_depth(camera);
  // A frame is for compositing, where the robot's shadow is left out anyway (see
  // composite.h): no shadow passes, the same lighting.
  s.draw(camera, true, nullptr, nullptr, false);
  Frame frame;
  s.downsample(frame.image, &frame);
  return frame;
}

Image Renderer::render_without_robot(const Camera& camera) {
  State& s = *state_;
  check_camera(camera);
  mj_resetData(s.model, s.data);
  mj_forward(s.model, s.data);
  s.draw(camera, false);
  Image image;
  s.downsample(image, nullptr);
  return image;
}

}  // namespace curious::render
