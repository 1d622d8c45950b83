// The viewer's runtime scene as plain C++: input, camera, toggles, tour, rigs (the balloon,
// boats), culling and LOD choice. No OpenGL here, so tests drive it directly.
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "meadow/pack/format.h"
#include "meadow/pack/reader.h"

namespace meadow::view {

// ---- Input ---------------------------------------------------------------------------------

enum class Key {
  Unknown, W, A, S, D, E, R, Up, Down, Left, Right, Tab, C, N, F, L, M, P, H, Escape,
  Num0, Num1, Num2, Num3, Num4, Num5, Num6, Num7, Num8, Num9, K, T, F1,
  Count,  // how many there are
};

// "W", "tab", "up", "7", ... as --press and the help text write them; Unknown otherwise.
Key key_from_name(std::string_view name);
const char* key_name(Key key);

// Held keys and mouse motion since the last frame, as the platform reports them.
struct InputState {
  bool held[int(Key::Count)] = {};
  glm::dvec2 mouse_delta{0.0};
  bool is_held(Key k) const { return held[int(k)]; }
};

// ---- Camera --------------------------------------------------------------------------------

// The original's camera: free flight, W/A/S/D in the view direction and its right, E up and
// R down along world up; yaw about world up and pitch about the camera's right.
class Camera {
 public:
  Camera() = default;
  Camera(glm::vec3 position, glm::vec3 target) { look_at(position, target); }

  void look_at(glm::vec3 position, glm::vec3 target);
  void move_forward(float d) { position_ += front() * d; }
  void move_right(float d) { position_ += right() * d; }
  void move_up(float d) { position_ += glm::vec3(0, 1, 0) * d; }
  void set_position(glm::vec3 position) { position_ = position; }  // keeps the direction
  void rotate(float pitch_degrees, float yaw_degrees);

  glm::vec3 position() const { return position_; }
  glm::vec3 front() const;
  glm::vec3 right() const;
  float yaw() const { return yaw_; }
  float pitch() const { return pitch_; }
  glm::mat4 view() const;

 private:
  glm::vec3 position_{0.0f};
  float yaw_ = -90.0f;  // degrees; -90 looks down -Z
  float pitch_ = 0.0f;  // degrees, kept within (-89, 89)
};

// The camera's projection: right-handed, looking down -Z, clip z in 0..w (the renderer sets
// glClipControl's ZERO_TO_ONE) and reversed: depth 1 at `near_plane`, 0 at `far_plane`. Depth is
// then near / distance, scaled a little, which a float depth buffer holds with about the same
// relative precision at every distance: surfaces 0.2 m apart stay apart 3 km away with a 0.1 m
// near plane (a standard projection, 1 - near / distance, rounds both to the same float beyond
// a few hundred metres). The far plane stays finite, though reversed float depth would allow it
// at infinity, because it is the scene's own setting: culling and clipping end there, the sky
// (drawn at depth 0) lies beyond it, and nothing beyond it is drawn over the sky.
glm::mat4 camera_projection(float fov_y_radians, float aspect, float near_plane, float far_plane);

// ---- Toggles and their keys ----------------------------------------------------------------

enum class RenderMode { Solid, Wireframe, Points };

struct ViewState {
  RenderMode mode = RenderMode::Solid;
  bool overlay = false;
  bool panel = true;  // F1: the window's panel (a window only: headless has none)
  bool mouse_captured = false;
  bool night = false;
  // The panel's time of day: how far towards night (0 day .. 1 night) the world goes, where N
  // goes all the way; N forgets it. None: N's.
  std::optional<float> night_level;
  bool fog = false;
  float fog_density = 0.015f;
  float fog_step = 0.0025f;
  bool point_lights = true;
  bool rain = false;
  bool snow = false;  // K; rain (P) and snow are exclusive weathers
  bool storm = false;  // T: rain, a darker sky, lightning and thunder
  bool shadow_view = false;
  bool touring = false;
  float sun_angle_degrees = 0.0f;  // rotation of the sun about world up, keys 5 and 6
  float wind = 1.0f;  // --wind: the scene's wind times this (0 calm .. kMaxWind)
  bool quit = false;

