// Blinn-Phong in linear light: the key light (sun or moon) with cascaded shadows, coloured point
// lights with a smooth range falloff, emission, wet surfaces, height fog. The framebuffer
// converts to sRGB.
// In solid mode a depth prepass (depth_opaque.frag, depth_cutout.frag) has decided what is
// visible, alpha cutout included, and this pass runs with depth test EQUAL. There is no
// discard here, so the test runs before the shader (early fragment tests): each visible
// fragment is shaded once, and nothing hidden.
layout(early_fragment_tests) in;
#include "frame.glsl"
MEADOW_PASS_UNIFORMS
MEADOW_MATERIAL_UNIFORMS
MEADOW_COUNT_SHADED
#include "lighting.glsl"
#include "shadows.glsl"
#include "lamp_shadows.glsl"
#include "fog.glsl"
#include "sky.glsl"
#include "sky_occluder.glsl"
#include "water.glsl"
layout(binding = MEADOW_TEX_SKY_OCCLUDER) uniform sampler2DShadow u_sky_occluder;  // compared
layout(binding = MEADOW_TEX_FOREST_SHADE) uniform sampler2D u_forest_shade;

// What a glossy surface (water, glass, wet ground) mirrors of the sky, by Schlick's Fresnel term:
// little head-on, much at grazing angles, as a lake seen across the valley. Rough surfaces
// mirror nothing; their specular lobe stands for it.
// How glossy a surface's mirror is, 0 (rough: rough_reflection) .. 1 (sharp: sky_reflection).
float mirror_gloss(float shininess) {
  return clamp((log2(shininess) - 7.0) / 3.0, 0.0, 1.0);
}

vec3 sky_reflection(vec3 n, vec3 v, float shininess, float spec_strength) {
  float gloss = mirror_gloss(shininess);
  if (gloss <= 0.0 || has_day_sky == 0) return vec3(0.0);
  vec3 r = reflect(-v, n);
  r.y = abs(r.y);  // the cube's lower half is ground (haze painted in for the eye): mirror the sky
  float lod = (1.0 - gloss) * 6.0;
  vec3 sky_color = mix(textureLod(u_sky_day, r, lod).rgb, textureLod(u_sky_night, r, lod).rgb, night);
  // Low over the horizon a surface in the valley mirrors the hills around it, not the sky: the
  // light the ground reflects stands for them.
  sky_color = mix(sky_light_valid != 0 ? ground_bounce : ambient * 0.2, sky_color, smoothstep(0.03, 0.3, r.y));
  float fresnel = 0.04 + 0.96 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
  return sky_color * (gloss * 0.5 * min(spec_strength, 1.0) * fresnel);
}

// What a rough surface mirrors of its surroundings, as Blender's Principled BSDF does (a roof's
// tiles seen across the valley take on the sky's grey-blue): the light of the sky and the
// ground around the mirror direction (the spherical harmonics' irradiance stands for the sky
// blurred by a rough lobe), weighted by the lobe's integral over the hemisphere, from
// an analytic fit of the split-sum scale and bias on F0 (Karis 2014). Blender's specular s is
// F0 = 0.08 s; its OBJ exporter writes roughness r as Ns = 1000 (1 - r)^2 (a glTF material's
// Ns and specular, as the cooker derives them, read rougher and duller here than they are).
// Glossy surfaces (water, glass) mirror the sharp sky of sky_reflection() instead: this fades
// out fast as that fades in, from a roughness of about 0.6.
vec3 rough_reflection(vec3 n, vec3 v, float shininess, float spec_strength) {
  float rough = 1.0 - mirror_gloss(shininess);
  if (rough <= 0.0) return vec3(0.0);
  float roughness = exporter_roughness(shininess);
  float nv = max(dot(n, v), 1e-3);
  vec4 r4 = roughness * vec4(-1.0, -0.0275, -0.572, 0.022) + vec4(1.0, 0.0425, 1.04, -0.04);
  float a004 = min(r4.x * r4.x, exp2(-9.28 * nv)) * r4.x + r4.y;
  vec2 scale_bias = vec2(-1.04, 1.04) * a004 + r4.zw;
  // The fit's bias dips a little below zero for rough surfaces seen head-on.
  float weight = max(0.08 * min(spec_strength, 1.0) * scale_bias.x + scale_bias.y, 0.0);
  return ambient_light(reflect(-v, n)) * (weight * rough * rough * rough * rough);
}

