// The Meadow pack format, defined once. Writer, reader, cooker, viewer and tools include this
// header; no chunk id, struct layout or limit is repeated anywhere else.
//
// A pack is a little-endian file:
//
//   FileHeader (64 bytes) | ChunkEntry[toc_count] (64 bytes each) | payloads
//
// Every payload starts on a 64-byte boundary (4 KiB for large ones) so that a reader can map
// the file and hand raw chunks straight to the GPU. Bytes between payloads are zero. The file
// ends exactly where its last payload ends.
//
// Table chunks hold arrays of the plain structs below (stride == sizeof(struct)); data chunks
// (vertices, indices, texture mips) hold bytes described by their TOC entry. Fields named
// `reserved` must be zero: a future version may give them meaning.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace meadow::pack {

static_assert(std::endian::native == std::endian::little,
              "packs are little-endian and mapped in place; a big-endian host needs byte swapping");

inline constexpr char kMagic[8] = {'M', 'E', 'A', 'D', 'O', 'W', 'P', 'K'};
// Version 2: textures may be block-compressed (BC1, BC3, BC4, BC5); a TextureData chunk counts
// blocks of `stride` bytes. Version 1 packs (RGBA8 only) are refused: cook them again.
// Version 3: where the free-flight camera may go: a scene pack's CameraBounds, and a static
// pack's ground as a heightfield (GroundGrid and GroundHeights).
// Version 4: a light's flags (kLightNightOnly: street lamps that are dark by day).
// Version 5: a balloon pack holds every rig (animated object): a mesh and a path each, the path
// naming its mesh; a path's kPathSways flag. A scene pack may hold Emitters (smoke and fire), an
// optional chunk, which readers from before it skip.
inline constexpr uint32_t kFormatVersion = 5;

inline constexpr uint32_t kPayloadAlignment = 64;
inline constexpr uint32_t kLargePayloadAlignment = 4096;
inline constexpr uint64_t kLargePayloadThreshold = 64 * 1024;  // stored bytes at which 4 KiB applies

inline constexpr uint32_t kMaxChunks = 1u << 20;
inline constexpr uint32_t kNone = 0xFFFFFFFFu;  // "no reference" for any index field
inline constexpr uint32_t kMaxVertexAttributes = 8;
inline constexpr uint32_t kMaxVertexStride = 256;  // meshopt vertex codec limit
inline constexpr uint32_t kMaxLods = 8;
inline constexpr uint32_t kMaxTextureSize = 16384;
inline constexpr uint32_t kCubeFaces = 6;
inline constexpr uint32_t kMaxGroundSamples = 512;  // per side of the ground heightfield
// A coded chunk may claim at most this many raw bytes per stored byte (plus a small constant),
// so a forged raw size cannot make a reader allocate without bound. meshopt's codecs reach
// about 64:1 at best.
inline constexpr uint64_t kMaxCodecExpansion = 256;
inline constexpr uint64_t kMaxCodecExpansionSlack = 4096;

enum class PackKind : uint16_t {
  Static = 1,   // terrain, buildings: merged, spatially chunked geometry
  Trees = 2,    // tree prototypes with LODs and their instances
  Balloon = 3,  // the rigs (animated objects: the balloon, boats): a mesh and a path each
  Scene = 4,    // lights, tour, sky, settings, references to the other packs
  Model = 5,    // one arbitrary model cooked for viewing
};
inline constexpr uint16_t kPackKindMin = 1;
inline constexpr uint16_t kPackKindMax = 5;

// Header flags. A reader refuses a pack with a required flag it does not know; it ignores
// unknown optional flags.
inline constexpr uint32_t kKnownRequiredFlags = 0;         // none defined yet
inline constexpr uint32_t kOptionalCompressed = 1u << 0;  // a chunk uses a meshopt codec

struct FileHeader {
  char magic[8];
  uint32_t version;
  uint16_t kind;         // PackKind
  uint16_t header_size;  // sizeof(FileHeader)
  uint32_t required_flags;
  uint32_t optional_flags;
  uint64_t toc_offset;  // == header_size
  uint32_t toc_count;
  uint32_t toc_entry_size;  // sizeof(ChunkEntry)
  uint64_t file_size;
  uint64_t content_hash;  // XXH64 (seed 0) of the whole file, this field read as zero
  uint64_t reserved;
};
static_assert(sizeof(FileHeader) == 64);

constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return uint32_t(uint8_t(a)) | uint32_t(uint8_t(b)) << 8 | uint32_t(uint8_t(c)) << 16 |
         uint32_t(uint8_t(d)) << 24;
}

// Chunk kinds are four-character codes so hex dumps and `meadow-pack info` read naturally.
enum class ChunkKind : uint32_t {
  Strings = fourcc('S', 'T', 'R', 'S'),        // string table: NUL-terminated UTF-8, starts with NUL
  VertexLayouts = fourcc('V', 'L', 'A', 'Y'),  // VertexLayout[]
  Vertices = fourcc('V', 'E', 'R', 'T'),       // interleaved vertices; param0 = layout index
  Indices = fourcc('I', 'N', 'D', 'X'),        // triangle list, 16/32-bit; param0 = Vertices chunk
  Batches = fourcc('B', 'T', 'C', 'H'),        // Batch[]
  Meshes = fourcc('M', 'E', 'S', 'H'),         // Mesh[]
  Materials = fourcc('M', 'A', 'T', 'L'),      // Material[]
  Textures = fourcc('T', 'E', 'X', 'R'),       // Texture[]
  TextureData = fourcc('T', 'E', 'X', 'D'),    // one mip of one face, in blocks of the
                                               // texture's format (a texel for RGBA8, RG8,
                                               // R8; 4x4 texels for BCn); param0 = texture,
                                               // param1 = face << 16 | mip
  Instances = fourcc('I', 'N', 'S', 'T'),      // Instance[]
  Lights = fourcc('L', 'G', 'H', 'T'),         // Light[]
  Tour = fourcc('T', 'O', 'U', 'R'),           // TourSample[]
  Paths = fourcc('P', 'A', 'T', 'H'),          // AnimationPath[]
  PathSamples = fourcc('P', 'S', 'M', 'P'),    // PathSample[]
  Sky = fourcc('S', 'K', 'Y', ' '),            // Sky (one)
  Settings = fourcc('S', 'E', 'T', 'S'),       // SceneSettings (one)
  PackRefs = fourcc('P', 'R', 'E', 'F'),       // PackRef[]
  CameraBounds = fourcc('C', 'A', 'M', 'B'),   // CameraBounds (one)
  GroundGrid = fourcc('G', 'R', 'N', 'D'),     // GroundGrid (one), with GroundHeights
  GroundHeights = fourcc('G', 'H', 'G', 'T'),  // float[columns * rows] of the GroundGrid, row
                                               // by row: a height, or kNoGround
  Emitters = fourcc('E', 'M', 'I', 'T'),       // Emitter[] (optional: older readers skip it)
};

enum class Codec : uint16_t {
  Raw = 0,
  MeshoptVertex = 1,  // meshopt_encodeVertexBuffer, format version 0
  MeshoptIndex = 2,   // meshopt_encodeIndexBuffer, format version 1
};
inline constexpr uint16_t kCodecMax = 2;

// Chunk flags.
inline constexpr uint16_t kChunkRequired = 1u << 0;  // a reader that does not know the kind
                                                     // must refuse the pack
inline constexpr uint16_t kKnownChunkFlags = kChunkRequired;

struct ChunkEntry {
  uint32_t kind;   // ChunkKind
  uint16_t codec;  // Codec
  uint16_t flags;  // kChunk* bits
  uint64_t offset;
  uint64_t stored_size;  // bytes in the file
  uint64_t raw_size;     // bytes after decoding (== stored_size for Raw)
  uint64_t count;        // elements (vertices, indices, table rows, blocks for mips)
  uint32_t stride;       // bytes per element; count * stride == raw_size
  uint32_t param0;
  uint32_t param1;
  uint32_t reserved;
  uint64_t checksum;  // XXH64 (seed 0) of the stored bytes
};
static_assert(sizeof(ChunkEntry) == 64);

// ---- Geometry ----------------------------------------------------------------------------

struct StringRef {
  uint32_t offset = 0;  // byte offset into the Strings chunk; 0 is the empty string
};

