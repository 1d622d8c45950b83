#include "meadow/cook/texture.h"

#include "meadow/cook/file_io.h"
#include "meadow/pack/texels.h"

#include <squish.h>
#include <stb_image.h>
#include <stb_image_resize.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace meadow::cook {

namespace {

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linear_to_srgb(float c) {
  return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

const std::array<float, 256>& srgb_lut() {
  static const auto lut = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(float(i) / 255.0f);
    return t;
  }();
  return lut;
}

uint8_t to_byte(float v) { return uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

uint32_t pow2_near(uint32_t v, uint32_t max) {
  uint32_t p = 1;
  while (p < v) p <<= 1;
  // Round to the nearer power of two, measured in log space.
  if (p > 1 && double(v) / double(p >> 1) < double(p) / double(v)) p >>= 1;
  return std::min(p, max);
}

std::vector<uint8_t> downsample(const std::vector<uint8_t>& src, uint32_t w, uint32_t h, TextureUsage usage) {
  const uint32_t nw = std::max(1u, w / 2), nh = std::max(1u, h / 2);
  std::vector<uint8_t> dst(size_t(nw) * nh * 4);
  const auto& lut = srgb_lut();
  for (uint32_t y = 0; y < nh; ++y)
    for (uint32_t x = 0; x < nw; ++x) {
      float acc[4] = {0, 0, 0, 0};
      float n = 0;
      for (uint32_t dy = 0; dy < (h > 1 ? 2u : 1u); ++dy)
        for (uint32_t dx = 0; dx < (w > 1 ? 2u : 1u); ++dx) {
          const uint8_t* p = &src[((size_t(y) * 2 + dy) * w + (size_t(x) * 2 + dx)) * 4];
          for (int c = 0; c < 3; ++c)
            acc[c] += usage == TextureUsage::Color ? lut[p[c]] : float(p[c]) / 255.0f * 2.0f - 1.0f;
          acc[3] += float(p[3]) / 255.0f;
          n += 1;
        }
      uint8_t* d = &dst[(size_t(y) * nw + x) * 4];
      if (usage == TextureUsage::Color) {
        for (int c = 0; c < 3; ++c) d[c] = to_byte(linear_to_srgb(acc[c] / n));
      } else {
        float len = std::sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]);
        for (int c = 0; c < 3; ++c) d[c] = to_byte((len > 1e-8f ? acc[c] / len : (c == 2 ? 1.f : 0.f)) * 0.5f + 0.5f);
      }
      d[3] = to_byte(acc[3] / n);
    }
  return dst;
}

double coverage(const std::vector<uint8_t>& rgba, float cutoff, float scale) {
  size_t pass = 0, n = rgba.size() / 4;
  for (size_t i = 0; i < n; ++i) pass += float(rgba[i * 4 + 3]) / 255.0f * scale >= cutoff;
  return n ? double(pass) / double(n) : 1.0;
}

// Scales alpha so the fraction of texels passing the alpha test matches `target`: without
// this, averaged alpha drops below the cutoff and foliage thins out with distance.
void preserve_coverage(std::vector<uint8_t>& rgba, float cutoff, double target) {
  float lo = 0, hi = 8;
  for (int it = 0; it < 20; ++it) {
    float mid = 0.5f * (lo + hi);
    if (coverage(rgba, cutoff, mid) < target) lo = mid;
    else hi = mid;
  }
  // Coverage moves in steps on small mips: take whichever side of the step is nearer.
  const float scale =
      std::abs(coverage(rgba, cutoff, lo) - target) < std::abs(coverage(rgba, cutoff, hi) - target) ? lo : hi;
  for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = to_byte(float(rgba[i]) / 255.0f * scale);
}

