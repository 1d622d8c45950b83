#include "runtime.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace meadow::view {

namespace {
struct Named {
  Key key;
  const char* name;
};
constexpr Named kNames[] = {
    {Key::W, "W"},       {Key::A, "A"},         {Key::S, "S"},         {Key::D, "D"},
    {Key::E, "E"},       {Key::R, "R"},         {Key::Up, "UP"},       {Key::Down, "DOWN"},
    {Key::Left, "LEFT"}, {Key::Right, "RIGHT"}, {Key::Tab, "TAB"},     {Key::C, "C"},
    {Key::N, "N"},       {Key::F, "F"},         {Key::L, "L"},         {Key::M, "M"},
    {Key::P, "P"},       {Key::H, "H"},         {Key::Escape, "ESC"},  {Key::Num0, "0"},
    {Key::Num1, "1"},    {Key::Num2, "2"},      {Key::Num3, "3"},      {Key::Num4, "4"},
    {Key::Num5, "5"},    {Key::Num6, "6"},      {Key::Num7, "7"},      {Key::Num8, "8"},
    {Key::Num9, "9"},    {Key::K, "K"},         {Key::T, "T"},         {Key::F1, "F1"},
};
}  // namespace

Key key_from_name(std::string_view name) {
  std::string up;
  for (char c : name) up += char(std::toupper(static_cast<unsigned char>(c)));
  if (up == "ESCAPE") up = "ESC";
  for (const Named& n : kNames)
    if (up == n.name) return n.key;
  return Key::Unknown;
}

const char* key_name(Key key) {
  for (const Named& n : kNames)
    if (n.key == key) return n.name;
  return "?";
}

void Camera::look_at(glm::vec3 position, glm::vec3 target) {
  position_ = position;
  glm::vec3 d = target - position;
  if (glm::length(d) < 1e-6f) d = glm::vec3(0, 0, -1);
  d = glm::normalize(d);
  pitch_ = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
  pitch_ = std::clamp(pitch_, -89.0f, 89.0f);
  yaw_ = glm::degrees(std::atan2(d.z, d.x));
}

void Camera::rotate(float pitch_degrees, float yaw_degrees) {
  pitch_ = std::clamp(pitch_ + pitch_degrees, -89.0f, 89.0f);
  yaw_ = std::fmod(yaw_ + yaw_degrees, 360.0f);
}

glm::vec3 Camera::front() const {
  const float y = glm::radians(yaw_), p = glm::radians(pitch_);
  return glm::normalize(glm::vec3(std::cos(y) * std::cos(p), std::sin(p), std::sin(y) * std::cos(p)));
}

glm::vec3 Camera::right() const { return glm::normalize(glm::cross(front(), glm::vec3(0, 1, 0))); }

glm::mat4 Camera::view() const { return glm::lookAt(position_, position_ + front(), glm::vec3(0, 1, 0)); }

glm::mat4 camera_projection(float fov_y_radians, float aspect, float near_plane, float far_plane) {
  // For distance d = -z: clip z = a z + b, clip w = d, so depth = b / d - a, which is 1 at the
  // near plane and 0 at the far one when a = n / (f - n) and b = n f / (f - n). The two are
  // worked out in double, so that each is rounded to float once.
  const double n = near_plane, f = far_plane, t = std::tan(double(fov_y_radians) * 0.5);
  glm::mat4 m(0.0f);
  m[0][0] = float(1.0 / (t * double(aspect)));
  m[1][1] = float(1.0 / t);
  m[2][2] = float(n / (f - n));
  m[2][3] = -1.0f;
  m[3][2] = float(n * f / (f - n));
  return m;
}

Weather weather(const ViewState& s) {
  return s.storm ? Weather::Storm : s.rain ? Weather::Rain : s.snow ? Weather::Snow : Weather::Clear;
}

void set_weather(ViewState& s, Weather w) {
  s.storm = w == Weather::Storm;
  s.rain = w == Weather::Rain || s.storm;
  s.snow = w == Weather::Snow;
}

void set_fog_density(ViewState& s, float density) {
  s.fog_density = std::max(density > s.fog_density ? std::min(density, kMaxFogDensity) : density, 0.0f);
}

