// The balloon pack: the balloon's meshes, merged as one tile (it moves as one), and its flight
// path as Blender keyframed it.
#include <limits>

#include "builder.h"

using nlohmann::json;

namespace meadow::cook {

namespace {

Built build_balloon(const SceneDesc& scene, const CookSettings& st) {
  Built b;
  b.report.file = pack::pack_file_name(pack::PackKind::Balloon);
  std::vector<SourceModel> models;
  {
    Stage s(b.report, "import");
    if (!import_all(scene.balloon_sources, models, b)) {
      b.ok = false;
      return b;
    }
  }
  pack::PackBuilder pack(pack::PackKind::Balloon);
  // One tile for the whole balloon: it moves as one.
  build_merged(models, std::numeric_limits<float>::max(), st, pack, b);
  std::vector<pack::PathSample> samples;
  for (const PathSampleDesc& d : scene.balloon_path) {
    pack::PathSample s{};
    for (int c = 0; c < 3; ++c) s.position[c] = d.position[c];
    s.rotation[0] = d.rotation.x;
    s.rotation[1] = d.rotation.y;
    s.rotation[2] = d.rotation.z;
    s.rotation[3] = d.rotation.w;
    samples.push_back(s);
  }
  pack::AnimationPath path{pack.add_string("balloon"), 0, uint32_t(samples.size()), scene.balloon_sample_rate,
                           scene.balloon_loops ? pack::kPathLoops : 0u, 0, {0, 0}};
  pack.add_row(path);
  pack.add_table<pack::PathSample>(samples);
  b.report.path_samples = samples.size();
  finish(pack, b);
  return b;
}

}  // namespace

// A scene's balloon group: its sources, sample rate, looping and path.
const PackBuilderSpec kBalloonPack{
    pack::PackKind::Balloon,
    [](const SceneDesc* scene) { return scene != nullptr && !scene->balloon_sources.empty(); },
    [](const SceneDesc* scene, const CookSettings&) { return scene->balloon_json; },
    [](const SceneDesc* scene, const CookSettings& st) { return build_balloon(*scene, st); }};

}  // namespace meadow::cook