struct Aabb {
  float min[3];
  float max[3];
};

enum class Semantic : uint8_t {
  Position = 0,
  Normal = 1,
  Tangent = 2,
  TexCoord0 = 3,
  Color0 = 4,
};
inline constexpr uint8_t kSemanticMax = 4;

enum class AttributeFormat : uint8_t {
  Float32x2 = 0,
  Float32x3 = 1,
  Float32x4 = 2,
  Unorm16x2 = 3,  // UVs quantized to [0,1] (or to the batch's UV range)
  Unorm16x4 = 4,  // positions quantized within the batch bounds; w is padding
  Snorm16x2 = 5,  // octahedral normals, high precision
  Snorm8x4 = 6,   // octahedral normal in xy (zw padding), or a tangent with sign in w
  Unorm8x4 = 7,   // colours
};
inline constexpr uint8_t kAttributeFormatMax = 7;

constexpr uint32_t attribute_format_size(AttributeFormat f) {
  switch (f) {
    case AttributeFormat::Float32x2: return 8;
    case AttributeFormat::Float32x3: return 12;
    case AttributeFormat::Float32x4: return 16;
    case AttributeFormat::Unorm16x2: return 4;
    case AttributeFormat::Unorm16x4: return 8;
    case AttributeFormat::Snorm16x2: return 4;
    case AttributeFormat::Snorm8x4: return 4;
    case AttributeFormat::Unorm8x4: return 4;
  }
  return 0;
}

struct VertexAttribute {
  uint8_t semantic;  // Semantic
  uint8_t format;    // AttributeFormat
  uint16_t offset;   // within the vertex
};

struct VertexLayout {
  uint16_t stride;
  uint16_t attribute_count;
  VertexAttribute attributes[kMaxVertexAttributes];  // unused slots are zero
};
static_assert(sizeof(VertexLayout) == 36);

// A draw: a range of one index chunk with one material. Indices are relative to base_vertex
// (glDrawElementsBaseVertex), so 16-bit indices serve large merged buffers. Quantized
// attributes decode as value = offset + scale * q, with q the normalized attribute value:
// positions with quant_*, UVs with uv_* (UVs may tile far outside [0, 1]).
struct Batch {
  uint32_t index_chunk;  // TOC index of an Indices chunk
  uint32_t first_index;
  uint32_t index_count;
  uint32_t base_vertex;
  uint32_t material;  // index into Materials
  uint32_t lod;       // 0 = full detail
  float lod_error;    // relative simplification error of this LOD (0 for LOD 0)
  Aabb bounds;        // in the pack's model space
  float quant_offset[3];
  float quant_scale[3];
  float uv_offset[2];
  float uv_scale[2];
  uint32_t reserved;
};
static_assert(sizeof(Batch) == 96);

// A named object made of batches, possibly at several LODs: batches
// [first_batch, first_batch + batch_count) of this mesh, lod ascending.
struct Mesh {
  StringRef name;
  uint32_t first_batch;
  uint32_t batch_count;
  uint32_t lod_count;
  Aabb bounds;
};
static_assert(sizeof(Mesh) == 40);

// ---- Materials and textures ---------------------------------------------------------------

enum class AlphaMode : uint8_t { Opaque = 0, Cutout = 1, Blend = 2 };
inline constexpr uint8_t kAlphaModeMax = 2;

// Material flags.
inline constexpr uint8_t kMaterialDoubleSided = 1u << 0;
inline constexpr uint8_t kMaterialCutoutInferred = 1u << 1;  // from texture alpha, not the source
inline constexpr uint8_t kMaterialMissingTexture = 1u << 2;  // a fallback texture is bound
inline constexpr uint8_t kKnownMaterialFlags = 0x7;

struct Material {
  StringRef name;
  uint32_t base_color_texture;  // texture index or kNone
  uint32_t normal_texture;
  uint32_t specular_texture;
  float base_color[4];  // linear RGBA factor
  float emissive[3];
  float specular_strength;
  float shininess;  // Blinn-Phong exponent
  float alpha_cutoff;
  uint8_t alpha_mode;  // AlphaMode
  uint8_t flags;       // kMaterial* bits
  uint16_t reserved0;
  uint32_t reserved1;
};
static_assert(sizeof(Material) == 64);

