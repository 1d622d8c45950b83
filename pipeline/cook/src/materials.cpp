// A pack's materials and their textures (materials.h).
#include "materials.h"

#include <algorithm>
#include <limits>

#include "meadow/cook/texture.h"

namespace fs = std::filesystem;

namespace meadow::cook {

TextureKey texture_key(const char* what, const EncodeOptions& encode) {
  TextureKey key;
  key.add(what).add(cooker_version()).add(double(pack::kFormatVersion)).add(kTextureEncoder);
  key.add(double(encode.compress)).add(encode.target_psnr_db).add(encode.min_psnr_db);
  return key;
}

fs::path texture_cache_of(const CookSettings& st, const std::string& file) {
  return st.texture_cache ? texture_cache_dir(st.out_dir, file) : fs::path();
}

EncodeOptions encode_options(const CookSettings& st) {
  EncodeOptions o;
  o.compress = st.compress_textures;
  return o;
}

void report_textures(PackReport& report, const std::vector<CookedTexture>& textures) {
  report.textures = uint32_t(textures.size());
  for (const CookedTexture& t : textures) {
    report.texture_bytes += t.bytes();
    TextureReport r;
    r.name = t.name;
    r.format = pack::texture_format_name(t.format);
    r.bytes = t.bytes();
    r.rgba8_bytes = t.quality.rgba8_bytes;
    r.psnr_db = t.format == uint8_t(pack::TextureFormat::RGBA8) ? std::numeric_limits<double>::infinity() : t.quality.psnr_db;
    r.encode_ms = t.quality.encode_ms;
    if (t.format != uint8_t(pack::TextureFormat::RGBA8)) r.fit = t.quality.fit;
    r.max_coverage_error = t.quality.max_coverage_error;
    r.cutout = t.flags & pack::kTextureCutoutCoverage;
    r.kept_rgba8 = t.quality.kept_rgba8;
    r.cached = t.cached;
    if (!r.kept_rgba8.empty()) report.notes.push_back("texture '" + t.name + "' kept RGBA8: " + r.kept_rgba8);
    report.texture_details.push_back(std::move(r));
  }
}

MaterialTable::MaterialTable(Built& b, const CookSettings& st)
    : b_(b), jobs_(st.jobs), encode_(encode_options(st)), cache_(texture_cache_of(st, b.report.file), !st.force) {}

uint32_t MaterialTable::add(const SourceMaterial& m) {
  materials_.push_back(m);
  return uint32_t(materials_.size() - 1);
}

void MaterialTable::cook() {
  tex_jobs_.clear();
  for (size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].base_color_texture || materials_[i].alpha_texture) tex_jobs_.push_back({i, 0});
    if (materials_[i].normal_texture) tex_jobs_.push_back({i, 1});
  }
  cooked_tex_.assign(tex_jobs_.size(), {});
  tex_diags_.assign(tex_jobs_.size(), {});
  tex_status_.assign(tex_jobs_.size(), 0);
  tex_inferred_.assign(tex_jobs_.size(), 0);
  parallel_for(tex_jobs_.size(), jobs_, [&](size_t k) {
    // Each image is read once: the bytes that are hashed for the cache are the bytes decoded.
    const SourceMaterial& m = materials_[tex_jobs_[k].material];
    Images images{read_image(m.base_color_texture), read_image(m.alpha_texture), read_image(m.normal_texture)};
    TextureKey key = texture_key("material texture", encode_);
    const bool keyed = cache_.enabled() && key_of(tex_jobs_[k], images, key);
    CachedTexture t;
    const bool made = cache_.find_or_cook(keyed ? std::optional(key.value()) : std::nullopt, t, tex_diags_[k], [&] {
      cook_one(k, images);
      t.texture = std::move(cooked_tex_[k]);
      t.inferred_cutout = tex_inferred_[k];
      return tex_status_[k] == 1;
    });
    tex_status_[k] = made;
    cooked_tex_[k] = std::move(t.texture);
    tex_inferred_[k] = t.inferred_cutout;
  });
  textures_cooked_ = true;
}

pack::AlphaMode MaterialTable::alpha_mode(uint32_t material) const {
  for (size_t k = 0; k < tex_jobs_.size(); ++k)
    if (tex_jobs_[k].material == material && tex_jobs_[k].role == 0 && tex_inferred_[k]) return pack::AlphaMode::Cutout;
  return materials_[material].alpha_mode;
}

void MaterialTable::write(pack::PackBuilder& pack) {
  if (!textures_cooked_) cook();
  cache_.prune();
  write_rows(pack);
}

// The name the cooked texture carries in the pack.
std::string MaterialTable::texture_name(const SourceMaterial& m, int role) {
  if (role == 1) return m.name + ".normal";
  return !m.base_color_texture.path.empty() ? m.base_color_texture.path.filename().string()
         : !m.alpha_texture.path.empty()   ? m.alpha_texture.path.filename().string()
                                           : m.name + ".base";
}

// Adds to `key` (begun by texture_key) the rest of what decides job's cooked texture: the
// bytes of its images, the names it and its messages carry, the material's alpha settings; false when
// an image cannot be read (that texture is cooked, or falls back, every time).
bool MaterialTable::key_of(const Job& job, const Images& images, TextureKey& key) const {
  const SourceMaterial& m = materials_[job.material];
  key.add(texture_name(m, job.role)).add(double(job.role));
  if (job.role == 1) return key.add_image(images.normal);
  key.add(double(m.alpha_mode)).add(double(m.alpha_cutoff));
  key.add(double(bool(images.base))).add(double(bool(images.alpha)));
  return (!images.base || key.add_image(images.base)) && (!images.alpha || key.add_image(images.alpha));
}