// Gives the texels nobody sees (alpha below `visible`) the colour of the nearest ones that are
// seen, by pull-push over a pyramid: average the seen colours level by level down to one
// texel, then fill each unseen texel from the level above. Without it the texture filter and
// the mips mix in the colour under the cut (black in most paint programs' exports) and leaf
// edges get dark fringes; with alpha to coverage, an edge shaded at the pixel centre would
// show it too. The alpha channel and every seen texel are left as they are.
void bleed_colour(std::vector<uint8_t>& rgba, uint32_t w, uint32_t h, uint8_t visible) {
  struct Acc {
    float r = 0, g = 0, b = 0, n = 0;
  };
  std::vector<std::vector<Acc>> levels;
  std::vector<std::pair<uint32_t, uint32_t>> dims;
  std::vector<Acc> base(size_t(w) * h);
  bool any_hidden = false, any_seen = false;
  for (size_t i = 0; i < base.size(); ++i) {
    const uint8_t* px = &rgba[i * 4];
    if (px[3] >= visible) {
      base[i] = {float(px[0]), float(px[1]), float(px[2]), 1.0f};
      any_seen = true;
    } else {
      any_hidden = true;
    }
  }
  if (!any_hidden || !any_seen) return;
  levels.push_back(std::move(base));
  dims.emplace_back(w, h);
  while (dims.back().first > 1 || dims.back().second > 1) {  // pull
    const auto [cw, ch] = dims.back();
    const uint32_t nw = std::max(1u, cw / 2), nh = std::max(1u, ch / 2);
    std::vector<Acc> next(size_t(nw) * nh);
    const std::vector<Acc>& cur = levels.back();
    for (uint32_t y = 0; y < ch; ++y)
      for (uint32_t x = 0; x < cw; ++x) {
        const Acc& a = cur[size_t(y) * cw + x];
        Acc& d = next[size_t(std::min(y / 2, nh - 1)) * nw + std::min(x / 2, nw - 1)];
        d.r += a.r * a.n;
        d.g += a.g * a.n;
        d.b += a.b * a.n;
        d.n += a.n;
      }
    for (Acc& d : next)
      if (d.n > 0) {
        d.r /= d.n;
        d.g /= d.n;
        d.b /= d.n;
        d.n = std::min(d.n, 1.0f);  // a filled texel counts as one, however many it averages
      }
    levels.push_back(std::move(next));
    dims.emplace_back(nw, nh);
  }
  for (size_t l = levels.size() - 1; l-- > 0;) {  // push
    const auto [cw, ch] = dims[l];
    const auto [pw, ph] = dims[l + 1];
    for (uint32_t y = 0; y < ch; ++y)
      for (uint32_t x = 0; x < cw; ++x) {
        Acc& a = levels[l][size_t(y) * cw + x];
        if (a.n > 0) continue;
        a = levels[l + 1][size_t(std::min(y / 2, ph - 1)) * pw + std::min(x / 2, pw - 1)];
        a.n = 1.0f;
      }
  }
  for (size_t i = 0; i < levels[0].size(); ++i) {
    uint8_t* px = &rgba[i * 4];
    if (px[3] >= visible) continue;
    const Acc& a = levels[0][i];
    px[0] = uint8_t(std::lround(std::clamp(a.r, 0.0f, 255.0f)));
    px[1] = uint8_t(std::lround(std::clamp(a.g, 0.0f, 255.0f)));
    px[2] = uint8_t(std::lround(std::clamp(a.b, 0.0f, 255.0f)));
  }
}

}  // namespace

uint64_t CookedTexture::bytes() const {
  uint64_t b = 0;
  for (const auto& m : mips) b += m.size();
  return b;
}

bool decode_image(const TextureRef& ref, std::vector<uint8_t>& rgba, uint32_t& w, uint32_t& h, int& channels,
                  Diagnostics& diags) {
  const std::string name = ref.path.empty() ? ref.named_in + " (" + ref.embedded_name + ")" : ref.path.string();
  std::vector<uint8_t> from_file;
  if (ref.embedded.empty()) {
    std::string why;
    if (!read_file(ref.path, from_file, why)) {
      diags.warn(name, 0, "cannot open texture: " + why);
      return false;
    }
  }
  const std::vector<uint8_t>& encoded = ref.embedded.empty() ? from_file : ref.embedded;
  if (encoded.empty()) {
    diags.warn(name, 0, "cannot decode texture: the file is empty");
    return false;
  }
  int iw = 0, ih = 0, comp = 0;
  stbi_uc* px = stbi_load_from_memory(encoded.data(), int(encoded.size()), &iw, &ih, &comp, 4);
  if (!px) {
    diags.warn(name, 0, std::string("cannot decode texture: ") + stbi_failure_reason());
    return false;
  }
  if (iw <= 0 || ih <= 0 || iw > int(pack::kMaxTextureSize) || ih > int(pack::kMaxTextureSize)) {
    stbi_image_free(px);
    diags.warn(name, 0, "texture size " + std::to_string(iw) + "x" + std::to_string(ih) + " is out of range (1 to " +
                            std::to_string(pack::kMaxTextureSize) + " px a side)");
    return false;
  }
  w = uint32_t(iw);
  h = uint32_t(ih);
  channels = comp;
  if (w > 4096 || h > 4096)
    diags.warn(name, 0, "texture is " + std::to_string(w) + "x" + std::to_string(h) +
                            ", larger than 4096 px: it is cooked at most 2048 px a side, so a smaller image "
                            "would read and cook faster and look the same");
  rgba.assign(px, px + size_t(w) * h * 4);
  stbi_image_free(px);
  return true;
}