// Texture formats. The BCn formats are GPU block compression, uploaded as stored: 4x4 texels a
// block, partial blocks at the edges of mips smaller than 4 texels (a 2x1 mip is one block).
// kTextureSrgb selects the sRGB variant where one exists (RGBA8, BC1, BC3).
enum class TextureFormat : uint8_t {
  RGBA8 = 0,
  RG8 = 1,
  R8 = 2,
  BC1 = 3,  // RGB, 4 bits a texel (S3TC DXT1; the 1-bit alpha mode is not used)
  BC3 = 4,  // RGBA, 8 bits a texel (S3TC DXT5): BC1 colour plus interpolated alpha
  BC4 = 5,  // one channel, 4 bits a texel (RGTC1, unsigned)
  BC5 = 6,  // two channels, 8 bits a texel (RGTC2, unsigned): normal maps' x and y
};
inline constexpr uint8_t kTextureFormatMax = 6;

constexpr bool texture_format_compressed(TextureFormat f) { return uint8_t(f) >= uint8_t(TextureFormat::BC1); }

// Texels along each side of a block: 1 for plain formats, 4 for the BCn formats.
constexpr uint32_t texture_block_extent(TextureFormat f) { return texture_format_compressed(f) ? 4 : 1; }

// Bytes of one block (one texel for plain formats); 0 for an unknown format.
constexpr uint32_t texture_block_bytes(TextureFormat f) {
  switch (f) {
    case TextureFormat::RGBA8: return 4;
    case TextureFormat::RG8: return 2;
    case TextureFormat::R8: return 1;
    case TextureFormat::BC1: return 8;
    case TextureFormat::BC3: return 16;
    case TextureFormat::BC4: return 8;
    case TextureFormat::BC5: return 16;
  }
  return 0;
}

// Texture flags.
inline constexpr uint32_t kTextureSrgb = 1u << 0;
inline constexpr uint32_t kTextureCubemap = 1u << 1;  // face_count 6: +X -X +Y -Y +Z -Z
inline constexpr uint32_t kTextureNormalMap = 1u << 2;
inline constexpr uint32_t kTextureCutoutCoverage = 1u << 3;  // mips keep alpha-test coverage
inline constexpr uint32_t kKnownTextureFlags = 0xF;

struct Texture {
  StringRef name;
  uint32_t width;
  uint32_t height;
  uint16_t mip_count;
  uint8_t face_count;  // 1, or 6 for a cubemap
  uint8_t format;      // TextureFormat
  uint32_t flags;      // kTexture* bits
  uint32_t reserved;
};
static_assert(sizeof(Texture) == 24);

constexpr uint32_t mip_extent(uint32_t size, uint32_t level) {
  uint32_t s = level < 32 ? size >> level : 0;
  return s ? s : 1;
}

// Blocks that one face of mip `level` holds in format `f` (texels for plain formats).
constexpr uint64_t mip_blocks(TextureFormat f, uint32_t width, uint32_t height, uint32_t level) {
  const uint32_t b = texture_block_extent(f);
  return uint64_t((mip_extent(width, level) + b - 1) / b) * ((mip_extent(height, level) + b - 1) / b);
}

// ---- Instances, lights, tour, paths -------------------------------------------------------

struct Instance {
  uint32_t mesh;         // index into Meshes
  uint32_t reserved;
  float transform[12];   // 3x4 affine, row-major: rows of (x y z translation)
  Aabb bounds;           // world-space bounds
  float params[4];       // [0] wind phase in radians, [1] wind strength, [2..3] free
};
static_assert(sizeof(Instance) == 96);

enum class LightType : uint8_t { Directional = 0, Point = 1, Spot = 2 };
inline constexpr uint8_t kLightTypeMax = 2;

// Light::flags. Night only: the light shines at night and is dark by day (a street lamp, a lantern;
// a campfire has no flag and burns all day); a viewer fades it in at dusk and out at dawn.
inline constexpr uint8_t kLightNightOnly = 1u << 0;
inline constexpr uint8_t kLightFlagsKnown = kLightNightOnly;

