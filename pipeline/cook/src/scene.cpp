#include "meadow/cook/scene.h"

#include "meadow/cook/file_io.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace meadow::cook {

namespace {

// Reads typed values at JSON pointers and reports the first problem at each place.
class Reader {
 public:
  Reader(const std::string& file, Diagnostics& d) : file_(file), diags_(d) {}

  bool ok() const { return ok_; }
  void fail(const std::string& where, const std::string& msg) {
    diags_.error(file_, 0, "at " + (where.empty() ? std::string("/") : where) + ": " + msg);
    ok_ = false;
  }

  const json* child(const json& j, const std::string& where, const char* key, bool required) {
    if (!j.is_object()) {
      fail(where, "expected an object");
      return nullptr;
    }
    auto it = j.find(key);
    if (it == j.end()) {
      if (required) fail(where, std::string("missing \"") + key + "\"");
      return nullptr;
    }
    return &*it;
  }

  // A number within [lo, hi], checked before it becomes a float: one too large for a float
  // (1e39) would become infinity.
  bool to_float(const json& c, const std::string& where, float& v, float lo = -1e30f, float hi = 1e30f) {
    if (!c.is_number()) {
      fail(where, "expected a number");
      return false;
    }
    const double x = c.get<double>();
    if (!(x >= double(lo) && x <= double(hi))) {
      fail(where, "value " + c.dump() + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
      return false;
    }
    v = float(x);
    return true;
  }
  void number(const json& j, const std::string& where, const char* key, float& v, bool required = false,
              float lo = -1e30f, float hi = 1e30f) {
    const json* c = child(j, where, key, required);
    if (c) to_float(*c, where + "/" + key, v, lo, hi);
  }
  void boolean(const json& j, const std::string& where, const char* key, bool& v) {
    const json* c = child(j, where, key, false);
    if (!c) return;
    if (!c->is_boolean()) return fail(where + "/" + key, "expected true or false");
    v = c->get<bool>();
  }
  void string(const json& j, const std::string& where, const char* key, std::string& v, bool required = false) {
    const json* c = child(j, where, key, required);
    if (!c) return;
    if (!c->is_string() || c->get<std::string>().empty()) return fail(where + "/" + key, "expected a non-empty string");
    v = c->get<std::string>();
  }
  template <int N>
  void vec(const json& j, const std::string& where, const char* key, glm::vec<N, float>& v, bool required = false) {
    const json* c = child(j, where, key, required);
    if (!c) return;
    if (!c->is_array() || c->size() != N) return fail(where + "/" + key, "expected " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i)
      if (!to_float((*c)[i], where + "/" + key + "/" + std::to_string(i), v[i])) return;
  }
  void quat(const json& j, const std::string& where, const char* key, glm::quat& q) {
    glm::vec4 v(q.x, q.y, q.z, q.w);
    vec<4>(j, where, key, v);
    float len = glm::length(v);
    if (!(len > 1e-6f)) return fail(where + "/" + key, "rotation quaternion has zero length");
    v /= len;
    q = glm::quat(v.w, v.x, v.y, v.z);
  }
  fs::path file_path(const json& j, const std::string& where, const fs::path& dir) {
    if (!j.is_string() || j.get<std::string>().empty()) {
      fail(where, "expected a file name");
      return {};
    }
    std::string s = j.get<std::string>();
    for (char& c : s)
      if (c == '\\') c = '/';
    fs::path p = fs::path(s).is_absolute() ? fs::path(s) : dir / s;
    std::error_code ec;
    if (fs::is_directory(p, ec)) fail(where, "'" + s + "' is a folder, not a file");
    else if (!fs::is_regular_file(p, ec)) fail(where, "file '" + s + "' not found");
    return p.lexically_normal();
  }
  std::vector<fs::path> sources(const json& group, const std::string& where, const fs::path& dir) {
    std::vector<fs::path> out;
    const json* s = child(group, where, "sources", true);
    if (!s) return out;
    if (!s->is_array()) {
      fail(where + "/sources", "expected a list of files");
      return out;
    }
    for (size_t i = 0; i < s->size(); ++i) out.push_back(file_path((*s)[i], where + "/sources/" + std::to_string(i), dir));
    return out;
  }

 private:
  static std::string fmt(float v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  const std::string& file_;
  Diagnostics& diags_;
  bool ok_ = true;
};

// Where and why a document fails to parse: a SAX handler that builds nothing.
struct ParseError : nlohmann::json_sax<json> {
  size_t byte = 0;
  std::string message = "cannot parse";
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t position, const std::string&, const json::exception& e) override {
    byte = position;
    message = e.what();
    return false;
  }
};

// Reads the file and parses it as JSON; a syntax error is reported with its line.
bool read_scene_json(const fs::path& file, json& root, Diagnostics& diags) {
  const std::string name = file.string();
  std::string text, why;
  if (!read_file(file, text, why)) {
    diags.error(name, 0, "cannot open scene description: " + why);
    return false;
  }
  try {
    root = json::parse(text);
  } catch (const json::exception&) {
    // A syntax error, or a number too large for a double (1e999). nlohmann reports a byte
    // position (and for the latter not even that); artists want the line.
    ParseError e;
    json::sax_parse(text, &e);
    const size_t pos = std::min<size_t>(e.byte, text.size());
    const int line = 1 + int(std::count(text.begin(), text.begin() + long(pos > 0 ? pos - 1 : 0), '\n'));
    std::string msg = e.message;
    if (auto k = msg.find("syntax error"); k != std::string::npos) msg = msg.substr(k);
    else if (auto b = msg.find("] "); b != std::string::npos) msg = msg.substr(b + 2);  // "[json.exception...] "
    diags.error(name, line, msg);
    return false;
  }
  return true;
}

// The document's kind and schema version, then its name. False when it is not a scene this
// cooker reads, so nothing else in it is looked at.
bool parse_header(Reader& r, const json& root, const fs::path& file, SceneDesc& out) {
  if (!root.is_object()) {
    r.fail("", "the scene description must be a JSON object");
    return false;
  }
  std::string format;
  r.string(root, "", "format", format, true);
  if (!format.empty() && format != "meadow-scene") r.fail("/format", "expected \"meadow-scene\", got \"" + format + "\"");
  float version = 0;
  r.number(root, "", "version", version, true, 0.0f, 1e6f);
  if (r.ok() && int(version) != kSceneSchemaVersion)
    r.fail("/version", "schema version " + std::to_string(int(version)) + " is not supported (this cooker reads " +
                           std::to_string(kSceneSchemaVersion) + ")");
  if (!r.ok()) return false;
  out.name = file.parent_path().filename().string();
  r.string(root, "", "name", out.name);
  return true;
}

void parse_static_group(Reader& r, const json& groups, SceneDesc& out) {
  const json* s = r.child(groups, "/groups", "static", true);
  if (!s) return;
  if (!s->is_object()) return r.fail("/groups/static", "expected an object");  // told once
  out.static_sources = r.sources(*s, "/groups/static", out.dir);
  out.static_json = *s;
  // The ground's names are part of static_json, so static.mpk's key covers them.
  const json* g = r.child(*s, "/groups/static", "ground", false);
  if (!g) return;
  if (!g->is_array()) return r.fail("/groups/static/ground", "expected a list of object names");
  for (size_t i = 0; i < g->size(); ++i) {
    const json& o = (*g)[i];
    if (!o.is_string() || o.get<std::string>().empty())
      r.fail("/groups/static/ground/" + std::to_string(i), "expected an object name");
    else out.ground_objects.push_back(o.get<std::string>());
  }
}

// The list of object names at `key` of a tree prototype (at `where`), if it has one.
void parse_object_names(Reader& r, const json& proto, const std::string& where, const char* key,
                        std::vector<std::string>& names) {
  const json* objs = r.child(proto, where, key, false);
  if (!objs) return;
  if (!objs->is_array()) return r.fail(where + "/" + key, "expected a list of object names");
  for (const auto& o : *objs) {
    if (o.is_string()) names.push_back(o.get<std::string>());
    else r.fail(where + "/" + key, "expected object names");
  }
}

// Fills `index` with each prototype's position in out.prototypes, by name.
void parse_tree_prototypes(Reader& r, const json& trees, SceneDesc& out, std::map<std::string, uint32_t>& index) {
  const json* protos = r.child(trees, "/groups/trees", "prototypes", true);
  if (!protos) return;
  if (!protos->is_array() || protos->empty()) return r.fail("/groups/trees/prototypes", "expected a non-empty list");
  for (size_t i = 0; i < protos->size(); ++i) {
    const std::string w = "/groups/trees/prototypes/" + std::to_string(i);
    const json& j = (*protos)[i];
    TreePrototypeDesc p;
    r.string(j, w, "name", p.name, true);
    if (const json* src = r.child(j, w, "source", true)) p.source = r.file_path(*src, w + "/source", out.dir);
    parse_object_names(r, j, w, "objects", p.objects);
    parse_object_names(r, j, w, "far", p.far_objects);
    for (const std::string& f : p.far_objects)
      if (std::find(p.objects.begin(), p.objects.end(), f) != p.objects.end())
        r.fail(w + "/far", "object '" + f + "' is both the tree and its far form");
    if (index.count(p.name)) r.fail(w + "/name", "prototype '" + p.name + "' is defined twice");
    index[p.name] = uint32_t(out.prototypes.size());
    out.prototypes.push_back(std::move(p));
  }
}

TreeInstanceDesc parse_tree_instance(Reader& r, const json& j, const std::string& w,
                                     const std::map<std::string, uint32_t>& index) {
  TreeInstanceDesc d;
  std::string proto;
  r.string(j, w, "prototype", proto, true);
  if (!proto.empty()) {
    auto it = index.find(proto);
    if (it == index.end()) r.fail(w + "/prototype", "no prototype named '" + proto + "'");
    else d.prototype = it->second;
  }
  r.vec<3>(j, w, "position", d.position, true);
  r.quat(j, w, "rotation", d.rotation);
  if (const json* sc = r.child(j, w, "scale", false)) {
    float s = 1;
    if (!sc->is_number()) r.vec<3>(j, w, "scale", d.scale);
    else if (r.to_float(*sc, w + "/scale", s)) d.scale = glm::vec3(s);
  }
  if (j.is_object() && j.contains("wind_phase")) {
    float p = 0;
    r.number(j, w, "wind_phase", p);
    d.wind_phase = p;
  }
  return d;
}

void parse_trees_group(Reader& r, const json& groups, SceneDesc& out) {
  const json* t = r.child(groups, "/groups", "trees", false);
  if (!t) return;
  if (!t->is_object()) return r.fail("/groups/trees", "expected an object");  // told once
  out.trees_json = *t;
  std::map<std::string, uint32_t> index;
  parse_tree_prototypes(r, *t, out, index);
  const json* inst = r.child(*t, "/groups/trees", "instances", true);
  if (!inst) return;
  if (!inst->is_array()) return r.fail("/groups/trees/instances", "expected a list");
  for (size_t i = 0; i < inst->size(); ++i)
    out.trees.push_back(parse_tree_instance(r, (*inst)[i], "/groups/trees/instances/" + std::to_string(i), index));
}

// One rig's sources and path; `w`: where it is in the document.
void parse_rig(Reader& r, const json& j, const std::string& w, const fs::path& dir, RigDesc& rig) {
  rig.sources = r.sources(j, w, dir);
  r.boolean(j, w, "sway", rig.sways);
  const json* path = r.child(j, w, "path", true);
  if (!path) return;
  r.number(*path, w + "/path", "sample_rate", rig.sample_rate, true, 0.1f, 1000.0f);
  r.boolean(*path, w + "/path", "loop", rig.loops);
  const json* samples = r.child(*path, w + "/path", "samples", true);
  if (!samples) return;
  if (!samples->is_array() || samples->size() < 2) return r.fail(w + "/path/samples", "expected at least two samples");
  for (size_t i = 0; i < samples->size(); ++i) {
    const std::string at = w + "/path/samples/" + std::to_string(i);
    PathSampleDesc s;
    r.vec<3>((*samples)[i], at, "position", s.position, true);
    r.quat((*samples)[i], at, "rotation", s.rotation);
    rig.path.push_back(s);
  }
}

// The rigs list, then an older scene's balloon group: one rig named balloon that sways.
void parse_rigs(Reader& r, const json& groups, SceneDesc& out) {
  if (const json* rigs = r.child(groups, "/groups", "rigs", false)) {
    out.rigs_json["rigs"] = *rigs;
    if (!rigs->is_array()) return r.fail("/groups/rigs", "expected a list");  // told once
    for (size_t i = 0; i < rigs->size(); ++i) {
      const std::string w = "/groups/rigs/" + std::to_string(i);
      if (!(*rigs)[i].is_object()) {
        r.fail(w, "expected an object");
        continue;
      }
      RigDesc rig;
      r.string((*rigs)[i], w, "name", rig.name, true);
      for (const RigDesc& other : out.rigs)
        if (!rig.name.empty() && other.name == rig.name) r.fail(w + "/name", "a second rig named '" + rig.name + "'");
      parse_rig(r, (*rigs)[i], w, out.dir, rig);
      out.rigs.push_back(std::move(rig));
    }
  }
  const json* b = r.child(groups, "/groups", "balloon", false);
  if (!b) return;
  out.rigs_json["balloon"] = *b;
  if (!b->is_object()) return r.fail("/groups/balloon", "expected an object");  // told once
  RigDesc rig;
  rig.name = "balloon";
  rig.sways = true;
  for (const RigDesc& other : out.rigs)
    if (other.name == rig.name) r.fail("/groups/balloon", "a rig is named 'balloon' too");
  parse_rig(r, *b, "/groups/balloon", out.dir, rig);
  out.rigs.push_back(std::move(rig));
}

LightDesc parse_light(Reader& r, const json& j, const std::string& w) {
  LightDesc l;
  std::string type;
  r.string(j, w, "name", l.name);
  r.string(j, w, "type", type, true);
  if (type == "sun" || type == "directional") l.type = pack::LightType::Directional;
  else if (type == "point") l.type = pack::LightType::Point;
  else if (type == "spot") l.type = pack::LightType::Spot;
  else if (!type.empty()) r.fail(w + "/type", "unsupported light type '" + type + "' (sun, point or spot)");
  r.vec<3>(j, w, "color", l.color);
  r.number(j, w, "intensity", l.intensity, false, 0.0f, 1e6f);
  r.vec<3>(j, w, "position", l.position, l.type != pack::LightType::Directional);
  r.vec<3>(j, w, "direction", l.direction, l.type != pack::LightType::Point);
  r.number(j, w, "range", l.range, false, 0.01f, 1e5f);
  r.number(j, w, "inner_cone", l.inner_cone_deg, false, 0.0f, 90.0f);
  r.number(j, w, "outer_cone", l.outer_cone_deg, false, 0.0f, 90.0f);
  r.boolean(j, w, "night_only", l.night_only);
  if (l.night_only && l.type == pack::LightType::Directional)
    r.fail(w + "/night_only", "a sun cannot be night only (the night has its own moon)");
  if (l.type != pack::LightType::Point && glm::length(l.direction) < 1e-6f)
    r.fail(w + "/direction", "direction has zero length");
  return l;
}

void parse_lights(Reader& r, const json& root, SceneDesc& out) {
  const json* lights = r.child(root, "", "lights", false);
  if (!lights) return;
  if (!lights->is_array()) return r.fail("/lights", "expected a list");
  for (size_t i = 0; i < lights->size(); ++i)
    out.lights.push_back(parse_light(r, (*lights)[i], "/lights/" + std::to_string(i)));
}

EmitterDesc parse_emitter(Reader& r, const json& j, const std::string& w) {
  EmitterDesc e;
  std::string kind;
  r.string(j, w, "name", e.name);
  r.string(j, w, "kind", kind, true);
  if (kind == "smoke") e.kind = pack::EmitterKind::Smoke;
  else if (kind == "fire") e.kind = pack::EmitterKind::Fire;
  else if (!kind.empty())
    r.fail(w + "/kind", "emitter '" + e.name + "': unsupported kind '" + kind + "' (smoke or fire)");
  r.vec<3>(j, w, "position", e.position, true);
  r.number(j, w, "rate", e.rate, false, 0.01f, pack::kMaxEmitterRate);
  r.number(j, w, "size", e.size, false, 0.01f, pack::kMaxEmitterSize);
  return e;
}

// Smoke and fire: optional, a scene without them has none.
void parse_emitters(Reader& r, const json& root, SceneDesc& out) {
  const json* emitters = r.child(root, "", "emitters", false);
  if (!emitters) return;
  if (!emitters->is_array()) return r.fail("/emitters", "expected a list");
  if (emitters->size() > pack::kMaxEmitters)
    return r.fail("/emitters", std::to_string(emitters->size()) + " emitters; a scene has at most " +
                                   std::to_string(pack::kMaxEmitters) + " (the viewer draws them in one draw)");
  for (size_t i = 0; i < emitters->size(); ++i)
    out.emitters.push_back(parse_emitter(r, (*emitters)[i], "/emitters/" + std::to_string(i)));
}

void parse_tour(Reader& r, const json& root, SceneDesc& out) {
  const json* tour = r.child(root, "", "tour", false);
  if (!tour) return;
  r.number(*tour, "/tour", "speed", out.tour_speed, false, 0.01f, 1000.0f);
  const json* wps = r.child(*tour, "/tour", "waypoints", true);
  if (!wps) return;
  if (!wps->is_array() || wps->size() < 2) return r.fail("/tour/waypoints", "a tour needs at least two waypoints");
  for (size_t i = 0; i < wps->size(); ++i) {
    const std::string w = "/tour/waypoints/" + std::to_string(i);
    WaypointDesc d;
    r.vec<3>((*wps)[i], w, "position", d.position, true);
    r.vec<3>((*wps)[i], w, "target", d.target, true);
    out.tour.push_back(d);
  }
}

void parse_sky(Reader& r, const json& root, SceneDesc& out) {
  const json* sky = r.child(root, "", "sky", false);
  if (!sky) return;
  static const char* kFaces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (const char* which : {"day", "night"}) {
    const json* faces = r.child(*sky, "/sky", which, false);
    if (!faces) continue;
    std::array<fs::path, 6> paths;
    for (int f = 0; f < 6; ++f)
      if (const json* p = r.child(*faces, std::string("/sky/") + which, kFaces[f], true))
        paths[f] = r.file_path(*p, std::string("/sky/") + which + "/" + kFaces[f], out.dir);
    (std::string(which) == "day" ? out.sky_day : out.sky_night) = paths;
  }
  r.vec<3>(*sky, "/sky", "day_ambient", out.day_ambient);
  r.vec<3>(*sky, "/sky", "night_ambient", out.night_ambient);
  r.vec<3>(*sky, "/sky", "moon_color", out.moon_color);
  r.boolean(*sky, "/sky", "start_at_night", out.start_at_night);
}

// Fog, haze, rain and wind.
void parse_weather(Reader& r, const json& root, SceneDesc& out) {
  if (const json* fog = r.child(root, "", "fog", false)) {
    r.boolean(*fog, "/fog", "enabled", out.fog_enabled);
    r.number(*fog, "/fog", "density", out.fog_density, false, 0.0f, 10.0f);
    r.number(*fog, "/fog", "density_step", out.fog_density_step, false, 0.0f, 10.0f);
    r.vec<3>(*fog, "/fog", "color", out.fog_color);
  }
  if (const json* haze = r.child(root, "", "haze", false))
    r.number(*haze, "/haze", "distance", out.haze_distance, false, 0.0f, 1e7f);
  if (const json* rain = r.child(root, "", "rain", false)) {
    r.boolean(*rain, "/rain", "enabled", out.rain_enabled);
    float drops = float(out.rain_drops);
    r.number(*rain, "/rain", "drops", drops, false, 0.0f, 1e6f);
    out.rain_drops = uint32_t(drops);
    r.number(*rain, "/rain", "speed", out.rain_speed, false, 0.0f, 1000.0f);
    r.number(*rain, "/rain", "radius", out.rain_radius, false, 0.1f, 10000.0f);
  }
  if (const json* wind = r.child(root, "", "wind", false)) {
    r.number(*wind, "/wind", "strength", out.wind_strength, false, 0.0f, 10.0f);
    // The trees sway by it, so their pack's key covers it (a trees group that is not an
    // object is an error already told).
    if (out.trees_json.is_object() || out.trees_json.is_null()) out.trees_json["wind"] = *wind;
  }
}

// The box the camera stays in: both corners, each axis ordered. Only checked for order when
// everything read so far is good.
void parse_camera_bounds(Reader& r, const json& cam, SceneDesc& out) {
  const json* b = r.child(cam, "/camera", "bounds", false);
  if (!b) return;
  glm::vec3 lo(0.0f), hi(0.0f);
  const bool ok_before = r.ok();
  r.vec<3>(*b, "/camera/bounds", "min", lo, true);
  r.vec<3>(*b, "/camera/bounds", "max", hi, true);
  static const char* kAxis[3] = {"x", "y", "z"};
  bool ordered = true;
  for (int c = 0; c < 3 && ok_before && r.ok(); ++c)
    if (lo[c] > hi[c]) {
      r.fail("/camera/bounds/min/" + std::to_string(c), std::string("min ") + kAxis[c] + " " + json(lo[c]).dump() +
                                                             " is greater than max " + kAxis[c] + " " +
                                                             json(hi[c]).dump());
      ordered = false;
    }
  if (ok_before && r.ok() && ordered) out.camera_bounds = std::pair{lo, hi};
}

void parse_camera(Reader& r, const json& root, SceneDesc& out) {
  const json* cam = r.child(root, "", "camera", false);
  if (!cam) return;
  r.vec<3>(*cam, "/camera", "position", out.camera_position);
  r.vec<3>(*cam, "/camera", "target", out.camera_target);
  r.number(*cam, "/camera", "fov_y", out.fov_y, false, 1.0f, 179.0f);
  r.number(*cam, "/camera", "near", out.near_plane, false, 1e-4f, 1e4f);
  r.number(*cam, "/camera", "far", out.far_plane, false, 1e-3f, 1e7f);
  r.number(*cam, "/camera", "speed", out.move_speed, false, 0.0f, 1e4f);
  if (out.far_plane <= out.near_plane) r.fail("/camera/far", "far must be greater than near");
  r.number(*cam, "/camera", "clearance", out.camera_clearance, false, 0.0f, 1e4f);
  parse_camera_bounds(r, *cam, out);
}

}  // namespace

bool parse_scene(const fs::path& file, SceneDesc& out, Diagnostics& diags) {
  json root;
  if (!read_scene_json(file, root, diags)) return false;
  const std::string name = file.string();  // the Reader keeps a reference to it
  Reader r(name, diags);
  out.file = file;
  out.dir = file.parent_path();
  if (!parse_header(r, root, file, out)) return false;

  const json* groups = r.child(root, "", "groups", true);
  if (!groups) return false;
  parse_static_group(r, *groups, out);
  parse_trees_group(r, *groups, out);
  parse_rigs(r, *groups, out);

  // Everything below goes into the scene pack.
  out.scene_json = root;
  out.scene_json.erase("groups");
  parse_lights(r, root, out);
  parse_emitters(r, root, out);
  parse_tour(r, root, out);
  parse_sky(r, root, out);
  parse_weather(r, root, out);
  parse_camera(r, root, out);
  return r.ok();
}

}  // namespace meadow::cook