CookedTexture cook_texture(std::string name, std::vector<uint8_t> rgba, uint32_t w, uint32_t h, TextureUsage usage,
                           const TextureOptions& options) {
  CookedTexture t;
  t.name = std::move(name);
  t.flags = usage == TextureUsage::Color ? pack::kTextureSrgb : pack::kTextureNormalMap;
  const uint32_t pw = pow2_near(w, options.max_size), ph = pow2_near(h, options.max_size);
  if (pw != w || ph != h) {
    std::vector<uint8_t> resized(size_t(pw) * ph * 4);
    if (usage == TextureUsage::Color)
      stbir_resize_uint8_srgb(rgba.data(), int(w), int(h), 0, resized.data(), int(pw), int(ph), 0, 4, 3, 0);
    else
      stbir_resize_uint8(rgba.data(), int(w), int(h), 0, resized.data(), int(pw), int(ph), 0, 4);
    rgba.swap(resized);
  }
  t.width = pw;
  t.height = ph;
  for (size_t i = 3; i < rgba.size(); i += 4)
    if (rgba[i] < 250) {
      t.has_alpha = true;
      break;
    }
  const double target = options.cutout ? coverage(rgba, options.cutoff, 1.0f) : 1.0;
  t.alpha_coverage = float(options.cutout ? target : coverage(rgba, 0.5f, 1.0f));
  if (options.cutout) t.flags |= pack::kTextureCutoutCoverage;
  t.cutoff = options.cutoff;
  if (t.has_alpha && usage == TextureUsage::Color) {
    // Unseen: below the alpha test for a cutout texture, fully transparent otherwise.
    const int visible = options.cutout ? int(std::ceil(options.cutoff * 255.0f)) : 1;
    bleed_colour(rgba, pw, ph, uint8_t(std::clamp(visible, 1, 255)));
  }

  uint32_t cw = pw, ch = ph;
  t.mips.push_back(rgba);
  while (cw > 1 || ch > 1) {
    std::vector<uint8_t> next = downsample(t.mips.back(), cw, ch, usage);
    cw = std::max(1u, cw / 2);
    ch = std::max(1u, ch / 2);
    if (options.cutout) preserve_coverage(next, options.cutoff, target);
    t.mips.push_back(std::move(next));
  }
  t.mip_count = uint32_t(t.mips.size());
  return t;
}

bool cook_cubemap(std::string name, const std::array<TextureRef, 6>& faces, uint32_t max_size, CookedTexture& out,
                  Diagnostics& diags) {
  out = CookedTexture{};
  out.name = std::move(name);
  out.faces = 6;
  out.flags = pack::kTextureSrgb | pack::kTextureCubemap;
  std::vector<std::vector<std::vector<uint8_t>>> per_face;
  uint32_t size = 0;
  for (size_t f = 0; f < 6; ++f) {
    std::vector<uint8_t> rgba;
    uint32_t w = 0, h = 0;
    int channels = 0;
    if (!decode_image(faces[f], rgba, w, h, channels, diags)) return false;
    if (w != h) {
      diags.warn(faces[f].path.string(), 0, "cubemap face is not square");
      return false;
    }
    TextureOptions opt;
    opt.max_size = max_size;
    CookedTexture face = cook_texture("", std::move(rgba), w, h, TextureUsage::Color, opt);
    if (f == 0) size = face.width;
    if (face.width != size) {
      diags.warn(faces[f].path.string(), 0, "cubemap faces differ in size");
      return false;
    }
    per_face.push_back(std::move(face.mips));
  }
  out.width = out.height = size;
  out.mip_count = uint32_t(per_face[0].size());
  for (auto& face : per_face)
    for (auto& mip : face) out.mips.push_back(std::move(mip));
  return true;
}

CookedTexture checker_texture() {
  const uint32_t n = 64;
  std::vector<uint8_t> rgba(n * n * 4);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const bool odd = ((x / 8) + (y / 8)) % 2;
      uint8_t* p = &rgba[(y * n + x) * 4];
      p[0] = odd ? 255 : 60;
      p[1] = odd ? 0 : 60;
      p[2] = odd ? 255 : 60;
      p[3] = 255;
    }
  return cook_texture("missing-texture-checker", std::move(rgba), n, n, TextureUsage::Color, {});
}