layout(location = MEADOW_VARY_WORLD) in vec3 v_world;
layout(location = MEADOW_VARY_NORMAL) in vec3 v_normal;
layout(location = MEADOW_VARY_UV) in vec2 v_uv;
layout(location = MEADOW_VARY_CANOPY) in float v_canopy;
out vec4 frag;

#ifdef MEADOW_EDGES
// Wireframe and points: the triangle's corners (mesh_edges.geom), and which of its fragments
// are lit: those within about a pixel of an edge (u_edge_mode 1) or of a corner (2); the rest
// take the surface's own colour, dimmed and unlit.
layout(location = MEADOW_VARY_CORNER) in vec3 v_corner;
layout(location = 0) uniform int u_edge_mode;

// How far this fragment lies from its triangle's nearest edge, or corner, in pixels. A
// barycentric coordinate is 0 along the edge opposite its corner and 1 at the corner; its change
// per pixel turns the distance to either into pixels (for a corner, along the direction the
// coordinate rises: a thin triangle's corner reaches a little further along its length).
float pixels_from_edge() {
  vec3 per_pixel = max(fwidth(v_corner), vec3(1e-7));
  vec3 d = (u_edge_mode == 1 ? v_corner : 1.0 - v_corner) / per_pixel;
  return min(d.x, min(d.y, d.z));
}
#endif

// How open to the sky this point is, 0 (under a roof) .. 1: whether the first surface seen from
// straight above (the sky occluder, around the camera) lies a metre or more over the point (a
// roof, not the slope of the ground beside it), compared around the point so eaves and doorways
// get partial sky. Beyond the occluder's square everything is open.
float open_sky(vec3 p) {
  vec3 c;
  if (!sky_occluder_at(p, c)) return 1.0;
  // Four taps half a metre around the point, each a hardware 2x2 comparison.
  vec2 d = vec2(0.5 / (2.0 * sky_occluder_half));  // half a metre, in the map's units
  float ref = c.z - 1.0 / sky_occluder_range;
  return 0.25 * (texture(u_sky_occluder, vec3(c.xy + vec2(d.x, d.y), ref)) +
                 texture(u_sky_occluder, vec3(c.xy + vec2(-d.x, d.y), ref)) +
                 texture(u_sky_occluder, vec3(c.xy + vec2(d.x, -d.y), ref)) +
                 texture(u_sky_occluder, vec3(c.xy + vec2(-d.x, -d.y), ref)));
}

// How much a roof close overhead hides of the sky a wall looks out at: 1 where the first surface
// from straight above, a third of a metre out in front of the face, lies 0.1 to 0.6 m over the
// point (the top of a wall under its eaves), falling to 0 where it lies 1.4 m or more over it,
// or a few centimetres or less, or nothing does. The sky a wall sees past an overhang grows
// with the depth below it; face_open, judged a metre out (past a 0.5 m overhang), does not see
// the overhang at all.
// Each of the map's four nearest texels gives its height over the point, and so a cover that
// changes smoothly with it; the four are blended by where the point lies between them. (A
// comparison each, as the hardware makes them, changed in steps: a roof's edge climbs a gable
// about 10 cm a texel, which showed as stairs in the shade under it.) At a roof's edge the
// blend gives partial cover, as the comparisons did.
layout(binding = MEADOW_TEX_SKY_HEIGHTS) uniform sampler2D u_sky_heights;  // the same map, as depths
float eaves_cover(vec3 p, vec3 out_dir) {
  vec3 c;
  if (!sky_occluder_at(p + out_dir * 0.33, c)) return 0.0;
  vec2 size = vec2(textureSize(u_sky_heights, 0));
  vec2 texels = c.xy * size - 0.5;
  vec2 f = fract(texels);
  // textureGather's order: texels (0,1), (1,1), (1,0), (0,0) of the 2x2 footprint.
  vec4 over = (c.z - textureGather(u_sky_heights, (floor(texels) + 1.0) / size)) * sky_occluder_range;  // metres
  vec4 cover = smoothstep(0.02, 0.1, over) * clamp((1.4 - over) / 0.8, 0.0, 1.0);
  return mix(mix(cover.w, cover.z, f.x), mix(cover.x, cover.y, f.x), f.y);
}