struct Light {
  StringRef name;
  uint8_t type;   // LightType
  uint8_t flags;  // kLight* bits
  uint16_t reserved1;
  float color[3];  // linear RGB
  float intensity;
  float position[3];
  float range;  // distance at which a point light's contribution reaches zero
  float direction[3];  // direction the light travels (directional, spot)
  float inner_cone;    // spot: cosines of the cone half-angles
  float outer_cone;
  uint32_t reserved2[3];
};
static_assert(sizeof(Light) == 72);

// What an emitter gives off: smoke (a plume rising and drifting downwind) or fire (flames and
// sparks, with smoke of its own above them).
enum class EmitterKind : uint8_t { Smoke = 0, Fire = 1 };
inline constexpr uint8_t kEmitterKindMax = 1;

struct Emitter {
  StringRef name;
  uint8_t kind;  // EmitterKind
  uint8_t reserved0[3];
  float position[3];  // where the particles start: a chimney's top, a fire's base
  float rate;         // how many particles, times the kind's own number (0 < rate <= kMaxEmitterRate)
  float size;         // how large they grow, times the kind's own size (0 < size <= kMaxEmitterSize)
  uint32_t reserved1;
};
static_assert(sizeof(Emitter) == 32);
inline constexpr float kMaxEmitterRate = 4.0f;
inline constexpr float kMaxEmitterSize = 10.0f;
// The most emitters a scene has: the viewer draws them all in one draw (MEADOW_MAX_EMITTERS).
inline constexpr uint32_t kMaxEmitters = 16;

struct TourSample {
  float position[3];
  float arc_length;  // metres from the start, non-decreasing
  float target[3];
  float time;  // seconds from the start at the tour's speed
};
static_assert(sizeof(TourSample) == 32);

inline constexpr uint32_t kPathLoops = 1u << 0;  // path flag
// The viewer adds a gentle bob and sway to the baked path, as of a balloon in moving air.
inline constexpr uint32_t kPathSways = 1u << 1;
inline constexpr uint32_t kKnownPathFlags = kPathLoops | kPathSways;

struct AnimationPath {
  StringRef name;
  uint32_t first_sample;  // into PathSamples
  uint32_t sample_count;
  float sample_rate;  // samples per second
  uint32_t flags;     // kPath* bits
  uint32_t mesh;      // the mesh it moves (a balloon pack: its rig's), or kNone
  uint32_t reserved[2];
};
static_assert(sizeof(AnimationPath) == 32);

struct PathSample {
  float position[3];
  float rotation[4];  // unit quaternion x y z w
  float reserved;
};
static_assert(sizeof(PathSample) == 32);

// ---- Scene --------------------------------------------------------------------------------

struct Sky {
  uint32_t day_cubemap;    // texture index (a cubemap) or kNone
  uint32_t night_cubemap;  // texture index (a cubemap) or kNone
  float day_ambient[3];
  float night_ambient[3];
  float night_sun_color[3];  // the moon
  uint32_t reserved;
};
static_assert(sizeof(Sky) == 48);

struct SceneSettings {
  float camera_position[3];
  float camera_target[3];
  float fov_y_degrees;
  float near_plane;
  float far_plane;
  float move_speed;  // metres per second
  float fog_color[3];
  float fog_density;
  float fog_density_step;  // per key press
  uint32_t fog_enabled;
  uint32_t rain_enabled;
  uint32_t rain_drop_count;
  float rain_speed;   // metres per second
  float rain_radius;  // metres around the camera
  float tour_speed;   // metres per second along the baked tour
  uint32_t start_at_night;
  // Aerial perspective: the distance (m) at which the air hides 63% of a surface behind the
  // sky's colour; 0 (and packs from before it was stored): no haze.
  float haze_distance;
  uint32_t reserved[9];
};
static_assert(sizeof(SceneSettings) == 128);

struct PackRef {
  StringRef file;  // file name, relative to the scene pack's folder
  uint16_t kind;   // PackKind
  uint16_t reserved0;
  uint64_t content_hash;  // the referenced pack's FileHeader::content_hash
  uint64_t file_size;
};
static_assert(sizeof(PackRef) == 24);

