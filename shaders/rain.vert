// Rain: every drop from one instanced draw, nothing on the CPU. A drop's place comes from its
// instance id, the time and the seed: a world-fixed position in a tile around the camera,
// wrapped so the camera always stands in the middle of a cylinder of rain, falling and drifting
// with the wind. Each is drawn as a thin camera-facing streak along its velocity (the motion it
// makes while the shutter is open). Where the sky occluder (a depth map of roofs and ground
// seen from above) says a drop has reached a surface it becomes a splash there, briefly; below
// a surface (inside the barn) there are no drops at all.
#include "frame.glsl"
#include "lighting.glsl"
#include "precipitation.glsl"

out vec2 v_quad;      // x across -1..1, y along 0..1 (streak) or -1..1 (splash)
out vec3 v_color;
out float v_alpha;
flat out int v_splash;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, 0), vec2(1, 0), vec2(1, 1), vec2(-1, 0), vec2(1, 1), vec2(-1, 1));
  vec2 corner = corners[gl_VertexID];
  uint id = uint(gl_InstanceID);
  v_quad = corner;
  v_splash = 0;
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the view: a drop that is not drawn
  if (float(id) >= rain_drops) return;

  float t = time;
  // Most drops fill a small cylinder close around the camera, where they are seen, the rest the
  // whole radius: rain looks dense near and goes on into the distance.
  float radius = id % 5u < 3u ? rain_radius * 0.3 : rain_radius;
  float column = rain_column, speed = rain_speed;
  vec2 drift = wind_direction * (1.5 + 2.5 * wind_strength);  // m/s over the ground
  vec3 velocity = vec3(drift.x, -speed * (0.85 + 0.3 * random01(id, 3u)), drift.y);
  // World-fixed, moving with the rain, wrapped into the tile and column around the camera.
  vec3 start = vec3(random01(id, 0u) * 2.0 - 1.0, random01(id, 2u), random01(id, 1u) * 2.0 - 1.0) *
               vec3(radius, column, radius);
  vec3 p = start + velocity * t;
  p.xz = camera_pos.xz + mod(p.xz - camera_pos.xz + radius, 2.0 * radius) - radius;
  p.y = camera_pos.y + mod(p.y - camera_pos.y + 0.5 * column, column) - 0.5 * column;
  if (length(p.xz - camera_pos.xz) > radius) return;

  bool known;
  float ground = surface_height(p.xz, known);
  float below = ground - p.y;  // how far the drop has fallen through the surface
  float splash_time = 0.12;
  vec3 to_eye = camera_pos.xyz - p;
  float dist = length(to_eye);
  // A streak at least about a pixel wide at any distance, fainter as it widens.
  float pixel = dist * pixel_angle;
  float width = max(0.006, pixel);
  float alpha = 0.35 * min(1.0, 0.006 / width * 3.0);
  vec3 world;
  if (below > 0.0) {
    float age = below / -velocity.y;
    if (!known || age > splash_time) return;
    // A splash: a ring on the surface, spreading and fading.
    v_splash = 1;
    float grow = age / splash_time;
    float size = 0.03 + 0.07 * grow;
    vec3 right = normalize(cross(vec3(0.0, 1.0, 0.0), to_eye));
    if (dot(right, right) < 1e-6) right = vec3(1.0, 0.0, 0.0);
    vec3 up = normalize(cross(to_eye, right));
    vec2 c = vec2(corner.x, corner.y * 2.0 - 1.0);
    v_quad = c;
    world = vec3(p.x, ground + 0.02, p.z) + (right * c.x + up * c.y * 0.5) * size;
    alpha = 0.3 * (1.0 - grow);
  } else {
    vec3 axis = normalize(velocity);
    vec3 side = normalize(cross(axis, to_eye));
    float length_m = -velocity.y * rain_streak;
    world = p - axis * (corner.y * length_m) + side * (corner.x * width);
  }
  // Lit by the sky, the sun or moon, and the point lights near it (the lamps at night).
  vec3 light = ambient * 1.6 + sun_color * (0.08 * float(sun_up));
  for (int i = 0; i < point_light_count; ++i) light += point_lights[i].color * point_attenuation(length(point_lights[i].position - p), point_lights[i].range) * 0.8;
  v_color = tonemap(light * exposure * 0.9);
  v_alpha = alpha * clamp(dist / 1.5, 0.0, 1.0);  // drops at the lens would be huge blurs: fade them
  gl_Position = view_proj * vec4(world, 1.0);
}