KeyResult press_key(Key key, ViewState& s, const Camera& camera) {
  KeyResult r;
  r.handled = true;
  switch (key) {
    case Key::Num1: s.mode = RenderMode::Wireframe; break;
    case Key::Num2: s.mode = RenderMode::Points; break;
    case Key::Num3: s.mode = RenderMode::Solid; break;
    case Key::N:
      s.night = !s.night;
      s.night_level.reset();  // all the way, from wherever the panel left it
      break;
    case Key::F: s.fog = !s.fog; break;
    case Key::Num7: set_fog_density(s, s.fog_density + s.fog_step); break;
    case Key::Num8: set_fog_density(s, s.fog_density - s.fog_step); break;
    case Key::L: s.point_lights = !s.point_lights; break;
    case Key::P: set_weather(s, s.rain ? Weather::Clear : Weather::Rain); break;  // a storm ends with its rain
    case Key::K: set_weather(s, s.snow ? Weather::Clear : Weather::Snow); break;
    case Key::T: set_weather(s, s.storm ? Weather::Clear : Weather::Storm); break;
    case Key::M: s.shadow_view = !s.shadow_view; break;
    case Key::Num5: s.sun_angle_degrees -= 5.0f; break;
    case Key::Num6: s.sun_angle_degrees += 5.0f; break;
    case Key::Num0:
      s.touring = !s.touring;
      r.tour_toggled = true;
      break;
    case Key::Tab: s.mouse_captured = !s.mouse_captured; break;
    case Key::H: s.overlay = !s.overlay; break;
    case Key::F1: s.panel = !s.panel; break;
    case Key::Escape: s.quit = true; break;
    case Key::C: {
      const glm::vec3 p = camera.position(), t = camera.position() + camera.front();
      char buf[160];
      std::snprintf(buf, sizeof buf, "camera %.3f,%.3f,%.3f:%.3f,%.3f,%.3f", p.x, p.y, p.z, t.x, t.y, t.z);
      r.message = buf;
      break;
    }
    default: r.handled = false; break;
  }
  return r;
}

void apply_motion(const InputState& in, const ViewState& s, const MotionSettings& m, float dt, Camera& cam) {
  if (s.touring) return;  // the tour owns the camera
  const float d = m.move_speed * dt;
  if (in.is_held(Key::W)) cam.move_forward(d);
  if (in.is_held(Key::S)) cam.move_forward(-d);
  if (in.is_held(Key::D)) cam.move_right(d);
  if (in.is_held(Key::A)) cam.move_right(-d);
  if (in.is_held(Key::E)) cam.move_up(d);
  if (in.is_held(Key::R)) cam.move_up(-d);
  const float turn = m.turn_speed * dt;
  float pitch = 0, yaw = 0;
  if (in.is_held(Key::Up)) pitch += turn;
  if (in.is_held(Key::Down)) pitch -= turn;
  if (in.is_held(Key::Left)) yaw -= turn;
  if (in.is_held(Key::Right)) yaw += turn;
  if (s.mouse_captured) {
    yaw += float(in.mouse_delta.x) * m.mouse_degrees;
    pitch -= float(in.mouse_delta.y) * m.mouse_degrees;
  }
  if (pitch != 0 || yaw != 0) cam.rotate(pitch, yaw);
}

Heightfield::Heightfield(const pack::GroundGrid& grid, std::span<const float> heights) : grid_(grid) {
  if (grid.columns >= 2 && grid.rows >= 2 && heights.size() == size_t(grid.columns) * grid.rows && grid.cell_size > 0)
    heights_.assign(heights.begin(), heights.end());
}

Heightfield Heightfield::of(const pack::Pack& p) {
  const pack::GroundGrid* g = p.single<pack::GroundGrid>();
  return g ? Heightfield(*g, p.ground_heights()) : Heightfield();
}

std::optional<float> Heightfield::height_at(float x, float z) const {
  if (heights_.empty()) return std::nullopt;
  const float fx = (x - grid_.origin[0]) / grid_.cell_size, fz = (z - grid_.origin[1]) / grid_.cell_size;
  const float last_c = float(grid_.columns - 1), last_r = float(grid_.rows - 1);
  if (!(fx >= 0 && fx <= last_c && fz >= 0 && fz <= last_r)) return std::nullopt;  // NaN too
  const uint32_t c = std::min(uint32_t(fx), grid_.columns - 2), r = std::min(uint32_t(fz), grid_.rows - 2);
  const float tx = fx - float(c), tz = fz - float(r);
  auto at = [&](uint32_t cc, uint32_t rr) { return heights_[size_t(rr) * grid_.columns + cc]; };
  const float h00 = at(c, r), h10 = at(c + 1, r), h01 = at(c, r + 1), h11 = at(c + 1, r + 1);
  for (float h : {h00, h10, h01, h11})
    if (h == pack::kNoGround) return std::nullopt;
  return (h00 * (1 - tx) + h10 * tx) * (1 - tz) + (h01 * (1 - tx) + h11 * tx) * tz;
}