double alpha_coverage(const std::vector<uint8_t>& rgba, float cutoff) { return coverage(rgba, cutoff, 1.0f); }

std::vector<uint8_t> encode_blocks(const std::vector<uint8_t>& rgba, uint32_t w, uint32_t h, pack::TextureFormat format,
                                   ColourFit fit) {
  using pack::TextureFormat;
  const int colour = fit == ColourFit::Cluster ? squish::kColourClusterFit : squish::kColourRangeFit;
  int flags = 0;
  switch (format) {
    case TextureFormat::BC1: flags = squish::kDxt1 | colour; break;
    case TextureFormat::BC3: flags = squish::kDxt5 | colour; break;
    case TextureFormat::BC4: flags = squish::kBc4; break;
    case TextureFormat::BC5: flags = squish::kBc5; break;
    default: return {};
  }
  const uint32_t block_bytes = pack::texture_block_bytes(format);
  const uint32_t bw = (w + 3) / 4, bh = (h + 3) / 4;
  std::vector<uint8_t> out(size_t(bw) * bh * block_bytes);
  for (uint32_t by = 0; by < bh; ++by)
    for (uint32_t bx = 0; bx < bw; ++bx) {
      // Texels outside a small mip are masked out: the encoder fits only the real ones.
      uint8_t block[16 * 4] = {};
      int mask = 0;
      for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 4; ++x) {
          const uint32_t sx = bx * 4 + x, sy = by * 4 + y;
          if (sx >= w || sy >= h) continue;
          std::memcpy(&block[(y * 4 + x) * 4], &rgba[(size_t(sy) * w + sx) * 4], 4);
          mask |= 1 << (y * 4 + x);
        }
      squish::CompressMasked(block, mask, &out[(size_t(by) * bw + bx) * block_bytes], flags);
    }
  return out;
}

namespace {

// Rewrites the alpha half of each BC3 block of a cutout mip so that every texel decodes on the
// same side of the alpha test as its RGBA8 source: the mip keeps its coverage exactly, and
// leaves do not thin out or thicken in the distance. A general alpha fit (squish's) trades
// that for a smaller mean error, which moves the texels nearest the cutoff across it. The
// endpoints are the block's extremes, so each side of the cutoff has an exact palette entry;
// an interpolated entry is used only where rounding it by one step (as hardware may) keeps it
// on its side.
void keep_cutout_alpha(const std::vector<uint8_t>& rgba, uint32_t w, uint32_t h, float cutoff, std::vector<uint8_t>& blocks) {
  auto passes = [cutoff](int v) { return float(std::clamp(v, 0, 255)) / 255.0f >= cutoff; };
  const uint32_t bw = (w + 3) / 4, bh = (h + 3) / 4;
  for (uint32_t by = 0; by < bh; ++by)
    for (uint32_t bx = 0; bx < bw; ++bx) {
      int alpha[16];
      bool valid[16] = {};
      int lo = 255, hi = 0;
      for (uint32_t i = 0; i < 16; ++i) {
        const uint32_t sx = bx * 4 + i % 4, sy = by * 4 + i / 4;
        if (sx >= w || sy >= h) continue;
        valid[i] = true;
        alpha[i] = rgba[(size_t(sy) * w + sx) * 4 + 3];
        lo = std::min(lo, alpha[i]);
        hi = std::max(hi, alpha[i]);
      }
      int palette[8];
      palette[0] = hi;
      palette[1] = lo;
      // hi > lo: the eight-entry mode; hi == lo: every texel takes entry 0.
      for (int j = 1; j < 7; ++j) palette[j + 1] = ((7 - j) * hi + j * lo) / 7;
      uint64_t bits = 0;
      for (uint32_t i = 0; i < 16; ++i) {
        if (!valid[i] || hi == lo) continue;
        const bool pass = passes(alpha[i]);
        int best = pass ? 0 : 1, best_error = std::abs(palette[best] - alpha[i]);
        for (int j = 2; j < 8; ++j) {
          const int v = palette[j];
          if (passes(v - 1) != pass || passes(v + 1) != pass) continue;
          if (std::abs(v - alpha[i]) < best_error) best = j, best_error = std::abs(v - alpha[i]);
        }
        bits |= uint64_t(best) << (3 * i);
      }
      uint8_t* block = &blocks[(size_t(by) * bw + bx) * 16];
      block[0] = uint8_t(hi);
      block[1] = uint8_t(lo);
      for (int k = 0; k < 6; ++k) block[2 + k] = uint8_t(bits >> (8 * k));
    }
}

}  // namespace