// How open this point is in its tree's crown (0 .. 1; 1 for anything not in one): a leaf's is
// mesh.vert's canopy_openness. A trunk where it stands in the crown is as open as the leaves on
// the crown's axis at its height; below the crown it sees the sky around (forest_open shades what
// the crowns overhead take), changing over a fifth of a half height either side of its bottom.
float crown_openness() {
  if (v_canopy >= 0.0) return v_canopy;
  float y = v_canopy + MEADOW_TRUNK_CANOPY;
  return mix(0.45 * (0.5 + 0.5 * clamp(y, -1.0, 1.0)), 1.0, 1.0 - smoothstep(-1.2, -0.8, y));
}

// How much of the sky the forest's crowns leave open over this point (runtime/canopy.h,
// forest_shade): what reaches the ground under them, fading to all of it at the canopy's top.
float forest_open() {
  if (forest_inv_extent.x == 0.0) return 1.0;
  vec3 s = texture(u_forest_shade, (v_world.xz - forest_corner) * forest_inv_extent).xyz;
  float under = clamp((s.z - v_world.y) / max(s.z - s.y, 1.0), 0.0, 1.0);
  return mix(1.0, s.x, under);
}

// How much snow lies here: on what faces up (the upper leaves of a crown too) and lies open to
// the sky (not under a roof or a tree's crown: `open` says), settling in patches first (a
// value noise of about a metre picks where) until the cover is whole. None on water.
float snow_on(vec3 n, float open, int mode) {
  if (snow_cover <= 0.0) return 0.0;
  float up = smoothstep(0.45, 0.8, n.y);
  // Leaves hold less than a roof: some green shows through even at the crown's top.
  if (mode == MEADOW_ALPHA_CUTOUT) up = 0.8 * max(up, smoothstep(0.4, 0.8, v_canopy));
  vec2 cell = floor(v_world.xz), f = fract(v_world.xz);
  f = f * f * (3.0 - 2.0 * f);
  float noise = mix(mix(water_hash(cell), water_hash(cell + vec2(1, 0)), f.x),
                    mix(water_hash(cell + vec2(0, 1)), water_hash(cell + vec2(1, 1)), f.x), f.y);
  float settled = clamp((snow_cover - 0.5 * noise) / 0.5, 0.0, 1.0);
  return settled * up * open;
}

// How wet the surface is: the weather's wetness where rain reaches it, more on faces turned up.
float surface_wetness(vec3 n, float open) {
  return wetness * open * mix(0.35, 1.0, clamp(n.y, 0.0, 1.0));
}

