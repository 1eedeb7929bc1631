#version 430 core
// The wavelet relighting product on the GPU (gl/wavelet_compute.h): B_c(v) = albedo_c(v) ·
// Σ_{selected j} L̃_{j,c} T̃_j(v) over the light-major quantized transport of core/wavelet_sparse.h,
// read as uploaded. One workgroup per 256-row block, one invocation per row of the block.
//
// No float atomics (llvmpipe has none in core GL): per selected term, the block's run of that
// light (if any) is found, and invocation t adds the run's t-th non-zero into its row's shared
// accumulator. Rows within a run are distinct, so no two invocations touch one accumulator within
// a term, and a barrier separates terms. Every row thus sums its products in term order, and,
// like the CPU relighter (runtime/wavelet_relight.cpp), keeps full runs (all 256 rows non-zero)
// and partial runs in two sums added at the end; quantized products use the CPU's 17-bit factor
// so they are exact. On an IEEE-conforming device the colours are then the CPU's bytes.
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer LightRunBegin { uint lightRunBegin[]; };  // lights + 1
layout(std430, binding = 1) readonly buffer RunBlock { uint runBlock[]; };            // runs
layout(std430, binding = 2) readonly buffer RunScale { float runScale[]; };           // runs
layout(std430, binding = 3) readonly buffer RunNnzBegin { uint runNnzBegin[]; };      // runs + 1
// Byte arrays, four bytes to a word, little-endian (byte e in word e/4, bits 8·(e%4)).
layout(std430, binding = 4) readonly buffer RowInBlock { uint rowWords[]; };
// Quantized: int8 values four to a word as above; float: one IEEE float's bits per word.
layout(std430, binding = 5) readonly buffer Values { uint valueWords[]; };
layout(std430, binding = 6) readonly buffer Albedo { float albedo[]; };  // rows · 3
struct Term {
  uint light;
  float r, g, b;
};
layout(std430, binding = 7) readonly buffer Terms { Term terms[]; };  // uTermCount, increasing
layout(std430, binding = 8) writeonly buffer Colors { float colors[]; };  // rows · 3 (vec3 per row)

uniform uint uTermCount;
uniform uint uRows;
uniform bool uQuantized;

const uint kRows = 256u;
const uint kNone = 0xFFFFFFFFu;

shared float fullSum[3u * kRows];  // channel-planar, as the CPU's dense sums
shared float partSum[3u * kRows];
shared uint runOf[kRows];          // the block's run of each term of the current chunk, or kNone

// runtime::detail::exactProductScale: c rounded to 17 significant bits (half up on the 7 bits
// dropped), 0 below 2^-100, so that c times any int8 is exact in a float.
float exactProductScale(float c) {
  if (!(abs(c) >= uintBitsToFloat(0x0D800000u))) return 0.0;
  return uintBitsToFloat((floatBitsToUint(c) + 0x40u) & ~0x7Fu);
}

uint byteAt(uint word, uint e) { return (word >> (8u * (e & 3u))) & 0xFFu; }

void main() {
  const uint block = gl_WorkGroupID.x;
  const uint t = gl_LocalInvocationID.x;
  for (uint ch = 0u; ch < 3u; ++ch) {
    fullSum[ch * kRows + t] = 0.0;
    partSum[ch * kRows + t] = 0.0;
  }
  for (uint chunk = 0u; chunk < uTermCount; chunk += kRows) {
    // Invocation t finds the run of term chunk + t in this block: runBlock increases within a
    // light, so a lower bound over the light's runs.
    memoryBarrierShared();
    barrier();
    if (chunk + t < uTermCount) {
      const uint j = terms[chunk + t].light;
      uint lo = lightRunBegin[j];
      uint hi = lightRunBegin[j + 1u];
      const uint end = hi;
      while (lo < hi) {
        const uint mid = (lo + hi) >> 1u;
        if (runBlock[mid] < block)
          lo = mid + 1u;
        else
          hi = mid;
      }
      runOf[t] = lo < end && runBlock[lo] == block ? lo : kNone;
    }
    memoryBarrierShared();
    barrier();
    const uint count = min(kRows, uTermCount - chunk);
    for (uint i = 0u; i < count; ++i) {
      const uint h = runOf[i];  // the same for every invocation: uniform control flow
      if (h == kNone) continue;
      const uint e0 = runNnzBegin[h];
      const uint n = runNnzBegin[h + 1u] - e0;
      if (t < n) {
        const uint e = e0 + t;
        const uint row = byteAt(rowWords[e >> 2u], e);
        const Term term = terms[chunk + i];
        precise vec3 c = vec3(term.r, term.g, term.b);
        precise float v;
        if (uQuantized) {
          v = float(int(byteAt(valueWords[e >> 2u], e) << 24u) >> 24);
          const float scale = runScale[h];
          c = vec3(exactProductScale(c.r * scale), exactProductScale(c.g * scale),
                   exactProductScale(c.b * scale));
        } else {
          v = uintBitsToFloat(valueWords[e]);
        }
        precise vec3 p = v * c;
        if (n == kRows) {
          fullSum[row] += p.r;
          fullSum[kRows + row] += p.g;
          fullSum[2u * kRows + row] += p.b;
        } else {
          partSum[row] += p.r;
          partSum[kRows + row] += p.g;
          partSum[2u * kRows + row] += p.b;
        }
      }
      memoryBarrierShared();
      barrier();
    }
  }
  memoryBarrierShared();
  barrier();
  const uint v = block * kRows + t;
  if (v < uRows) {
    for (uint ch = 0u; ch < 3u; ++ch) {
      precise float s = fullSum[ch * kRows + t] + partSum[ch * kRows + t];
      colors[3u * v + ch] = s * albedo[3u * v + ch];
    }
  }
}