  // How far towards night the world is headed: the panel's level, else all the way or none.
  float night_goal() const { return night_level ? *night_level : night ? 1.0f : 0.0f; }
};


// The densest fog 7 makes: at 0.12 per metre, a thing 10 m away is three-quarters hidden; more
// would hide the valley from the camera.
inline constexpr float kMaxFogDensity = 0.12f;
// The strongest wind --wind asks for, times the scene's (a 15 m tree's top leans up to 0.9 m at
// 1, 1.8 m at 2).
inline constexpr float kMaxWind = 2.0f;

// The farthest shaders/wind.glsl's wind_offset moves a point `height` metres up a tree (in its
// own frame), across the ground, at `strength` (the tree's times the frame's): the lean, at most
// 0.004 h^2 s along the wind and 0.3 of that across it, and the leaves' flutter, at most
// 0.025 x 2 m of reach x s on each axis. The draw lists widen a tree's box by it, so that a
// crown the wind leans into the view is not culled.
inline float sway_reach(float height, float strength) {
  const float h = std::max(height, 0.0f);
  return (0.004f * 1.0441f * h * h + 0.025f * 2.0f * 1.7321f) * std::max(strength, 0.0f);
}

// The weathers, one at a time: P, T and K switch them, the panel chooses one.
enum class Weather { Clear, Rain, Storm, Snow };
Weather weather(const ViewState& state);
// A storm is rain too; rain and snow end each other.
void set_weather(ViewState& state, Weather weather);
// The fog's density as 7 and 8 set it: denser stops at kMaxFogDensity, thinner at none.
void set_fog_density(ViewState& state, float density);

// What a key press did, for the viewer to print or act on.
struct KeyResult {
  bool handled = false;
  std::string message;  // e.g. the camera position for C
  bool tour_toggled = false;
};

// The discrete bindings of the original (N F L 1 2 3 0 M P 5 6 7 8 C TAB H, Escape), and
// this viewer's (K snow, T storm, F1 the panel).
KeyResult press_key(Key key, ViewState& state, const Camera& camera);

// The continuous bindings: movement and arrow-key rotation, independent of frame rate.
struct MotionSettings {
  float move_speed = 6.0f;       // metres per second (the scene's, or the panel's)
  float turn_speed = 90.0f;      // degrees per second for the arrow keys
  float mouse_degrees = 0.1f;    // per pixel of mouse motion while captured
};
void apply_motion(const InputState& input, const ViewState& state, const MotionSettings& m, float dt,
                  Camera& camera);

// ---- Where the camera may go ---------------------------------------------------------------

// The ground as the static pack bakes it (format.h: GroundGrid, GroundHeights): heights on a
// regular x/z grid, pack::kNoGround where there is none.
class Heightfield {
 public:
  Heightfield() = default;
  Heightfield(const pack::GroundGrid& grid, std::span<const float> heights);
  // The pack's ground (validated by the reader); empty when it has none.
  static Heightfield of(const pack::Pack& pack);

  bool empty() const { return heights_.empty(); }
  // The ground's height at (x, z): bilinear between the four samples around it. None outside
  // the grid, or where any of the four has no ground.
  std::optional<float> height_at(float x, float z) const;

 private:
  pack::GroundGrid grid_{};
  std::vector<float> heights_;
};

// Where the free-flight camera may go: the scene pack's box and clearance, the static pack's
// ground.
struct CameraLimits {
  std::optional<std::pair<glm::vec3, glm::vec3>> box;  // min, max (max.y the ceiling); none: anywhere
  float clearance = 1.0f;  // metres the eye stays above the ground
  Heightfield ground;

  // The box and clearance of a scene pack's CameraBounds (none: no box, the default clearance).
  void set_bounds(const pack::CameraBounds* bounds);
};

// `position` held inside the box, then lifted to at least `clearance` above the ground where
// there is ground under it. Where the ground comes within `clearance` of the ceiling, the ground
// wins: the eye never goes under it.
glm::vec3 clamp_to_limits(glm::vec3 position, const CameraLimits& limits);

// ---- Tour and paths ------------------------------------------------------------------------

// Plays the scene pack's baked tour at its own speed: position and look target over time.
class TourPlayer {
 public:
  explicit TourPlayer(std::vector<pack::TourSample> samples = {}) : samples_(std::move(samples)) {}
  bool empty() const { return samples_.empty(); }
  void start() { time_ = 0; }
  // Advances; returns false when the tour has ended.
  bool advance(float dt);
  glm::vec3 position() const;
  glm::vec3 target() const;
  float duration() const { return samples_.empty() ? 0.0f : samples_.back().time; }
  float time() const { return time_; }

