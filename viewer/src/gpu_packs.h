// The packs on the GPU, by key (their file names): each pack's buffers, vertex arrays, batch and
// material tables and textures, built when it is given, and its texture mips streamed in
// afterwards, the smallest first over every pack, within a budget of bytes a frame. The renderer
// owns one; its passes and draw lists read the packs through all().
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gpu_pack.h"

namespace meadow::view {

class GpuPacks {
 public:
  // The GL's limits the packs are built for: the uniform buffer offset alignment (each
  // material's slot in its pack's buffer) and the anisotropy textures are made with (1: none);
  // `thinning`: trees packs rank their instances for thinning (runtime/thinning.h);
  // `alpha_masks`: cutout materials' textures get an alpha mask for the depth passes
  // (GpuTexture::mask), which pays on a software renderer only (a GPU decodes blocks as it
  // samples them).
  void init(GLint ubo_align, float anisotropy, bool thinning, bool alpha_masks) {
    ubo_align_ = ubo_align;
    anisotropy_ = anisotropy;
    thinning_ = thinning;
    alpha_masks_ = alpha_masks;
  }
  // Builds `loaded` on the GPU under `key`, replacing any pack of that key. Geometry and tables
  // are uploaded now; texture mips are queued.
  void set(const std::string& key, std::unique_ptr<LoadedPack> loaded);
  // Removes the pack of that key and its queued mips; its kind, or none if there was none.
  std::optional<pack::PackKind> remove(const std::string& key);
  std::vector<std::string> keys() const;
  // Uploads queued texture mips until `budget` bytes are spent (at least one mip when any is
  // queued); returns the bytes uploaded.
  uint64_t upload(uint64_t budget);
  bool uploads_pending() const { return !mip_jobs_.empty(); }
  uint64_t bytes_uploaded() const { return bytes_uploaded_; }

  const std::map<std::string, GpuPack>& all() const { return packs_; }
  const GpuPack* find(const std::string& key) const {
    auto it = packs_.find(key);
    return it == packs_.end() ? nullptr : &it->second;
  }

 private:
  struct MipJob {
    std::string pack;
    uint32_t texture;
    uint32_t mip;
    uint64_t bytes;
  };
  void make_geometry(GpuPack& g, LoadedPack& source);
  void make_tables(GpuPack& g, const pack::Pack& p);
  void make_textures(GpuPack& g, const pack::Pack& p, const std::string& key);
  void look_up(GpuPack& g, const pack::Pack& p) const;
  void upload_mip(GpuPack& p, uint32_t t, uint32_t mip);

  GLint ubo_align_ = 256;
  float anisotropy_ = 1.0f;
  bool thinning_ = true;
  bool alpha_masks_ = false;
  std::map<std::string, GpuPack> packs_;
  std::vector<MipJob> mip_jobs_;  // smallest first
  uint64_t bytes_uploaded_ = 0;
};

}  // namespace meadow::view