void CameraLimits::set_bounds(const pack::CameraBounds* b) {
  box.reset();
  clearance = 1.0f;
  if (!b) return;
  clearance = b->clearance;
  if (b->flags & pack::kCameraBox) box = std::pair{glm::vec3(b->min[0], b->min[1], b->min[2]), glm::vec3(b->max[0], b->max[1], b->max[2])};
}

glm::vec3 clamp_to_limits(glm::vec3 p, const CameraLimits& l) {
  if (l.box) p = glm::clamp(p, l.box->first, l.box->second);
  if (auto ground = l.ground.height_at(p.x, p.z)) p.y = std::max(p.y, *ground + l.clearance);
  return p;
}

TourPlayer::Lerp TourPlayer::at(float t) const {
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                             [](const pack::TourSample& s, float v) { return s.time < v; });
  if (it == samples_.begin()) return {&samples_.front(), &samples_.front(), 0.0f};
  if (it == samples_.end()) return {&samples_.back(), &samples_.back(), 0.0f};
  const pack::TourSample* b = &*it;
  const pack::TourSample* a = b - 1;
  const float span = b->time - a->time;
  return {a, b, span > 0 ? (t - a->time) / span : 0.0f};
}

bool TourPlayer::advance(float dt) {
  time_ += dt;
  return !samples_.empty() && time_ < samples_.back().time;
}

glm::vec3 TourPlayer::position() const {
  if (samples_.empty()) return glm::vec3(0);
  Lerp l = at(time_);
  return glm::mix(glm::vec3(l.a->position[0], l.a->position[1], l.a->position[2]),
                  glm::vec3(l.b->position[0], l.b->position[1], l.b->position[2]), l.f);
}

glm::vec3 TourPlayer::target() const {
  if (samples_.empty()) return glm::vec3(0, 0, -1);
  Lerp l = at(time_);
  return glm::mix(glm::vec3(l.a->target[0], l.a->target[1], l.a->target[2]),
                  glm::vec3(l.b->target[0], l.b->target[1], l.b->target[2]), l.f);
}

Pose sample_path(std::span<const pack::PathSample> s, float rate, bool loops, float t) {
  Pose p;
  if (s.empty()) return p;
  const float n = float(s.size());
  float x = t * rate;
  if (loops) {
    x = std::fmod(x, n);
    if (x < 0) x += n;
  } else {
    x = std::clamp(x, 0.0f, n - 1);
  }
  const size_t i = std::min(size_t(x), s.size() - 1);
  const size_t j = loops ? (i + 1) % s.size() : std::min(i + 1, s.size() - 1);
  const float f = x - float(i);
  auto pos = [](const pack::PathSample& q) { return glm::vec3(q.position[0], q.position[1], q.position[2]); };
  auto rot = [](const pack::PathSample& q) { return glm::quat(q.rotation[3], q.rotation[0], q.rotation[1], q.rotation[2]); };
  p.position = glm::mix(pos(s[i]), pos(s[j]), f);
  p.rotation = glm::slerp(rot(s[i]), rot(s[j]), f);
  return p;
}

std::vector<glm::mat4> rig_transforms(const pack::Pack& rigs, float t) {
  std::vector<glm::mat4> placed(rigs.table<pack::Mesh>().size(), glm::mat4(1.0f));
  const auto all = rigs.table<pack::PathSample>();
  for (const pack::AnimationPath& path : rigs.table<pack::AnimationPath>()) {
    if (path.mesh >= placed.size()) continue;  // kNone: it moves nothing
    const Pose pose = sample_path(all.subspan(path.first_sample, path.sample_count), path.sample_rate,
                                  path.flags & pack::kPathLoops, t);
    glm::vec3 bob(0.0f);
    glm::quat sway(1, 0, 0, 0);
    if (path.flags & pack::kPathSways) {
      // On top of the baked flight, it bobs and sways gently, like a balloon in moving air:
      // slow, incommensurate periods so the motion never visibly repeats.
      bob.y = 0.35f * std::sin(t * 0.71f) + 0.12f * std::sin(t * 1.93f + 1.0f);
      sway = glm::angleAxis(glm::radians(2.2f * std::sin(t * 0.53f)), glm::vec3(1, 0, 0)) *
             glm::angleAxis(glm::radians(1.8f * std::sin(t * 0.67f + 2.0f)), glm::vec3(0, 0, 1));
    }
    placed[path.mesh] = glm::translate(glm::mat4(1.0f), pose.position + bob) * glm::mat4_cast(pose.rotation * sway);
  }
  return placed;
}