// The sun's highlight on a cutout card (leaves, needles, a far form), whose one normal stands for
// many leaves facing every way. With a lobe of exponent 12 at blinn_phong's quarter of the
// specular strength head-on, a leaf card's peak (0.2 x 0.25 x 2.5 of the sun's light over pi)
// outshone the leaves' own green (about 0.1 in green, 0.02 in red), so every card whose normal
// met the half vector took the sun's colour all over: the pale grey cards of forests seen from
// above, the grey-beige patches on crowns at dusk, on front and back faces alike. Blender's
// leaves (roughness 0.7, specular 0.2) reflect a third of that head-on (its F0 is 0.08 s, not
// 0.25 s) over a lobe about twice as wide (a Blinn-Phong exponent of about 6); exponent 4 stands
// for that lobe spread over the leaves' orientations around the card's. (Cycles's view from 50 m
// over the forest's corner, SSIM(1/4) and MAD: 0.753 and 17.1 before, 0.806 and 14.9 after.)
void cutout_sheen(inout float shininess, inout float spec_strength) {
  shininess = min(shininess, 4.0);
  spec_strength *= 0.32;
}

void main() {
  if (count_shaded != 0 && pass_mirror == 0) atomicCounterIncrement(shaded_fragments);
  vec4 base = material.base_color;
  if (material.textured != 0) base *= texture(u_base, v_uv);
  int mode = material.alpha_mode;

  vec3 n = normalize(v_normal);
  // Double-sided leaves and cards: a back face mirrors its normal through the face's plane. For
  // a flat card that is the same as negating it; a far form's normals lean up (a crown's leaves
  // face every way) and keep leaning up from behind. (Derivatives outside the branch: they need
  // uniform control flow.)
  vec3 face = cross(dFdx(v_world), dFdy(v_world));
  if (!gl_FrontFacing) {
    float len2 = dot(face, face);
    n = len2 > 1e-20 ? reflect(n, face * inversesqrt(len2)) : -n;
  }
#ifdef MEADOW_EDGES
  // Only after the derivatives above (texture LOD, the face), which need the pixels around this
  // one; what follows samples textures without mips or at an explicit level. A line about a pixel
  // and a half wide where two triangles share an edge; a dot about three pixels across.
  if (pixels_from_edge() > (u_edge_mode == 1 ? 0.75 : 1.5)) {
    frag = vec4(base.rgb * 0.12, mode == MEADOW_ALPHA_BLEND ? base.a : 1.0);
    return;
  }
#endif
  vec3 to_eye = pass_eye - v_world;
  float dist = length(to_eye);
  vec3 v = to_eye / max(dist, 1e-4);
  float shininess = max(material.shininess, 1.0);
  float spec_strength = material.specular_strength;
  // A cutout card's flat normal stands for many leaves facing every way: a narrow lobe would
  // light whole cards at once. They get a broad, dim sheen instead (cutout_sheen).
  if (mode == MEADOW_ALPHA_CUTOUT) cutout_sheen(shininess, spec_strength);
  // The lake the reflection pass mirrored: its waves light it, and it shows that mirror.
  bool water = is_water(material.shininess, mode, n);
  bool mirror = water && on_mirror(v_world);
  if (mirror) n = water_normal(v_world.xz);

  // The surroundings a rough surface mirrors, as it is dry: the water film's gloss is the sun's
  // lobe below (mirroring the grey rain sky as well washed the whole wet valley out).
  vec3 mirrored = rough_reflection(n, v, shininess, spec_strength);

  // Wet: darker (water fills the surface's pores) and glossier (a film of water on top).
  float open = open_sky(v_world);
  float wet = wetness > 0.0 ? surface_wetness(n, open) : 0.0;
  base.rgb *= mix(1.0, 0.55, wet);
  shininess = mix(shininess, max(shininess, 64.0), wet);
  spec_strength = mix(spec_strength, max(spec_strength, 0.5), wet);
  // Snow covers it: white, matte.
  // None on water, whether or not the reflection pass mirrors it this frame.
  float snowy = water || snow_cover <= 0.0 ? 0.0 : snow_on(n, open * forest_open(), mode);
  base.rgb = mix(base.rgb, vec3(0.86, 0.88, 0.92), snowy);
  shininess = mix(shininess, 8.0, snowy);
  spec_strength = mix(spec_strength, 0.2, snowy);

  // In a tree's crown the leaves around shade the sky's light: from 0.15 of it at the crown's
  // bottom centre and about a third at its heart to a half (top) .. four fifths (upper rim) on
  // its outside (mesh.vert's canopy_openness). They shade the sun too, but that the shadow maps
  // do, leaf by leaf (their casters are alpha-tested): the same term again made forests a quarter
  // darker than Cycles's. It stands in for them only where they do not reach.
  float canopy = mix(0.15, 1.0, crown_openness());
  float sun_canopy = mix(canopy, 1.0, shadow_maps_reach(v_world));
  // Under a roof the sky's light comes in only from the sides.
  // A face sees the sky over the ground a metre out in front of it: one inside a barn sees the
  // roof. A metre out is past the eaves, though: close under them a wall gets 0.4 of its sky
  // (Cycles: 84/255 there against 135 lower on the house's east face, both in the sun's
  // shadow). Only faces that stand up: on the ground the step out is short and the slope beside
  // a point would count as a roof.
  vec3 out_dir = vec3(n.x, 0.0, n.z);
  float face_open = open_sky(v_world + out_dir);
  if (abs(n.y) < 0.5) face_open *= 1.0 - 0.8 * eaves_cover(v_world, normalize(out_dir));
  float sky_seen = mix(0.25, 1.0, face_open) * canopy * forest_open();
  vec3 color = ambient_light(n) * sky_seen * base.rgb * principled_diffuse_ambient(clamp(abs(dot(n, v)), 0.0, 1.0), shininess);
  if (sun_up != 0) {
    vec3 l = normalize(-sun_dir);
    float ndl = dot(n, l);
    if (ndl > 0.0) {
      vec3 lit = water ? water_sun(base.rgb, n, l, v, shininess, spec_strength) : blinn_phong(base.rgb, n, l, v, shininess, spec_strength);
      color += sun_canopy * sun_color * kInvPi * sun_shadow(v_world, n, ndl) * lit;
    }
  }
  for (int i = 0; i < point_light_count; ++i) {
    vec3 d = point_lights[i].position - v_world;
    float r = length(d);
    float atten = point_attenuation(r, point_lights[i].range);
    if (atten <= 0.0) continue;
    vec3 l = d / max(r, 1e-4);
    float ndl = dot(n, l);
    if (ndl > 0.0)
      color += point_lights[i].color * kInvPi * atten * lamp_shadow(i, v_world, n, ndl) * blinn_phong(base.rgb, n, l, v, shininess, spec_strength);
  }
  // A lightning flash lights the whole valley, from the bolt's side and from the lit clouds.
  if (flash > 0.0)
    color += flash_color * flash * kInvPi * base.rgb * (0.35 * sky_seen + 0.65 * max(dot(n, -flash_direction), 0.0));
  color += mirror ? planar_reflection(v_world, n, v, shininess, spec_strength) : sky_reflection(n, v, shininess, spec_strength);
  color += mirrored * sky_seen;
  color += material.emissive;
  // The air between: far land fades into the sky behind it, blurred (no stars in the haze). In
  // the mirror's view, the air between this point and the water (the water's own shading adds
  // the rest of the way).
  float air = dist, air_from = camera_pos.y;
  if (pass_mirror != 0) {
    air *= clamp((v_world.y - reflection_height) / max(v_world.y - pass_eye.y, 1e-4), 0.0, 1.0);
    air_from = reflection_height;
  }
  if (haze_inv_distance > 0.0) color = mix(color, sky_light(-v, 4.0, false), haze_amount(air));
  if (fog_density > 0.0) color = mix(color, fog_color_towards(-v), fog_amount_from(air_from, air, v_world.y));
  // The mirror's view keeps linear light (the water it is read on takes the tone curve).
  float alpha = mode == MEADOW_ALPHA_BLEND ? base.a : 1.0;
  frag = pass_mirror != 0 ? vec4(color, alpha) : vec4(tonemap(color * exposure), alpha);
}
