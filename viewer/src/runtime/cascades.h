// Cascaded shadow maps for the key light, fitted without GL: the camera's view split into
// cascades by the practical split scheme, each cascade's map spanning its slice's rectangle across
// the light (its extents rounded up to steps of a sixteenth of the slice's bounding sphere, so that
// they change only now and then as the camera turns, never as it moves) and its light-space
// origin snapped to whole texels (so a moving camera does not make shadow edges crawl).
#pragma once

#include <array>
#include <cstdint>
#include <cmath>
#include <glm/glm.hpp>

namespace meadow::view {

inline constexpr int kCascades = 4;

struct CascadeInput {
  glm::vec3 eye{0.0f}, forward{0, 0, -1}, up{0, 1, 0};
  float fov_y_radians = 1.0f, aspect = 16.0f / 9.0f;
  float near_plane = 0.1f;
  float shadow_distance = 100.0f;  // the far end of the last cascade, along the view
  float lambda = 0.7f;             // 0 uniform splits .. 1 logarithmic (the Look's views, below)
  glm::vec3 light_direction{0, -1, 0};  // the way the light travels
  glm::vec3 scene_min{-1.0f}, scene_max{1.0f};  // everything that may cast a shadow
  // Metres towards the light beyond a slice's sphere from which casters can still shade it;
  // each cascade's depth range reaches no farther (the shadow pass clamps nearer casters to its
  // near plane). Infinite: to the scene's farthest caster.
  float caster_reach = INFINITY;
  int map_size = 1024;  // texels per side of each cascade's map
  float margin = 1.0f;  // the maps' rectangles (and the spheres that bound their depth) times this:
                        // room for a camera that moves while a cascade is not redrawn
};

struct Cascade {
  glm::mat4 view_proj{1.0f};  // world to the cascade's clip space (depth 0..1 after the bias below)
  float split_far = 0;        // view depth where the cascade ends
  float texel_world = 0;      // world size of one texel (the longer side: texels need not be square)
  float radius = 0;           // of the slice's bounding sphere, margin included
  float slice_radius = 0;     // of the slice's bounding sphere alone
  glm::vec3 centre{0.0f};     // of the sphere, in the world
  // Rectangles across the light, in the light's view space (which depends on its direction alone):
  glm::vec2 map_lo{0.0f}, map_hi{0.0f};      // what the map spans
  glm::vec2 slice_lo{0.0f}, slice_hi{0.0f};  // the slice's own bounds
  glm::vec3 light_direction{0.0f, -1.0f, 0.0f};
};

// Whether `kept`, drawn earlier, still serves where `fresh` is needed: same light, the slice
// `fresh` bounds inside `kept`'s sphere (which its depth range and receivers allow for) and
// inside the rectangle its map spans.
bool cascade_covers(const Cascade& kept, const Cascade& fresh);

struct CascadeSet {
  std::array<Cascade, kCascades> cascades;
};

// The far ends of the cascades: lambda mixes logarithmic and uniform splits of [near, distance].
std::array<float, kCascades> cascade_splits(float near_plane, float distance, float lambda);

CascadeSet fit_cascades(const CascadeInput& in);

// The cascades' map size for `--shadow-size auto`. A cascade's slice reaches far past what the
// frame shows near the eye (the first one's map spans some 57 m of the default scene's view), so
// its texels are coarser than the frame's pixels over most of what it shades at any frame size:
// the Look views at 640x360 gain from 1024 to 2048 texels and again to 4096. A GPU gets 2048
// whatever the frame's size. A software renderer pays frame time for every texel its casters
// cover: 1024 at most, and no more than the frame's larger side as a power of two (at least 256),
// so that a thumbnail's frame stays cheap.
int auto_shadow_size(bool software, int frame_width, int frame_height);

// ---- The schedule: which cascades a frame draws, and which casters each takes --------------

// Metres: the height of the tallest caster whose shadow is swept along the light to see whether
// it reaches the camera's view (casters whose shadow cannot are left out of the cascades).
inline constexpr float kTallestCaster = 25.0f;
// The band at a cascade's far end over which it blends into the next, as a fraction of the
// cascade's far end (shadows.glsl reads it as shadow_splits.w).
inline constexpr float kCascadeBand = 0.12f;

// The frame's view and scene, as the schedule needs them.
struct ShadowFrame {
  glm::vec3 eye{0.0f}, forward{0, 0, -1};
  glm::mat4 view{1.0f};  // the camera's
  float fov_y_radians = 1.0f, aspect = 16.0f / 9.0f, near_plane = 0.1f;
  glm::vec3 light_direction{0, -1, 0};
  glm::vec3 scene_min{0.0f}, scene_max{0.0f};  // every pack's bounds together
  int map_size = 1024;
};

struct ShadowPlan {
  CascadeSet cascades;                    // as each is sampled this frame (drawn now or kept)
  std::array<bool, kCascades> due{};      // drawn this frame
  // Where each cascade's shadows are received: the part of the camera's view that samples it,
  // widened for a cascade that is kept while the camera moves. A caster is drawn into a cascade
  // only if its box, swept along `caster_sweep` (the light's direction times the longest
  // shadow), meets its receivers.
  std::array<glm::mat4, kCascades> receivers{};
  glm::vec3 caster_sweep{0.0f};
};

// Plans the frame's cascades. The nearest is drawn every frame; the three far ones, whose texels
// are larger and whose casters move less on screen, take turns, one a frame (`frame` counts
// frames), so a moving caster's shadow there (a swaying crown's, the balloon's) is up to two
// frames old; a
// cascade not drawn keeps `kept`'s matrix, and is drawn anyway when it no longer covers the
// view (cascade_covers) or `kept_valid` is false (the first frame, another scene, a finer mip).
ShadowPlan plan_shadows(const ShadowFrame& f, const CascadeSet& kept, bool kept_valid, uint64_t frame);

}  // namespace meadow::view