std::vector<std::string> overlay_lines(const ViewState& s, const OverlayFigures& f) {
  std::vector<std::string> lines;
  char line[200];
  auto on = [](bool b) { return b ? "on" : "off"; };
  std::snprintf(line, sizeof line, "%.2f ms cpu  %llu draws  %llu tris  %llu instances", f.cpu_ms,
                static_cast<unsigned long long>(f.draw_calls), static_cast<unsigned long long>(f.triangles),
                static_cast<unsigned long long>(f.instances));
  lines.push_back(line);
  const char* sky = f.night <= 0.0f ? "day" : f.night >= 1.0f ? "night" : s.night ? "dusk" : "dawn";
  std::snprintf(line, sizeof line, "%s (%.0f%% night)  sun turned %+.0f deg  shadows %s  shadow maps (M) %s", sky,
                double(f.night) * 100.0, double(s.sun_angle_degrees),
                f.shadow_size > 0 ? (std::to_string(f.shadow_size) + " px x 3").c_str() : "off", on(s.shadow_view));
  lines.push_back(line);
  std::snprintf(line, sizeof line, "fog %s (density %.4f)  rain %s (wet %.0f%%)  storm %s  snow %s (cover %.0f%%)  point lights %s",
                on(s.fog), double(s.fog_density), on(s.rain), double(f.wetness) * 100.0, on(s.storm), on(s.snow),
                double(f.snow_cover) * 100.0, on(s.point_lights));
  lines.push_back(line);
  std::snprintf(line, sizeof line, "view %s  tour %s",
                s.mode == RenderMode::Solid ? "solid" : s.mode == RenderMode::Wireframe ? "wireframe" : "points",
                on(s.touring));
  lines.push_back(line);
  lines.push_back("WASD move  E/R up/down  arrows turn  mouse look (TAB captures)  C print camera");
  lines.push_back("1/2/3 wireframe/points/solid  N day/night  F fog  7/8 denser/thinner  L point lights");
  lines.push_back("P rain  T storm  K snow  M shadow maps  5/6 turn the sun  0 tour  H this overlay  F1 panel  Esc quit");
  return lines;
}

Frustum Frustum::from(const glm::mat4& m) {
  Frustum f;
  const glm::vec4 r0(m[0][0], m[1][0], m[2][0], m[3][0]), r1(m[0][1], m[1][1], m[2][1], m[3][1]),
      r2(m[0][2], m[1][2], m[2][2], m[3][2]), r3(m[0][3], m[1][3], m[2][3], m[3][3]);
  f.planes[0] = r3 + r0;
  f.planes[1] = r3 - r0;
  f.planes[2] = r3 + r1;
  f.planes[3] = r3 - r1;
  // Clip z runs 0..w: z >= 0 and w - z >= 0 (not -w <= z, which would reach behind the
  // camera's near plane, or past its far one when depth is reversed).
  f.planes[4] = r2;
  f.planes[5] = r3 - r2;
  for (auto& p : f.planes) p /= glm::length(glm::vec3(p));
  return f;
}

bool Frustum::intersects(const glm::vec3& lo, const glm::vec3& hi) const {
  for (const glm::vec4& p : planes) {
    // The box corner farthest along the plane's normal.
    const glm::vec3 c(p.x >= 0 ? hi.x : lo.x, p.y >= 0 ? hi.y : lo.y, p.z >= 0 ? hi.z : lo.z);
    if (glm::dot(glm::vec3(p), c) + p.w < 0) return false;
  }
  return true;
}

uint32_t choose_lod(float distance, float radius, uint32_t lod_count, float fov_y) {
  if (lod_count <= 1) return 0;
  // Fraction of the view height the object's bounding sphere spans.
  const float size = radius / (std::max(distance, 1e-3f) * std::tan(fov_y * 0.5f));
  uint32_t lod = size > kLod0Size ? 0 : size > kLod1Size ? 1 : 2;
  return std::min(lod, lod_count - 1);
}

float distance_to_box(const glm::vec3& from, const glm::vec3& lo, const glm::vec3& hi) {
  return glm::length(glm::clamp(from, lo, hi) - from);
}

float first_along(const glm::vec3& along, const glm::vec3& lo, const glm::vec3& hi) {
  const glm::vec3 a = lo * along, b = hi * along;
  return std::min(a.x, b.x) + std::min(a.y, b.y) + std::min(a.z, b.z);
}

uint32_t lod_seen_from(const glm::vec3& eye, const glm::vec3& centre, float radius, uint32_t lod_count, float fov_y) {
  const float distance = glm::length(eye - centre);
  const uint32_t lod = choose_lod(distance, radius, lod_count, fov_y);
  if (lod < 2) return lod;
  const float size = radius / (std::max(distance, 1e-3f) * std::tan(fov_y * 0.5f));
  return eye.y - centre.y > kFarFormSteepest * distance && size > kFarFormSteepSize ? 1u : lod;
}

}  // namespace meadow::view
