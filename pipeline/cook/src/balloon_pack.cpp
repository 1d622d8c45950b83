// The balloon pack: every rig (animated object: the balloon, boats), each its meshes merged as
// one mesh (it moves as one) and its path as Blender keyframed it, the path naming its mesh.
#include <algorithm>
#include <limits>

#include "builder.h"

using nlohmann::json;

namespace meadow::cook {

namespace {

pack::PathSample path_sample(const PathSampleDesc& d) {
  pack::PathSample s{};
  for (int c = 0; c < 3; ++c) s.position[c] = d.position[c];
  s.rotation[0] = d.rotation.x;
  s.rotation[1] = d.rotation.y;
  s.rotation[2] = d.rotation.z;
  s.rotation[3] = d.rotation.w;
  return s;
}

Built build_balloon(const SceneDesc& scene, const CookSettings& st) {
  Built b;
  b.report.file = pack::pack_file_name(pack::PackKind::Balloon);
  std::vector<std::filesystem::path> sources;
  std::vector<std::string> model_rigs;  // each source's rig
  for (const RigDesc& rig : scene.rigs) {
    sources.insert(sources.end(), rig.sources.begin(), rig.sources.end());
    model_rigs.resize(sources.size(), rig.name);
  }
  std::vector<SourceModel> models;
  {
    Stage s(b.report, "import");
    if (!import_all(sources, models, b)) {
      b.ok = false;
      return b;
    }
  }
  pack::PackBuilder pack(pack::PackKind::Balloon);
  // One mesh a rig, untiled: each moves as one.
  const std::vector<std::string> meshes =
      build_merged(models, std::numeric_limits<float>::max(), st, pack, b, model_rigs);
  std::vector<pack::PathSample> samples;
  std::vector<pack::AnimationPath> paths;
  for (const RigDesc& rig : scene.rigs) {
    const auto m = std::find(meshes.begin(), meshes.end(), rig.name);
    // A rig whose triangles were all dropped keeps its path, moving nothing.
    const uint32_t mesh = m == meshes.end() ? pack::kNone : uint32_t(m - meshes.begin());
    const uint32_t flags =
        (rig.loops ? pack::kPathLoops : 0u) | (rig.sways ? pack::kPathSways : 0u);
    paths.push_back({pack.add_string(rig.name),
                     uint32_t(samples.size()),
                     uint32_t(rig.path.size()),
                     rig.sample_rate,
                     flags,
                     mesh,
                     {0, 0}});
    for (const PathSampleDesc& d : rig.path) samples.push_back(path_sample(d));
  }
  pack.add_table<pack::AnimationPath>(paths);
  pack.add_table<pack::PathSample>(samples);
  b.report.path_samples = samples.size();
  finish(pack, b);
  return b;
}

}  // namespace

// A scene's rigs: their sources, sample rates, looping, swaying and paths.
const PackBuilderSpec kBalloonPack{
    pack::PackKind::Balloon,
    [](const SceneDesc* scene) {
      return scene != nullptr && std::any_of(scene->rigs.begin(), scene->rigs.end(),
                                             [](const RigDesc& r) { return !r.sources.empty(); });
    },
    [](const SceneDesc* scene, const CookSettings&) { return scene->rigs_json; },
    [](const SceneDesc* scene, const CookSettings& st) { return build_balloon(*scene, st); }};

}  // namespace meadow::cook