namespace {

// Every mip of `t` in `format` with one colour fit; returns the blocks and the PSNR of mip 0.
std::pair<std::vector<std::vector<uint8_t>>, double> encode_mips(CookedTexture& t, pack::TextureFormat format,
                                                                 ColourFit fit) {
  const bool normal = t.flags & pack::kTextureNormalMap;
  const bool cutout = t.flags & pack::kTextureCutoutCoverage;
  const int channels = normal ? 2 : 3;  // what the PSNR measures: x and y of a normal map
  std::vector<std::vector<uint8_t>> encoded(t.mips.size());
  double squared_error = 0;
  uint64_t samples = 0;
  t.quality.max_coverage_error = 0;
  for (uint32_t face = 0; face < t.faces; ++face)
    for (uint32_t level = 0; level < t.mip_count; ++level) {
      const size_t i = size_t(face) * t.mip_count + level;
      const uint32_t w = pack::mip_extent(t.width, level), h = pack::mip_extent(t.height, level);
      encoded[i] = encode_blocks(t.mips[i], w, h, format, fit);
      std::vector<uint8_t> decoded;
      if (cutout) {
        if (format == pack::TextureFormat::BC3) keep_cutout_alpha(t.mips[i], w, h, t.cutoff, encoded[i]);
        pack::decode_texels(format, w, h, encoded[i], decoded);
        const double error = std::abs(coverage(decoded, t.cutoff, 1.0f) - coverage(t.mips[i], t.cutoff, 1.0f));
        t.quality.max_coverage_error = std::max(t.quality.max_coverage_error, error);
      }
      if (level != 0) continue;
      if (decoded.empty()) pack::decode_texels(format, w, h, encoded[i], decoded);
      for (size_t p = 0; p < decoded.size(); p += 4)
        for (int c = 0; c < channels; ++c) {
          const double d = double(decoded[p + size_t(c)]) - double(t.mips[i][p + size_t(c)]);
          squared_error += d * d;
          ++samples;
        }
    }
  const double mse = samples ? squared_error / double(samples) : 0;
  return {std::move(encoded), mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity()};
}

}  // namespace

void encode_texture(CookedTexture& t, const EncodeOptions& options) {
  using pack::TextureFormat;
  t.quality = TextureQuality{};
  t.quality.rgba8_bytes = t.bytes();
  if (!options.compress || t.format != uint8_t(TextureFormat::RGBA8) || t.mips.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const bool normal = t.flags & pack::kTextureNormalMap;
  const TextureFormat format = normal ? TextureFormat::BC5 : t.has_alpha ? TextureFormat::BC3 : TextureFormat::BC1;
  // The fast fit first; the thorough one (ten to twenty times the time) only where the fast
  // one misses the target, as photographs and fine noise do.
  auto [encoded, psnr] = encode_mips(t, format, ColourFit::Range);
  t.quality.fit = "range";
  if (!normal && psnr < options.target_psnr_db) {
    std::tie(encoded, psnr) = encode_mips(t, format, ColourFit::Cluster);
    t.quality.fit = "cluster";
  }
  t.quality.psnr_db = psnr;
  t.quality.encode_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!normal && psnr < options.min_psnr_db) {
    char why[96];
    std::snprintf(why, sizeof why, "%s would give %.1f dB, under the %.1f dB floor", pack::texture_format_name(uint8_t(format)),
                  psnr, options.min_psnr_db);
    t.quality.kept_rgba8 = why;
    t.quality.max_coverage_error = 0;
    return;
  }
  t.mips = std::move(encoded);
  t.format = uint8_t(format);
}

void write_textures(pack::PackBuilder& pack, const std::vector<CookedTexture>& textures) {
  using namespace meadow::pack;
  std::vector<Texture> rows;
  for (const CookedTexture& t : textures) {
    Texture row{};
    row.name = pack.add_string(t.name);
    row.width = t.width;
    row.height = t.height;
    row.mip_count = uint16_t(t.mip_count);
    row.face_count = uint8_t(t.faces);
    row.format = t.format;
    row.flags = t.flags;
    rows.push_back(row);
  }
  pack.add_table<Texture>(rows);
  for (uint32_t i = 0; i < textures.size(); ++i)
    for (uint32_t f = 0; f < textures[i].faces; ++f)
      for (uint32_t m = 0; m < textures[i].mip_count; ++m)
        pack.add_texture_mip(i, f, m, textures[i].mips[f * textures[i].mip_count + m],
                             texture_block_bytes(TextureFormat(textures[i].format)));
}

}  // namespace meadow::cook
