// What the renderer measured of a frame: counts, and per pass its times and fragments (when
// measuring). No GL here, so the stats log and its tests need no context.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace meadow::view {

struct PassStats {
  std::string name;
  double gpu_ms = 0, cpu_ms = 0;
  uint64_t fs_invocations = 0;  // pipeline statistic; 0 if unknown
  uint64_t draw_calls = 0;
};

struct FrameStats {
  uint64_t draw_calls = 0;
  uint64_t triangles = 0;
  uint64_t instances = 0;
  uint64_t culled = 0;  // batches and instances outside the view
  uint64_t thinned = 0;   // instances in the view left out of a dense forest far away (runtime/thinning.h)
  std::array<uint64_t, 4> instance_lods{};  // of those drawn: at LOD 0, 1, 2, 3 or coarser
  // Fragment shader invocations of the passes that draw the camera's picture (pipeline
  // statistics; 0 if unknown), and the part of them in the depth prepass. What a driver counts
  // differs: a GPU counts fragments that reach the shader after the early depth test; llvmpipe
  // counts every rasterized one.
  uint64_t fs_invocations = 0, fs_invocations_prepass = 0;
  // Fragments the lighting and sky shaders actually ran for (an atomic counter in them,
  // behind early fragment tests): the shading work, the same on every driver.
  uint64_t fragments_shaded = 0;
  std::vector<PassStats> passes;  // in the order they ran (when measuring)
};

}  // namespace meadow::view