// Decodes, filters and encodes job k's texture (tex_status_[k] 1 on success).
void MaterialTable::cook_one(size_t k, const Images& images) {
  const SourceMaterial& m = materials_[tex_jobs_[k].material];
  std::vector<uint8_t> rgba;
  uint32_t w = 0, h = 0;
  int channels = 0;
  if (tex_jobs_[k].role == 1) {
    if (images.normal.missing || !decode_image(images.normal, rgba, w, h, channels, tex_diags_[k])) return;
    cooked_tex_[k] = cook_texture(texture_name(m, 1), std::move(rgba), w, h, TextureUsage::Normal, {});
    encode_texture(cooked_tex_[k], encode_);
    tex_status_[k] = 1;
    return;
  }
  bool have_base = images.base && !images.base.missing && decode_image(images.base, rgba, w, h, channels, tex_diags_[k]);
  if (images.base && !have_base) return;  // missing: checker
  // map_d: the mask's luminance (or alpha) becomes the base texture's alpha.
  if (images.alpha) {
    std::vector<uint8_t> mask;
    uint32_t mw = 0, mh = 0;
    int mc = 0;
    if (images.alpha.missing || !decode_image(images.alpha, mask, mw, mh, mc, tex_diags_[k])) {
      if (!have_base) return;
    } else {
      if (!have_base) {
        rgba.assign(size_t(mw) * mh * 4, 255);
        w = mw;
        h = mh;
      }
      for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
          const uint8_t* p = &mask[((size_t(y) * mh / h) * mw + size_t(x) * mw / w) * 4];
          rgba[(size_t(y) * w + x) * 4 + 3] = (mc == 2 || mc == 4) ? p[3] : uint8_t((p[0] + p[1] + p[2]) / 3);
        }
    }
  }
  TextureOptions opt;
  bool cutout = m.alpha_mode == pack::AlphaMode::Cutout;
  if (!cutout && m.alpha_mode == pack::AlphaMode::Opaque && (channels == 2 || channels == 4)) {
    // Texture alpha on an opaque material: alpha-cut foliage exported without a flag.
    size_t holes = 0;
    for (size_t i = 3; i < rgba.size(); i += 4) holes += rgba[i] < 128;
    if (holes * 100 > rgba.size() / 4) {
      cutout = true;
      tex_inferred_[k] = true;
    }
  }
  opt.cutout = cutout;
  opt.cutoff = m.alpha_cutoff;
  cooked_tex_[k] = cook_texture(texture_name(m, 0), std::move(rgba), w, h, TextureUsage::Color, opt);
  encode_texture(cooked_tex_[k], encode_);
  tex_status_[k] = 1;
}

void MaterialTable::write_rows(pack::PackBuilder& pack) {
  std::vector<CookedTexture> textures;
  int checker = -1;
  std::vector<pack::Material> rows(materials_.size());
  for (size_t i = 0; i < materials_.size(); ++i) {
    const SourceMaterial& m = materials_[i];
    pack::Material& row = rows[i];
    row.name = pack.add_string(m.name);
    row.base_color_texture = row.normal_texture = row.specular_texture = pack::kNone;
    for (int c = 0; c < 4; ++c) row.base_color[c] = m.base_color[c];
    for (int c = 0; c < 3; ++c) row.emissive[c] = m.emissive[c];
    row.specular_strength = m.specular;
    row.shininess = m.shininess;
    row.alpha_cutoff = std::clamp(m.alpha_cutoff, 0.0f, 1.0f);
    row.alpha_mode = uint8_t(m.alpha_mode);
    row.flags = m.double_sided ? pack::kMaterialDoubleSided : 0;
  }
  for (size_t k = 0; k < tex_jobs_.size(); ++k) {
    b_.diags.append(tex_diags_[k]);
    pack::Material& row = rows[tex_jobs_[k].material];
    uint32_t index;
    if (tex_status_[k]) {
      index = uint32_t(textures.size());
      textures.push_back(std::move(cooked_tex_[k]));
    } else {
      if (checker < 0) {
        checker = int(textures.size());
        textures.push_back(checker_texture());
        encode_texture(textures.back(), encode_);
      }
      index = uint32_t(checker);
      row.flags |= pack::kMaterialMissingTexture;
    }
    if (tex_jobs_[k].role == 1) {
      if (tex_status_[k]) row.normal_texture = index;  // no fallback for normals: flat is fine
    } else {
      row.base_color_texture = index;
      if (tex_inferred_[k]) {
        row.alpha_mode = uint8_t(pack::AlphaMode::Cutout);
        row.flags |= pack::kMaterialCutoutInferred | pack::kMaterialDoubleSided;
        b_.report.notes.push_back("material '" + materials_[tex_jobs_[k].material].name +
                                  "': cutout inferred from texture alpha");
      } else if (materials_[tex_jobs_[k].material].alpha_texture) {
        b_.report.notes.push_back("material '" + materials_[tex_jobs_[k].material].name + "': cutout from map_d");
      }
    }
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].alpha_mode == uint8_t(pack::AlphaMode::Cutout)) {
      rows[i].flags |= pack::kMaterialDoubleSided;  // cards and leaves: always
    } else if (materials_[i].double_sided_inferred) {
      std::string note = "material '";
      note.append(materials_[i].name).append("': drawn double-sided (an open surface uses it)");
      b_.report.notes.push_back(std::move(note));
    }
  }
  pack.add_table<pack::Material>(rows);
  if (!textures.empty()) write_textures(pack, textures);
  report_textures(b_.report, textures);
}

}  // namespace meadow::cook
