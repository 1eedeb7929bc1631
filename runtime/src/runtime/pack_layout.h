// The byte layout of the .pnb pack format: the one description that the reader
// (runtime/src/runtime/pack_*.cpp) and the writer (bake/pack) both use. docs/PACK_FORMAT.md
// explains every field; this header gives each one its offset, so neither side spells a number
// twice. Private to the two of them (and their tests): users of the reader see
// penumbra/runtime/pack.h.
//
// Offsets are bytes from the start of their structure (header, chunk-table entry, record, chunk
// header); every structure is little-endian with no host padding, f64 fields 8-byte aligned.
#pragma once

#include <penumbra/core/sh.h>

#include <cstddef>
#include <cstdint>

namespace penumbra::runtime::pack {

// Reader and writer copy fields with memcpy: the host's byte order must be the file's.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the pack code assumes a little-endian host");
static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE float and double expected");

inline constexpr char kMagic[8] = {'P', 'N', 'M', 'B', 'R', 'P', 'A', 'K'};
inline constexpr std::uint32_t kVersionMajor = 1;
// The newest minor this code reads and writes. A writer stamps the oldest minor that holds what it
// writes, so a pack without the newer chunks is exactly an older file: 1.0 (mesh and SH transfer),
// 1.1 (adds the wavelet chunks), 1.2 (adds environment lighting and the scene manifest), 1.3 (adds
// surface materials, texture coordinates and base-colour images), 1.4 (adds the parameterized
// re-shading expression), 1.5 (adds glossy transfer matrices and their clustered PCA), 1.6 (adds
// triple product visibility and BRDF tables).
inline constexpr std::uint32_t kVersionMinor = 6;
inline constexpr std::uint32_t kVersionMinorBase = 0;
inline constexpr std::uint32_t kVersionMinorWavelet = 1;
inline constexpr std::uint32_t kVersionMinorScene = 2;
inline constexpr std::uint32_t kVersionMinorMaterial = 3;
inline constexpr std::uint32_t kVersionMinorReshade = 4;
inline constexpr std::uint32_t kVersionMinorGlossy = 5;
inline constexpr std::uint32_t kVersionMinorTriple = 6;

inline constexpr std::size_t kAlignment = 64;  // of every chunk and of the chunk table
inline constexpr std::uint32_t kNoChunk = 0xFFFFFFFFu;

constexpr std::uint32_t fourcc(const char (&s)[5]) {
  return std::uint32_t(std::uint8_t(s[0])) | std::uint32_t(std::uint8_t(s[1])) << 8 |
         std::uint32_t(std::uint8_t(s[2])) << 16 | std::uint32_t(std::uint8_t(s[3])) << 24;
}

// ---- Header, at offset 0 ------------------------------------------------------------------------
inline constexpr std::size_t kHeaderSize = 64;
inline constexpr std::size_t kHeaderMagic = 0;          // u8[8]
inline constexpr std::size_t kHeaderVersionMajor = 8;   // u32
inline constexpr std::size_t kHeaderVersionMinor = 12;  // u32
inline constexpr std::size_t kHeaderChunkCount = 16;    // u32
inline constexpr std::size_t kHeaderFlags = 20;         // u32, reserved: 0
inline constexpr std::size_t kHeaderTableOffset = 24;   // u64
inline constexpr std::size_t kHeaderFileSize = 32;      // u64
inline constexpr std::size_t kHeaderTableCrc = 40;      // u32
inline constexpr std::size_t kHeaderReserved = 44;      // u8[16]: 0
inline constexpr std::size_t kHeaderCrc = 60;           // u32, CRC-32 of bytes [0, kHeaderCrc)
static_assert(kHeaderReserved + 16 == kHeaderCrc && kHeaderCrc + 4 == kHeaderSize);
static_assert(kHeaderTableOffset % 8 == 0 && kHeaderFileSize % 8 == 0);

// ---- Chunk table entry --------------------------------------------------------------------------
inline constexpr std::size_t kChunkEntrySize = 32;
inline constexpr std::size_t kEntryType = 0;    // u32 fourcc
inline constexpr std::size_t kEntryFlags = 4;   // u32: low 8 bits the ElementType
inline constexpr std::size_t kEntryOffset = 8;  // u64
inline constexpr std::size_t kEntrySize = 16;   // u64
inline constexpr std::size_t kEntryCrc = 24;    // u32
inline constexpr std::size_t kEntryCount = 28;  // u32
static_assert(kEntryCount + 4 == kChunkEntrySize && kEntryOffset % 8 == 0 && kEntrySize % 8 == 0);

// Chunk flags, low 8 bits: the element type of the payload. Bits 8..31 are reserved (written 0,
// ignored on read so a newer minor version can use them).
enum class ElementType : std::uint32_t {
  kBytes = 0,
  kFloat32 = 1,
  kFloat16 = 2,
  kUint32 = 3,
  kUint64 = 4,   // 1.1
  kInt8 = 5,     // 1.1
  kFloat64 = 6,  // 1.2
  kUint16 = 7,   // 1.6
};
inline constexpr std::uint32_t kElementTypeMask = 0xFFu;

// ---- Chunk types --------------------------------------------------------------------------------
inline constexpr std::uint32_t kChunkMeta = fourcc("META");  // UTF-8 JSON
inline constexpr std::uint32_t kChunkObjects = fourcc("OBJS");
inline constexpr std::uint32_t kChunkStrings = fourcc("STRS");
inline constexpr std::uint32_t kChunkPositions = fourcc("VPOS");
inline constexpr std::uint32_t kChunkNormals = fourcc("VNRM");
inline constexpr std::uint32_t kChunkIndices = fourcc("INDX");
inline constexpr std::uint32_t kChunkTransfer = fourcc("TRSF");
// 1.1: all-frequency wavelet transport of one object (core/wavelet_sparse.h).
inline constexpr std::uint32_t kChunkWavelet = fourcc("WVLT");         // kWaveletHeaderSize bytes
inline constexpr std::uint32_t kChunkWaveletRuns = fourcc("WRUN");     // u64 lightRunBegin
inline constexpr std::uint32_t kChunkWaveletBlocks = fourcc("WBLK");   // u32 runBlock
inline constexpr std::uint32_t kChunkWaveletScales = fourcc("WSCL");   // f32 runScale
inline constexpr std::uint32_t kChunkWaveletNnz = fourcc("WNZB");      // u64 runNnzBegin
inline constexpr std::uint32_t kChunkWaveletIndices = fourcc("WIDX");  // u8 rowInBlock
inline constexpr std::uint32_t kChunkWaveletValues = fourcc("WVAL");   // i8 qvalue or f32 fvalue
inline constexpr std::uint32_t kChunkWaveletNorms = fourcc("WNRM");    // f32 columnNorm
inline constexpr std::uint32_t kChunkWaveletAlbedo = fourcc("WALB");   // f32 rows × 3
// 1.2: one environment's lighting (core::EnvironmentLighting), at most one per pack.
inline constexpr std::uint32_t kChunkEnvironment = fourcc("ENVH");          // kEnvhSize bytes
inline constexpr std::uint32_t kChunkEnvironmentRadiance = fourcc("ESHR");  // f64 RGB × 64
inline constexpr std::uint32_t kChunkEnvironmentWindowed = fourcc("ESHW");  // f64 RGB × order²
inline constexpr std::uint32_t kChunkEnvironmentWindow = fourcc("EWIN");    // f64 × order
inline constexpr std::uint32_t kChunkEnvironmentCube = fourcc("ECUB");      // f32 RGB × 6·S²
// 1.2: a baked scene's manifest, at most one per pack.
inline constexpr std::uint32_t kChunkScene = fourcc("SCNH");              // kScnhSize bytes
inline constexpr std::uint32_t kChunkSceneUnits = fourcc("SUNT");         // kSuntSize records
inline constexpr std::uint32_t kChunkSceneEnvironments = fourcc("SENV");  // kSenvSize records
inline constexpr std::uint32_t kChunkSceneObjects = fourcc("SOBJ");       // kSobjSize records
inline constexpr std::uint32_t kChunkSceneParts = fourcc("SPRT");         // kSprtSize records
// 1.3: an object's surface material, its base-colour texture coordinates and image.
inline constexpr std::uint32_t kChunkMaterial = fourcc("MATL");   // kMatlSize bytes
inline constexpr std::uint32_t kChunkTexcoords = fourcc("VTEX");  // f32 u v per vertex
inline constexpr std::uint32_t kChunkImage = fourcc("IMGE");      // kImgeHeaderSize + w·h·4 bytes

// ---- Object record (OBJS): kObjectRecordSize bytes in 1.0, the stride is OBJS size / count ------
inline constexpr std::size_t kObjectRecordSize = 256;  // the minimum stride
inline constexpr std::size_t kObjectNameOffset = 0;    // u32 into STRS
inline constexpr std::size_t kObjectNameLength = 4;    // u32
inline constexpr std::size_t kObjectVertexCount = 8;   // u32
inline constexpr std::size_t kObjectTriangleCount = 12;
inline constexpr std::size_t kObjectOrder = 16;            // u32 SH order, 0 = no transfer
inline constexpr std::size_t kObjectChannels = 20;         // u32
inline constexpr std::size_t kObjectStorage = 24;          // u32 TransferStorage
inline constexpr std::size_t kObjectFlags = 28;            // u32, kObjectFlag* bits
inline constexpr std::size_t kObjectWorldFromObject = 32;  // f64[16], column-major
inline constexpr std::size_t kObjectAlbedo = 160;          // f32[3]
inline constexpr std::size_t kObjectPositionsChunk = 172;  // u32 chunk index of VPOS
inline constexpr std::size_t kObjectNormalsChunk = 176;    // VNRM
inline constexpr std::size_t kObjectIndicesChunk = 180;    // INDX
inline constexpr std::size_t kObjectTransferChunk = 184;   // TRSF or kNoChunk
inline constexpr std::size_t kObjectWaveletChunk = 188;    // 1.1: WVLT when kObjectFlagWavelet
inline constexpr std::size_t kObjectMaterialChunk = 192;   // 1.3: MATL when kObjectFlagMaterial
inline constexpr std::size_t kObjectReserved = 196;        // u8[60]: 0
static_assert(kObjectWorldFromObject % 8 == 0 && kObjectWorldFromObject + 16 * 8 == kObjectAlbedo);
static_assert(kObjectAlbedo + 3 * 4 == kObjectPositionsChunk);
static_assert(kObjectWaveletChunk + 4 == kObjectMaterialChunk &&
              kObjectMaterialChunk + 4 == kObjectReserved);
static_assert(kObjectReserved + 60 == kObjectRecordSize && kObjectRecordSize % 8 == 0);

inline constexpr std::uint32_t kObjectFlagAlbedoInTransfer = 1u << 0;
inline constexpr std::uint32_t kObjectFlagWavelet = 1u << 1;   // 1.1
inline constexpr std::uint32_t kObjectFlagMaterial = 1u << 2;  // 1.3

// ---- Wavelet transport header (WVLT, 1.1) -------------------------------------------------------
inline constexpr std::size_t kWaveletHeaderSize = 128;
inline constexpr std::uint32_t kWaveletLayoutVersion = 1;
inline constexpr std::size_t kWvltLayout = 0;      // u32
inline constexpr std::size_t kWvltFaceSize = 4;    // u32 N
inline constexpr std::size_t kWvltRows = 8;        // u32 R
inline constexpr std::size_t kWvltRowKind = 12;    // u32 WaveletRows
inline constexpr std::size_t kWvltWidth = 16;      // u32 (pixel rows)
inline constexpr std::size_t kWvltHeight = 20;     // u32 (pixel rows)
inline constexpr std::size_t kWvltValueType = 24;  // u32 kWaveletValue*
inline constexpr std::size_t kWvltBits = 28;       // u32
inline constexpr std::size_t kWvltFlags = 32;      // u32 kWaveletFlag*
inline constexpr std::size_t kWvltBlockRows = 36;  // u32, core::kWaveletBlockRows
inline constexpr std::size_t kWvltLights = 40;     // u64 L
inline constexpr std::size_t kWvltRuns = 48;       // u64 H
inline constexpr std::size_t kWvltNonZeros = 56;   // u64 Z
inline constexpr std::size_t kWvltChunks = 64;     // u32[kWaveletArrayCount] chunk indices
inline constexpr std::size_t kWvltReserved = 96;   // u8[32]: 0
inline constexpr std::size_t kWaveletArrayCount = 8;
static_assert(kWvltLights % 8 == 0 && kWvltChunks + 4 * kWaveletArrayCount == kWvltReserved);
static_assert(kWvltReserved + 32 == kWaveletHeaderSize);

inline constexpr std::uint32_t kWaveletValueFloat32 = 0;
inline constexpr std::uint32_t kWaveletValueInt8 = 1;
inline constexpr std::uint32_t kWaveletFlagDithered = 1u << 0;
// The arrays in kWvltChunks order (also PackView's order).
inline constexpr std::uint32_t kWaveletArrayTypes[kWaveletArrayCount] = {
    kChunkWaveletRuns,    kChunkWaveletBlocks, kChunkWaveletScales, kChunkWaveletNnz,
    kChunkWaveletIndices, kChunkWaveletValues, kChunkWaveletNorms,  kChunkWaveletAlbedo};
inline constexpr std::size_t kWaveletSlotScales = 2;  // kNoChunk for float values
inline constexpr std::size_t kWaveletSlotValues = 5;

// ---- Environment lighting header (ENVH, 1.2) ---------------------------------------------------
// Strings are (u32 offset, u32 length) pairs into STRS.
inline constexpr std::size_t kEnvhSize = 128;
inline constexpr std::uint32_t kEnvhLayoutVersion = 1;
inline constexpr std::size_t kEnvhLayout = 0;          // u32
inline constexpr std::size_t kEnvhName = 4;            // string
inline constexpr std::size_t kEnvhSource = 12;         // string
inline constexpr std::size_t kEnvhOrder = 20;          // u32 n, 1..kMaxShOrder
inline constexpr std::size_t kEnvhRadianceOrder = 24;  // u32, kMaxShOrder
inline constexpr std::size_t kEnvhWindowMode = 28;     // u32 core::ShWindow
inline constexpr std::size_t kEnvhWindowShape = 32;    // u32 core::ShWindow, not kAuto
inline constexpr std::size_t kEnvhCubeFaceSize = 36;   // u32 S
inline constexpr std::size_t kEnvhWindowWidth = 40;    // f64
inline constexpr std::size_t kEnvhMinIrradiance = 48;  // f64
inline constexpr std::size_t kEnvhTotalEnergy = 56;    // f64
inline constexpr std::size_t kEnvhChunks = 64;         // u32[kEnvhArrayCount] chunk indices
inline constexpr std::size_t kEnvhReserved = 80;       // u8[48]: 0
inline constexpr std::size_t kEnvhArrayCount = 4;
static_assert(kEnvhWindowWidth % 8 == 0 && kEnvhMinIrradiance % 8 == 0 &&
              kEnvhTotalEnergy % 8 == 0);
static_assert(kEnvhChunks + 4 * kEnvhArrayCount == kEnvhReserved &&
              kEnvhReserved + 48 == kEnvhSize);
inline constexpr std::uint32_t kEnvhArrayTypes[kEnvhArrayCount] = {
    kChunkEnvironmentRadiance, kChunkEnvironmentWindowed, kChunkEnvironmentWindow,
    kChunkEnvironmentCube};
inline constexpr std::uint32_t kEnvironmentRadianceOrder = core::kMaxShOrder;
inline constexpr std::uint32_t kEnvironmentMaxFaceSize = 1024;
inline constexpr std::size_t kShCoefficientBytes = 3 * 8;  // ESHR, ESHW: r g b doubles
inline constexpr std::size_t kCubeTexelBytes = 3 * 4;      // ECUB: r g b floats

// ---- Scene manifest header (SCNH, 1.2) ----------------------------------------------------------
inline constexpr std::size_t kScnhSize = 64;
inline constexpr std::uint32_t kScnhLayoutVersion = 1;
inline constexpr std::size_t kScnhLayout = 0;             // u32
inline constexpr std::size_t kScnhName = 4;               // string (may be empty)
inline constexpr std::size_t kScnhUnitCount = 12;         // u32
inline constexpr std::size_t kScnhSeed = 16;              // u64
inline constexpr std::size_t kScnhEnvironmentCount = 24;  // u32
inline constexpr std::size_t kScnhObjectCount = 28;       // u32
inline constexpr std::size_t kScnhPartCount = 32;         // u32
inline constexpr std::size_t kScnhChunks = 36;    // u32[kScnhTableCount]: SUNT SENV SOBJ SPRT
inline constexpr std::size_t kScnhReserved = 52;  // u8[12]: 0
inline constexpr std::size_t kScnhTableCount = 4;
static_assert(kScnhSeed % 8 == 0 && kScnhChunks + 4 * kScnhTableCount == kScnhReserved);
static_assert(kScnhReserved + 12 == kScnhSize);
inline constexpr std::uint32_t kScnhTableTypes[kScnhTableCount] = {
    kChunkSceneUnits, kChunkSceneEnvironments, kChunkSceneObjects, kChunkSceneParts};

// SUNT: one bake unit (its own pack file in the scene directory).
inline constexpr std::size_t kSuntSize = 24;
inline constexpr std::size_t kSuntId = 0;          // string
inline constexpr std::size_t kSuntKind = 8;        // u32 SceneUnitKind
inline constexpr std::size_t kSuntFile = 12;       // string: a plain file name
inline constexpr std::size_t kSuntHeaderCrc = 20;  // u32: the unit file's u32 at kHeaderCrc
static_assert(kSuntHeaderCrc + 4 == kSuntSize);

// SENV: one environment of the scene.
inline constexpr std::size_t kSenvSize = 24;
inline constexpr std::size_t kSenvName = 0;       // string
inline constexpr std::size_t kSenvSource = 8;     // string
inline constexpr std::size_t kSenvUnit = 16;      // u32 index into SUNT
inline constexpr std::size_t kSenvReserved = 20;  // u32: 0
static_assert(kSenvReserved + 4 == kSenvSize);

// SOBJ: one scene object; its parts are SPRT[firstPart, firstPart + partCount).
inline constexpr std::size_t kSobjSize = 128;
inline constexpr std::size_t kSobjName = 0;             // string
inline constexpr std::size_t kSobjFlags = 8;            // u32 kSobjFlag*
inline constexpr std::size_t kSobjInstanceOf = 12;      // string, length 0 (offset 0) = none
inline constexpr std::size_t kSobjShUnit = 20;          // u32 index into SUNT or kNoSceneUnit
inline constexpr std::size_t kSobjWaveletUnit = 24;     // u32
inline constexpr std::size_t kSobjMeshUnit = 28;        // u32
inline constexpr std::size_t kSobjFirstPart = 32;       // u32
inline constexpr std::size_t kSobjPartCount = 36;       // u32
inline constexpr std::size_t kSobjBakedFromWorld = 40;  // f64[9], column-major (glm::dmat3)
inline constexpr std::size_t kSobjReserved = 112;       // u8[16]: 0
static_assert(kSobjBakedFromWorld % 8 == 0 && kSobjBakedFromWorld + 9 * 8 == kSobjReserved);
static_assert(kSobjReserved + 16 == kSobjSize);
inline constexpr std::uint32_t kSobjFlagHero = 1u << 0;

// SPRT: one mesh part of an object.
inline constexpr std::size_t kSprtSize = 144;
inline constexpr std::size_t kSprtName = 0;              // string
inline constexpr std::size_t kSprtPackObject = 8;        // string: the object's name in its packs
inline constexpr std::size_t kSprtWorldFromObject = 16;  // f64[16], column-major (glm::dmat4)
static_assert(kSprtWorldFromObject % 8 == 0 && kSprtWorldFromObject + 16 * 8 == kSprtSize);

// ---- Surface material (MATL, 1.3) ---------------------------------------------------------------
// glTF 2.0 §3.9 as bake::SurfaceMaterial holds it; runtime::PackMaterial is the decoded form.
inline constexpr std::size_t kMatlSize = 64;
inline constexpr std::uint32_t kMatlLayoutVersion = 1;
inline constexpr std::size_t kMatlLayout = 0;            // u32
inline constexpr std::size_t kMatlFlags = 4;             // u32 kMatlFlag*
inline constexpr std::size_t kMatlAlphaMode = 8;         // u32 runtime::PackAlphaMode
inline constexpr std::size_t kMatlAlphaCutoff = 12;      // f32, finite, >= 0
inline constexpr std::size_t kMatlBaseColorFactor = 16;  // f32[4] linear RGBA, each in [0, 1]
inline constexpr std::size_t kMatlTransmission = 32;     // f32 in [0, 1]
inline constexpr std::size_t kMatlTexcoordsChunk = 36;   // u32 VTEX or kNoChunk
inline constexpr std::size_t kMatlImageChunk = 40;       // u32 IMGE or kNoChunk (as VTEX)
inline constexpr std::size_t kMatlReserved = 44;         // u8[20]: 0
static_assert(kMatlBaseColorFactor + 4 * 4 == kMatlTransmission &&
              kMatlTransmission + 4 == kMatlTexcoordsChunk);
static_assert(kMatlImageChunk + 4 == kMatlReserved && kMatlReserved + 20 == kMatlSize);
inline constexpr std::uint32_t kMatlFlagDoubleSided = 1u << 0;
// Every other flag bit is 0: a new bit would change how the surface is drawn, which an older
// reader must not miss, so it comes with a new layout version.
inline constexpr std::uint32_t kMatlFlagsKnown = kMatlFlagDoubleSided;
inline constexpr std::uint32_t kMaxAlphaMode = 2;  // kOpaque 0, kMask 1, kBlend 2

// VTEX: u v float32 per vertex.
inline constexpr std::size_t kTexcoordBytes = 2 * 4;

// ---- Base-colour image (IMGE, 1.3): a header, then the texels -----------------------------------
inline constexpr std::size_t kImgeHeaderSize = 16;
inline constexpr std::size_t kImgeWidth = 0;      // u32, >= 1
inline constexpr std::size_t kImgeHeight = 4;     // u32, >= 1
inline constexpr std::size_t kImgeFormat = 8;     // u32 kImageFormat*
inline constexpr std::size_t kImgeReserved = 12;  // u32: 0
inline constexpr std::size_t kImgeTexels = 16;    // u8[w·h·4], row-major, row 0 the top row
static_assert(kImgeReserved + 4 == kImgeTexels && kImgeTexels == kImgeHeaderSize);
// RGBA8: r g b sRGB-encoded, a linear (glTF's base-colour texture as its PNG or JPEG holds it).
inline constexpr std::uint32_t kImageFormatSrgba8 = 0;
inline constexpr std::size_t kImageTexelBytes = 4;

// ---- Parameterized re-shading (RSHH, 1.4): runtime/reshade.h's expression, one per pack -------
inline constexpr std::uint32_t kChunkReshade = fourcc("RSHH");                 // kRshhSize bytes
inline constexpr std::uint32_t kChunkReshadeVariableObjects = fourcc("RSVO");  // u32 per variable
inline constexpr std::uint32_t kChunkReshadeVariableAlbedo = fourcc("RSVA");   // f32 RGB per var.
inline constexpr std::uint32_t kChunkReshadeParents = fourcc("RSMP");          // u32 per monomial
inline constexpr std::uint32_t kChunkReshadeVariables = fourcc("RSMV");        // u32 per monomial
inline constexpr std::uint32_t kChunkReshadeSignatures = fourcc("RSSB");  // u32, signatures + 1
inline constexpr std::uint32_t kChunkReshadeSignatureMonomials = fourcc("RSSM");  // u32
inline constexpr std::uint32_t kChunkReshadeObjectRows = fourcc("RSOB");     // u32, objects + 1
inline constexpr std::uint32_t kChunkReshadeRowSignatures = fourcc("RSRS");  // u32 per row
inline constexpr std::uint32_t kChunkReshadeCoefficients = fourcc("RSCF");   // f32
inline constexpr std::size_t kRshhSize = 96;
inline constexpr std::uint32_t kRshhLayoutVersion = 1;
inline constexpr std::size_t kRshhLayout = 0;         // u32
inline constexpr std::size_t kRshhOrder = 4;          // u32 SH order, 1..8
inline constexpr std::size_t kRshhChannels = 8;       // u32 coefficient channels, 1 or 3
inline constexpr std::size_t kRshhBounces = 12;       // u32
inline constexpr std::size_t kRshhVariables = 16;     // u32, >= 1
inline constexpr std::size_t kRshhMonomials = 20;     // u32, >= 1
inline constexpr std::size_t kRshhSignatures = 24;    // u32, >= 1
inline constexpr std::size_t kRshhObjects = 28;       // u32: the pack's object count
inline constexpr std::size_t kRshhRows = 32;          // u32: Σ vertex counts, >= 1
inline constexpr std::size_t kRshhPad = 36;           // u32: 0
inline constexpr std::size_t kRshhCoefficients = 40;  // u64 (below 2^32: the chunk count)
inline constexpr std::size_t kRshhChunks = 48;        // u32[kRshhArrayCount] chunk indices
inline constexpr std::size_t kRshhReserved = 84;      // u8[12]: 0
inline constexpr std::size_t kRshhArrayCount = 9;
static_assert(kRshhCoefficients % 8 == 0 && kRshhChunks + 4 * kRshhArrayCount == kRshhReserved &&
              kRshhReserved + 12 == kRshhSize);
inline constexpr std::uint32_t kRshhArrayTypes[kRshhArrayCount] = {
    kChunkReshadeVariableObjects, kChunkReshadeVariableAlbedo, kChunkReshadeParents,
    kChunkReshadeVariables,       kChunkReshadeSignatures,     kChunkReshadeSignatureMonomials,
    kChunkReshadeObjectRows,      kChunkReshadeRowSignatures,  kChunkReshadeCoefficients};

// ---- Glossy transfer (GLSH, 1.5): one object's runtime/glossy_transfer.h data -----------------
// The header names its object by index (no field of the object record points to it); at most one
// GLSH per object. Its arrays: GMTX (whole matrices) or GCLU GBAS GWGT (+ GWSC for int16 weights).
inline constexpr std::uint32_t kChunkGlossy = fourcc("GLSH");              // kGlshSize bytes
inline constexpr std::uint32_t kChunkGlossyMatrices = fourcc("GMTX");      // f32 V × D
inline constexpr std::uint32_t kChunkGlossyClusters = fourcc("GCLU");      // u32 per vertex
inline constexpr std::uint32_t kChunkGlossyBasis = fourcc("GBAS");         // f32 K·(N+1) × D
inline constexpr std::uint32_t kChunkGlossyWeights = fourcc("GWGT");       // f32, or i16 as bytes
inline constexpr std::uint32_t kChunkGlossyWeightScales = fourcc("GWSC");  // f32 K × N
inline constexpr std::size_t kGlshSize = 128;
inline constexpr std::uint32_t kGlshLayoutVersion = 1;
inline constexpr std::size_t kGlshLayout = 0;          // u32
inline constexpr std::size_t kGlshObject = 4;          // u32 index into OBJS
inline constexpr std::size_t kGlshOrder = 8;           // u32 n, 2..kMaxGlossyOrder
inline constexpr std::size_t kGlshChannels = 12;       // u32 1 or 3
inline constexpr std::size_t kGlshStorage = 16;        // u32 runtime::GlossyStorage
inline constexpr std::size_t kGlshVertices = 20;       // u32 = the object's vertex count
inline constexpr std::size_t kGlshClusters = 24;       // u32 K (CPCA, >= 1), 0 for matrices
inline constexpr std::size_t kGlshVectors = 28;        // u32 N (CPCA, <= kMaxGlossyVectors)
inline constexpr std::size_t kGlshWeightType = 32;     // u32 runtime::GlossyWeightType (CPCA)
inline constexpr std::size_t kGlshMode = 36;           // u32 runtime::GlossyTransferMode
inline constexpr std::size_t kGlshLobe = 40;           // u32 core::LobeKind
inline constexpr std::size_t kGlshLobeParameter = 44;  // f32 Phong exponent or GGX α
inline constexpr std::size_t kGlshSpecular = 48;       // f32[3] in [0, 1]
inline constexpr std::size_t kGlshError = 60;          // f32 relative CPCA error, >= 0
inline constexpr std::size_t kGlshChunks = 64;         // u32[kGlshArrayCount] chunk indices
inline constexpr std::size_t kGlshReserved = 84;       // u8[44]: 0
inline constexpr std::size_t kGlshArrayCount = 5;
static_assert(kGlshChunks + 4 * kGlshArrayCount == kGlshReserved &&
              kGlshReserved + 44 == kGlshSize);
// Slots of kGlshChunks; unused slots hold kNoChunk.
inline constexpr std::uint32_t kGlshArrayTypes[kGlshArrayCount] = {
    kChunkGlossyMatrices, kChunkGlossyClusters, kChunkGlossyBasis, kChunkGlossyWeights,
    kChunkGlossyWeightScales};
inline constexpr std::uint32_t kMaxGlossyOrder = 6;
inline constexpr std::uint32_t kMaxGlossyVectors = 64;
inline constexpr std::uint32_t kMaxGlossyLobeKind = 1;  // kPhong 0, kGgx 1

// ---- Triple product (1.6): core/haar_rows.h rows, per object and per material -----------------
// TVIS names its object by index (no field of the object record points to it; at most one per
// object) and its material's TMAT, which names its lobes' TLOB records; several objects may share
// one TMAT. TVIS and every TLOB hold one set of Haar-rows arrays: THFB THSC THIX THVL.
inline constexpr std::uint32_t kChunkTripleVisibility = fourcc("TVIS");  // kTvisSize bytes
inline constexpr std::uint32_t kChunkTripleMaterial = fourcc("TMAT");    // kTmatSize bytes
inline constexpr std::uint32_t kChunkTripleLobe = fourcc("TLOB");        // kTlobSize bytes
inline constexpr std::uint32_t kChunkHaarFaceBegin = fourcc("THFB");     // u64 rows·6 + 1
inline constexpr std::uint32_t kChunkHaarFaceScale = fourcc("THSC");     // f32 rows·6 (int8 rows)
inline constexpr std::uint32_t kChunkHaarIndex = fourcc("THIX");         // u16 per non-zero
inline constexpr std::uint32_t kChunkHaarValue = fourcc("THVL");         // i8 or f32 per non-zero
inline constexpr std::size_t kHaarArrayCount = 4;
inline constexpr std::uint32_t kHaarArrayTypes[kHaarArrayCount] = {
    kChunkHaarFaceBegin, kChunkHaarFaceScale, kChunkHaarIndex, kChunkHaarValue};
inline constexpr std::size_t kHaarSlotScale = 1;  // kNoChunk for float values
inline constexpr std::uint32_t kHaarValueFloat32 = 0;
inline constexpr std::uint32_t kHaarValueInt8 = 1;
inline constexpr std::uint32_t kTripleMaxFace = 256;  // u16 in-face indices
inline constexpr std::uint32_t kTripleMaxLobes = 4;

inline constexpr std::size_t kTvisSize = 64;
inline constexpr std::uint32_t kTvisLayoutVersion = 1;
inline constexpr std::size_t kTvisLayout = 0;      // u32
inline constexpr std::size_t kTvisObject = 4;      // u32 index into OBJS
inline constexpr std::size_t kTvisFaceSize = 8;    // u32 N, a power of two in 1..256
inline constexpr std::size_t kTvisRows = 12;       // u32 = the object's vertex count
inline constexpr std::size_t kTvisValueType = 16;  // u32 kHaarValue*
inline constexpr std::size_t kTvisBits = 20;       // u32: 6..8 for int8, 0 for float
inline constexpr std::size_t kTvisMaterial = 24;   // u32 chunk index of its TMAT
inline constexpr std::size_t kTvisReserved0 = 28;  // u32: 0
inline constexpr std::size_t kTvisNonZeros = 32;   // u64
inline constexpr std::size_t kTvisChunks = 40;     // u32[kHaarArrayCount]
inline constexpr std::size_t kTvisReserved = 56;   // u8[8]: 0
static_assert(kTvisNonZeros % 8 == 0 && kTvisChunks + 4 * kHaarArrayCount == kTvisReserved &&
              kTvisReserved + 8 == kTvisSize);

inline constexpr std::size_t kTmatSize = 64;
inline constexpr std::uint32_t kTmatLayoutVersion = 1;
inline constexpr std::size_t kTmatLayout = 0;          // u32
inline constexpr std::size_t kTmatFaceSize = 4;        // u32 N
inline constexpr std::size_t kTmatNormalFaceSize = 8;  // u32 Nn in 1..64
inline constexpr std::size_t kTmatViewFaceSize = 12;   // u32 Nv in 1..64
inline constexpr std::size_t kTmatLobeCount = 16;      // u32 in 1..kTripleMaxLobes
inline constexpr std::size_t kTmatLobes = 20;          // u32[kTripleMaxLobes] TLOB chunk indices
inline constexpr std::size_t kTmatReserved = 36;       // u8[28]: 0 (unused lobe slots kNoChunk)
static_assert(kTmatLobes + 4 * kTripleMaxLobes == kTmatReserved && kTmatReserved + 28 == kTmatSize);

inline constexpr std::size_t kTlobSize = 64;
inline constexpr std::size_t kTlobModel = 0;       // u32 core::BrdfModel
inline constexpr std::size_t kTlobExponent = 4;    // f32
inline constexpr std::size_t kTlobRoughness = 8;   // f32
inline constexpr std::size_t kTlobF0 = 12;         // f32
inline constexpr std::size_t kTlobTint = 16;       // f32[3]
inline constexpr std::size_t kTlobValueType = 28;  // u32 kHaarValue*
inline constexpr std::size_t kTlobBits = 32;       // u32
inline constexpr std::size_t kTlobEntries = 36;    // u32 normal slots × view slots
inline constexpr std::size_t kTlobNonZeros = 40;   // u64
inline constexpr std::size_t kTlobChunks = 48;     // u32[kHaarArrayCount]
static_assert(kTlobNonZeros % 8 == 0 && kTlobChunks + 4 * kHaarArrayCount == kTlobSize);

// A string field: u32 offset into STRS, then u32 length.
inline constexpr std::size_t kStringOffset = 0;
inline constexpr std::size_t kStringLength = 4;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32()). Pass the previous
// result as `crc` to continue over several pieces.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// IEEE 754 binary16 bits to float (exact: every half is a float).
float halfToFloat(std::uint16_t bits);

}  // namespace penumbra::runtime::pack