// ---- Where the camera may go ---------------------------------------------------------------

inline constexpr uint32_t kCameraBox = 1u << 0;  // min and max hold a box (else both are zero)
inline constexpr uint32_t kKnownCameraFlags = kCameraBox;

// The free-flight camera's limits: inside the box (max[1] is the ceiling) when kCameraBox is
// set, and at least `clearance` metres above the ground of the static pack's heightfield.
struct CameraBounds {
  float min[3];
  float max[3];     // min <= max on every axis
  float clearance;  // metres, >= 0
  uint32_t flags;   // kCamera* bits
};
static_assert(sizeof(CameraBounds) == 32);

// The height of a sample where no ground lies below it (the highest of no surfaces).
inline constexpr float kNoGround = -std::numeric_limits<float>::infinity();

// The ground the camera stays above, as a regular grid on the x/z plane. Sample (c, r) lies at
// world (x, z) = (origin[0] + c * cell_size, origin[1] + r * cell_size) and is GroundHeights
// element r * columns + c: the height of the highest ground surface there, or kNoGround.
struct GroundGrid {
  float origin[2];   // world x and z of sample (0, 0)
  float cell_size;   // metres between neighbouring samples, > 0
  uint32_t columns;  // samples along x, 2 to kMaxGroundSamples
  uint32_t rows;     // samples along z, 2 to kMaxGroundSamples
  float min_height;  // the lowest and highest sample that is not kNoGround (0 and 0 when
  float max_height;  // every sample is)
  uint32_t reserved;
};
static_assert(sizeof(GroundGrid) == 32);

// Compile-time map from a table struct to its chunk kind.
template <class T> struct TableKind;
template <> struct TableKind<VertexLayout> { static constexpr ChunkKind value = ChunkKind::VertexLayouts; };
template <> struct TableKind<Batch> { static constexpr ChunkKind value = ChunkKind::Batches; };
template <> struct TableKind<Mesh> { static constexpr ChunkKind value = ChunkKind::Meshes; };
template <> struct TableKind<Material> { static constexpr ChunkKind value = ChunkKind::Materials; };
template <> struct TableKind<Texture> { static constexpr ChunkKind value = ChunkKind::Textures; };
template <> struct TableKind<Instance> { static constexpr ChunkKind value = ChunkKind::Instances; };
template <> struct TableKind<Light> { static constexpr ChunkKind value = ChunkKind::Lights; };
template <> struct TableKind<TourSample> { static constexpr ChunkKind value = ChunkKind::Tour; };
template <> struct TableKind<AnimationPath> { static constexpr ChunkKind value = ChunkKind::Paths; };
template <> struct TableKind<PathSample> { static constexpr ChunkKind value = ChunkKind::PathSamples; };
template <> struct TableKind<Sky> { static constexpr ChunkKind value = ChunkKind::Sky; };
template <> struct TableKind<SceneSettings> { static constexpr ChunkKind value = ChunkKind::Settings; };
template <> struct TableKind<PackRef> { static constexpr ChunkKind value = ChunkKind::PackRefs; };
template <> struct TableKind<CameraBounds> { static constexpr ChunkKind value = ChunkKind::CameraBounds; };
template <> struct TableKind<Emitter> { static constexpr ChunkKind value = ChunkKind::Emitters; };
template <> struct TableKind<GroundGrid> { static constexpr ChunkKind value = ChunkKind::GroundGrid; };

template <class T>
concept TableRow = std::is_trivially_copyable_v<T> && std::is_standard_layout_v<T> &&
                   requires { TableKind<T>::value; };

// Names for messages and tools; nullptr for values this version does not know.
const char* chunk_kind_name(uint32_t kind);
const char* codec_name(uint16_t codec);
const char* pack_kind_name(uint16_t kind);
const char* texture_format_name(uint8_t format);

// The file a pack of each kind has in a cooked folder: its kind's name and ".mpk"
// ("static.mpk"), the one place the names are made. Empty for a kind this version does not
// know. pack_kind_of_file reads the kind back from such a name (or the bare name, "static").
std::string pack_file_name(PackKind kind);
std::optional<PackKind> pack_kind_of_file(std::string_view file);

}  // namespace meadow::pack
