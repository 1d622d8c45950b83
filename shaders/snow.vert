// Snow: every flake from one instanced draw, as the rain's drops are (rain.vert): a world-fixed
// place from its instance id, the time and the seed, wrapped into the cylinder around the
// camera. Flakes fall slowly, each at its own speed, drift with the wind and sway on small
// loops as they tumble; each is a soft camera-facing disc. Where the sky occluder says one has
// reached a surface it is gone (it has joined the snow cover mesh.frag draws); none falls
// below a roof.
#include "frame.glsl"
#include "lighting.glsl"
#include "precipitation.glsl"

out vec2 v_quad;  // -1..1 across the disc
out vec3 v_color;
out float v_alpha;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
  vec2 corner = corners[gl_VertexID];
  uint id = uint(gl_InstanceID);
  v_quad = corner;
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the view: a flake that is not drawn
  if (float(id) >= snow_flakes) return;

  float t = time;
  // As with rain, most fill a small cylinder close around the camera, the rest the whole radius.
  float radius = id % 5u < 3u ? rain_radius * 0.3 : rain_radius;
  float column = rain_column;
  vec2 drift = wind_direction * (0.5 + 1.2 * wind_strength);
  vec3 velocity = vec3(drift.x, -snow_speed * (0.7 + 0.6 * random01(id, 3u)), drift.y);
  vec3 start = vec3(random01(id, 0u) * 2.0 - 1.0, random01(id, 2u), random01(id, 1u) * 2.0 - 1.0) *
               vec3(radius, column, radius);
  vec3 p = start + velocity * t;
  // Tumbling: a loop of a few decimetres, at each flake's own pace.
  float phase = random01_more(id, 0u) * 6.2831853, loop = 0.15 + 0.25 * random01_more(id, 1u);
  p.xz += loop * vec2(sin(t * 1.7 + phase), cos(t * 1.3 + phase * 1.7));
  p.xz = camera_pos.xz + mod(p.xz - camera_pos.xz + radius, 2.0 * radius) - radius;
  p.y = camera_pos.y + mod(p.y - camera_pos.y + 0.5 * column, column) - 0.5 * column;
  if (length(p.xz - camera_pos.xz) > radius) return;
  bool known;
  if (p.y < surface_height(p.xz, known)) return;  // landed

  vec3 to_eye = camera_pos.xyz - p;
  float dist = length(to_eye);
  // A flake of about 1.5 cm, at least about a pixel and a half across at any distance, fainter
  // as it widens.
  float size = max(0.015, 1.5 * dist * pixel_angle);
  float alpha = 0.9 * min(1.0, pow(0.015 / size, 1.5) * 2.0);
  vec3 right = normalize(cross(vec3(0.0, 1.0, 0.0), to_eye));
  if (dot(right, right) < 1e-6) right = vec3(1.0, 0.0, 0.0);
  vec3 up = normalize(cross(to_eye, right));
  vec3 world = p + (right * corner.x + up * corner.y) * size;
  // White, lit by the sky, the sun or moon, and the lamps near it.
  vec3 light = ambient * 2.2 + sun_color * (0.3 * float(sun_up));
  for (int i = 0; i < point_light_count; ++i) light += point_lights[i].color * point_attenuation(length(point_lights[i].position - p), point_lights[i].range);
  v_color = tonemap(light * 0.9 * exposure);
  v_alpha = alpha * clamp(dist / 1.0, 0.0, 1.0);  // at the lens a flake would be a huge blur
  gl_Position = view_proj * vec4(world, 1.0);
}