 private:
  struct Lerp {
    const pack::TourSample* a;
    const pack::TourSample* b;
    float f;
  };
  Lerp at(float t) const;
  std::vector<pack::TourSample> samples_;
  float time_ = 0;
};

struct Pose {
  glm::vec3 position{0.0f};
  glm::quat rotation{1, 0, 0, 0};
};
// A sampled animation path at time t (seconds); loops when the path says so, else holds.
Pose sample_path(std::span<const pack::PathSample> samples, float sample_rate, bool loops, float t);

// Where each rig of a balloon pack is at time t, by mesh: its path's pose, with a balloon's bob
// and sway where the path sways (kPathSways); a mesh no path moves stays where it was modelled.
std::vector<glm::mat4> rig_transforms(const pack::Pack& rigs, float t);

// ---- Overlay -------------------------------------------------------------------------------

struct OverlayFigures {
  double cpu_ms = 0;
  uint64_t draw_calls = 0, triangles = 0, instances = 0;
  float night = 0, wetness = 0;  // the environment's (0..1)
  int shadow_size = 0;           // 0: no shadows
  float snow_cover = 0;          // the environment's (0..1)
};
// The overlay's text (H): the last frame's figures, every effect's state, every key.
std::vector<std::string> overlay_lines(const ViewState& state, const OverlayFigures& figures);

// ---- Culling and LOD -----------------------------------------------------------------------

struct Frustum {
  glm::vec4 planes[6];  // inside: dot(plane.xyz, p) + plane.w >= 0
  // The planes of a clip space whose z runs 0..w (every projection of the viewer's; see
  // camera_projection), whichever way its depth runs.
  static Frustum from(const glm::mat4& view_proj);
  bool intersects(const glm::vec3& lo, const glm::vec3& hi) const;
};

// Where a box stands in a near-to-far order. From a point: the distance to the box's nearest
// point (0 inside it). Along the unit direction `along` a light travels (the sun's shadow views):
// the box's corner the light reaches first, as its place along that direction (smaller: nearer
// the light).
float distance_to_box(const glm::vec3& from, const glm::vec3& lo, const glm::vec3& hi);
float first_along(const glm::vec3& along, const glm::vec3& lo, const glm::vec3& hi);

// LOD for an object of bounding radius `radius` at `distance`: 0 while it covers much of the
// view, coarser as it shrinks. Thresholds on the projected size keep the choice independent
// of the object's own size.
uint32_t choose_lod(float distance, float radius, uint32_t lod_count, float fov_y_radians);
// The projected sizes (the bounding sphere's radius over the view's half height) below which
// an object leaves LOD 0, and LOD 1. A tree of 5 m radius under a 60 degree view: full detail
// to 29 m, half its triangles to 48 m, then its far form (a crossed pair) or a fifth of them.
// (The far form from 39 m drew the stands behind the house as flat cards, wider than their
// crowns when seen across both. Luma SSIM against Blender's render of the default view, then:
// far form from 39 m 0.815, from 48 m 0.832. Today from 48 m 0.884, from 72 m (kLod1Size 0.12)
// 0.892; but 72 m cost the world 1.36x the old valley's frame time, past #13's 1.30x, and 58 m
// 1.33x, against 1.27x for 48 m: `bash scripts/bench.sh world`.)
inline constexpr float kLod0Size = 0.30f, kLod1Size = 0.18f;

// The LOD an object of bounding radius `radius` centred at `centre` gets from `eye`, as
// choose_lod() chooses it by distance, but LOD 2 (a tree's far form, a crossed pair of upright
// cards, or a fifth of its triangles where it has none) gives way to LOD 1 where the eye looks down on it more steeply than kFarFormSteepest and
// it is still large in the view (over kFarFormSteepSize): from above the cards show a thin cross
// over bare ground instead of a crown. Smaller, the crown is a few pixels wide either way, and
// a forest seen from high up keeps its far forms' cost.
uint32_t lod_seen_from(const glm::vec3& eye, const glm::vec3& centre, float radius, uint32_t lod_count, float fov_y_radians);
// The sine of that angle, 20 degrees, and the projected size, half of kLod1Size: to twice the
// distance of the far form (a 5 m tree: 48 to 96 m). Blender's render from 50 m over the
// forest's corner (the trees 20 to 70 degrees below the eye, 50 to 100 m away) against the
// viewer's, SSIM(1/4): far forms at every angle 0.806, LOD 1 instead of every far form 0.855,
// from 30 degrees 0.830, from 20 degrees 0.850.
inline constexpr float kFarFormSteepest = 0.34f, kFarFormSteepSize = 0.5f * kLod1Size;

}  // namespace meadow::view
