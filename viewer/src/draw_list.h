// The draw list: what one view draws, gathered from the packs for a frustum and a filter, then
// sorted into multi-draw-indirect commands, one run of commands per group (pack, geometry,
// material). The camera's passes, each shadow cascade and the rain occluder each gather their
// own list with the same code; the renderer binds a group's material and draws its run.
#pragma once

#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gl.h"
#include "gpu_pack.h"
#include "runtime/runtime.h"

namespace meadow::view {

// One drawn thing: a batch, placed. 64 bytes, matching the instance attributes.
struct InstanceRecord {
  float xform[12];
  uint32_t batch;
  float wind_phase;
  float wind_strength;
  uint32_t pad;
};
static_assert(sizeof(InstanceRecord) == 64);

struct DrawCommand {
  GLuint count, instance_count, first_index;
  GLint base_vertex;
  GLuint base_instance;
};

// Where a list is seen from and what it takes.
struct DrawView {
  glm::mat4 view_proj{1.0f};  // culls against this frustum
  glm::vec3 eye{0.0f};        // picks LODs (the camera's, for every list) and, by default, orders near to far
  float fov_y_radians = 1.0f;
  // A shadow view takes only casters whose shadow can fall where the camera looks: each
  // object's box, swept along `caster_sweep` (the light's direction times the longest shadow
  // kept), must meet the receivers' frustum. Off (an empty sweep) for the camera's own list.
  glm::mat4 receivers_view_proj{1.0f};
  glm::vec3 caster_sweep{0.0f};
  // Instances farther than this from the eye are left out (a shadow view: distant trees' shadows
  // are a few texels of the coarsest cascade, and their alpha-tested fill its largest cost).
  float instance_distance = INFINITY;
  std::span<const glm::mat4> rigs;  // where each mesh of the balloon pack is this frame (none: as modelled)
  // A dense forest's thinning (runtime/thinning.h) leaves out a crowd's whole trees too (the
  // shadow views), not only its far ones.
  bool thin_whole_trees = false;
  // A far shadow cascade: a dense stand casts from fewer of its trees (kThinKeepFar).
  bool far_cascade = false;
  // The frame's wind (FrameState::wind_strength, times each tree's own): a tree's box is widened
  // by the sway it gives (GpuPack::instance_sway times this) before it is culled. LODs and order
  // go by the box as cooked.
  float wind = 0.0f;
  // What orders the list near to far, so that the depth test rejects hidden fragments before
  // their alpha test: the eye by default; a shadow view orders from its light, whose depth it
  // draws: the sun's along the unit direction its light travels (order_along, which wins when
  // both are set), a lamp's out from its place (order_from). Neither changes what the view
  // draws: culling, the instance distance and LODs go by the eye.
  glm::vec3 order_along{0.0f};
  std::optional<glm::vec3> order_from;
  // Pack kinds the list takes, as bits (1 << PackKind); all by default.
  uint32_t pack_kinds = ~0u;
  bool takes(pack::PackKind k) const { return pack_kinds & (1u << unsigned(k)); }
};

struct DrawCounts {
  uint64_t triangles = 0, instances = 0;
  uint64_t culled = 0;  // batches and instances outside the view
  uint64_t thinned = 0;  // instances in the view left out of a dense forest (runtime/thinning.h)
  std::array<uint64_t, 4> instance_lods{};  // instances drawn at LOD 0, 1, 2, 3 or coarser
};

class DrawList {
 public:
  // A run of commands drawn by one multi-draw: one pack, geometry and material.
  struct Group {
    const GpuPack* pack;
    uint32_t geometry;  // Indices chunk
    uint32_t material;
    pack::AlphaMode mode;
    size_t first_command, command_count;
    uint64_t triangles;  // over all its commands' instances
  };

  // Gathers what `view` sees of `packs`: culled, LOD-chosen and sorted (opaque, then cutout,
  // then blended; groups nearest first, blended farthest first), then uploads the commands and
  // instance records to this list's own buffers.
  void gather(const std::map<std::string, GpuPack>& packs, const DrawView& view);

  const std::vector<Group>& groups() const { return groups_; }
  const DrawCounts& counts() const { return counts_; }
  GLuint instance_buffer() const { return instances_.id(); }
  GLuint indirect_buffer() const { return indirect_.id(); }

 private:
  std::vector<Group> groups_;
  DrawCounts counts_;
  gl::Buffer instances_, indirect_;
  GLsizeiptr instances_cap_ = 0, indirect_cap_ = 0;
};

}  // namespace meadow::view
