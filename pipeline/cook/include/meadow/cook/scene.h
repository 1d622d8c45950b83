// The scene description, scene.json, as blender/export.py writes it and docs/scene-format.md
// defines it (schema version 1). Parsed and validated here, with errors that name the file and
// the place (a line for syntax errors, a JSON pointer for everything else).
#pragma once

#include <array>
#include <filesystem>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "meadow/cook/diagnostics.h"
#include "meadow/pack/format.h"

namespace meadow::cook {

inline constexpr int kSceneSchemaVersion = 1;

struct TreePrototypeDesc {
  std::string name;
  std::filesystem::path source;
  std::vector<std::string> objects;  // empty: every object of the source but the far form
  // The far form (a crossed pair or an impostor card): the coarsest LOD, drawn in place of the
  // tree beyond the distances the viewer chooses. Empty: the LODs are all simplifications.
  std::vector<std::string> far_objects;
};

struct TreeInstanceDesc {
  uint32_t prototype = 0;
  glm::vec3 position{0.0f};
  glm::quat rotation{1, 0, 0, 0};
  glm::vec3 scale{1.0f};
  std::optional<float> wind_phase;  // radians; derived from the position when absent
};

struct PathSampleDesc {
  glm::vec3 position{0.0f};
  glm::quat rotation{1, 0, 0, 0};
};

// An animated object: its meshes, which move as one, and the path Blender keyframed for it.
struct RigDesc {
  std::string name;  // unique in the scene; an older scene's balloon group is "balloon"
  std::vector<std::filesystem::path> sources;
  float sample_rate = 24.0f;
  bool loops = true;
  bool sways = false;  // the viewer adds a balloon's bob and sway (pack::kPathSways)
  std::vector<PathSampleDesc> path;
};

struct LightDesc {
  std::string name;
  pack::LightType type = pack::LightType::Point;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, -1.0f, 0.0f};
  float range = 10.0f;
  float inner_cone_deg = 20.0f, outer_cone_deg = 30.0f;
  bool night_only = false;  // dark by day (pack::kLightNightOnly)
};

// A place that gives off smoke or fire (an empty with the custom property "emitter" in Blender).
struct EmitterDesc {
  std::string name;
  pack::EmitterKind kind = pack::EmitterKind::Smoke;
  glm::vec3 position{0.0f};
  float rate = 1.0f;  // times the kind's own number of particles
  float size = 1.0f;  // times the kind's own particle size
};

struct WaypointDesc {
  glm::vec3 position{0.0f};
  glm::vec3 target{0.0f};
};

struct SceneDesc {
  std::filesystem::path file;
  std::filesystem::path dir;
  std::string name;

  std::vector<std::filesystem::path> static_sources;
  // Objects (nodes) of the static sources whose surfaces are the ground the camera stays above.
  std::vector<std::string> ground_objects;
  std::vector<TreePrototypeDesc> prototypes;
  std::vector<TreeInstanceDesc> trees;
  // The groups' rigs, then an older scene's balloon group (one rig that sways).
  std::vector<RigDesc> rigs;

  std::vector<LightDesc> lights;
  std::vector<EmitterDesc> emitters;
  std::vector<WaypointDesc> tour;
  float tour_speed = 4.0f;

  std::optional<std::array<std::filesystem::path, 6>> sky_day, sky_night;  // +X -X +Y -Y +Z -Z
  glm::vec3 day_ambient{0.32f, 0.36f, 0.42f}, night_ambient{0.03f, 0.04f, 0.08f};
  glm::vec3 moon_color{0.35f, 0.4f, 0.55f};

  bool fog_enabled = false;
  float fog_density = 0.015f, fog_density_step = 0.0025f;
  float haze_distance = 0;  // metres (aerial perspective); 0: none
  glm::vec3 fog_color{0.68f, 0.72f, 0.76f};
  bool rain_enabled = false;
  uint32_t rain_drops = 6000;
  float rain_speed = 14.0f, rain_radius = 35.0f;
  bool start_at_night = false;
  float wind_strength = 1.0f;  // how hard the trees sway; 0 calm

  glm::vec3 camera_position{27.0f, 8.0f, -3.5f}, camera_target{0.0f, 2.0f, 0.0f};
  float fov_y = 60.0f, near_plane = 0.1f, far_plane = 3000.0f, move_speed = 6.0f;
  // Where the free-flight camera may go: a box (min, max; max.y is the ceiling), and how far
  // above the ground its eye stays.
  std::optional<std::pair<glm::vec3, glm::vec3>> camera_bounds;
  float camera_clearance = 1.0f;

  // The JSON each pack is cooked from, for the incremental cache's keys.
  nlohmann::json static_json, trees_json, rigs_json, scene_json;
};

bool parse_scene(const std::filesystem::path& file, SceneDesc& out, Diagnostics& diags);

}  // namespace meadow::cook
