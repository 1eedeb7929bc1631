// The wavelet stage of the .pnb reader (docs/PACK_FORMAT.md, "Wavelet transport (1.1)"): an
// object's WVLT header bound to its eight arrays, then the light-major run structure of
// core::WaveletTransport (Ng, Ramamoorthi & Hanrahan 2003) walked once per header.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/pack_parser.h"

namespace penumbra::runtime {

// The WVLT header and its eight arrays. Sizes are bound here; the run structure is walked in
// checkWaveletContents.
core::Status PackParser::parseWavelet(std::size_t object, std::uint32_t headerChunk,
                                      const std::string& owner, PackView::Object& o) {
  std::size_t hc = 0;
  if (core::Status s = bindChunk(headerChunk, pack::kChunkWavelet, owner, hc); !s) return s;
  const std::uint64_t h = chunks_[hc].offset;
  PackWaveletInfo& w = o.wavelet;
  const std::string who = owner + "'s wavelet transport";
  const std::uint32_t layout = u32(h + pack::kWvltLayout);
  if (layout != pack::kWaveletLayoutVersion) {
    return fail(who + " has layout version " + std::to_string(layout) + ", expected " +
                std::to_string(pack::kWaveletLayoutVersion) + "; file corrupt");
  }
  w.faceSize = u32(h + pack::kWvltFaceSize);
  w.rows = u32(h + pack::kWvltRows);
  const std::uint32_t rowKind = u32(h + pack::kWvltRowKind);
  w.width = u32(h + pack::kWvltWidth);
  w.height = u32(h + pack::kWvltHeight);
  const std::uint32_t valueType = u32(h + pack::kWvltValueType);
  w.bits = u32(h + pack::kWvltBits);
  const std::uint32_t flags = u32(h + pack::kWvltFlags);
  const std::uint32_t blockRows = u32(h + pack::kWvltBlockRows);
  w.lights = u64(h + pack::kWvltLights);
  w.runs = u64(h + pack::kWvltRuns);
  w.nonZeros = u64(h + pack::kWvltNonZeros);
  const std::uint32_t n = w.faceSize;
  if (n < 1 || n > 1024 || (n & (n - 1)) != 0) {
    return fail(who + " has cube face size " + std::to_string(n) +
                ", not a power of two in 1..1024; file corrupt");
  }
  if (w.lights != 6ull * n * n) {
    return fail(who + " has " + std::to_string(w.lights) + " lights for face size " +
                std::to_string(n) + " (expected 6·N²); file corrupt");
  }
  if (rowKind == static_cast<std::uint32_t>(WaveletRows::kVertices)) {
    w.rowKind = WaveletRows::kVertices;
    if (w.rows != o.info.vertexCount || w.width != 0 || w.height != 0) {
      return fail(who + " has " + std::to_string(w.rows) + " vertex rows but the object has " +
                  std::to_string(o.info.vertexCount) + " vertices; file corrupt");
    }
  } else if (rowKind == static_cast<std::uint32_t>(WaveletRows::kPixels)) {
    w.rowKind = WaveletRows::kPixels;
    if (w.width == 0 || w.height == 0 || std::uint64_t{w.width} * w.height != w.rows) {
      return fail(who + " has " + std::to_string(w.rows) + " pixel rows for a " +
                  std::to_string(w.width) + "x" + std::to_string(w.height) +
                  " image; file corrupt");
    }
  } else {
    return fail(who + " has row kind " + std::to_string(rowKind) +
                ", expected 0 (vertices) or 1 (pixels); file corrupt");
  }
  if (valueType != pack::kWaveletValueFloat32 && valueType != pack::kWaveletValueInt8) {
    return fail(who + " has value type " + std::to_string(valueType) +
                ", expected 0 (float32) or 1 (int8); file corrupt");
  }
  w.quantized = valueType == pack::kWaveletValueInt8;
  if (w.quantized ? (w.bits < 6 || w.bits > 8) : w.bits != 0) {
    return fail(who + " has " + std::to_string(w.bits) + " bits for " +
                (w.quantized ? "int8 values (expected 6..8)" : "float values (expected 0)") +
                "; file corrupt");
  }
  w.dithered = (flags & pack::kWaveletFlagDithered) != 0;
  if (blockRows != static_cast<std::uint32_t>(core::kWaveletBlockRows)) {
    return fail(who + " has blocks of " + std::to_string(blockRows) + " rows, expected 256" +
                "; file corrupt");
  }
  const std::uint64_t counts[pack::kWaveletArrayCount] = {
      w.lights + 1, w.runs,   w.quantized ? w.runs : 0, w.runs + 1, w.nonZeros,
      w.nonZeros,   w.lights, std::uint64_t{w.rows} * 3};
  waveletChunkOf_[object][0] = hc;
  for (std::size_t k = 0; k < pack::kWaveletArrayCount; ++k) {
    const std::uint32_t type = pack::kWaveletArrayTypes[k];
    const std::uint32_t index = u32(h + pack::kWvltChunks + 4 * k);
    if (k == pack::kWaveletSlotScales && !w.quantized) {
      if (index != pack::kNoChunk) {
        return fail(who + " has float values but names a WSCL chunk; file corrupt");
      }
      waveletChunkOf_[object][k + 1] = SIZE_MAX;
      continue;
    }
    std::size_t ci = 0;
    if (core::Status s = bindChunk(index, type, owner, ci); !s) return s;
    if (chunks_[ci].count != counts[k]) {
      return fail(who + ": its " + typeName(type) + " chunk holds " +
                  std::to_string(chunks_[ci].count) + " elements, expected " +
                  std::to_string(counts[k]) + "; file corrupt");
    }
    if (k == pack::kWaveletSlotValues &&
        chunks_[ci].elementType() !=
            (w.quantized ? pack::ElementType::kInt8 : pack::ElementType::kFloat32)) {
      return fail(who + ": its WVAL chunk's element type does not match the header's value type" +
                  "; file corrupt");
    }
    o.wv[k] = d_ + chunks_[ci].offset;
    waveletChunkOf_[object][k + 1] = ci;
  }
  for (std::size_t k = pack::kWvltReserved; k < pack::kWaveletHeaderSize; ++k) {
    if (d_[h + k] != 0) {
      return fail(who + " has non-zero reserved header bytes; file corrupt");
    }
  }
  o.info.hasWavelet = true;
  return core::Status::ok();
}

core::Status PackParser::checkWaveletContents(std::size_t object, const PackView::Object& o,
                                              const std::string& ownerName) {
  Chunk& header = chunks_[waveletChunkOf_[object][0]];
  if (header.contentChecked) return core::Status::ok();
  const PackWaveletInfo& w = o.wavelet;
  const std::string who = ownerName + "'s wavelet transport";
  auto rd64 = [](const unsigned char* p, std::uint64_t k) {
    std::uint64_t v;
    std::memcpy(&v, p + 8 * k, 8);
    return v;
  };
  auto rd32 = [](const unsigned char* p, std::uint64_t k) {
    std::uint32_t v;
    std::memcpy(&v, p + 4 * k, 4);
    return v;
  };
  auto rdf = [](const unsigned char* p, std::uint64_t k) {
    float v;
    std::memcpy(&v, p + 4 * k, 4);
    return v;
  };
  const unsigned char *lrb = o.wv[0], *blk = o.wv[1], *scl = o.wv[2], *nzb = o.wv[3],
                      *idx = o.wv[4], *val = o.wv[5], *nrm = o.wv[6], *alb = o.wv[7];
  const std::uint64_t blocks =
      (std::uint64_t{w.rows} + core::kWaveletBlockRows - 1) / core::kWaveletBlockRows;
  if (rd64(lrb, 0) != 0 || rd64(lrb, w.lights) != w.runs) {
    return fail(who + ": light run table starts at " + std::to_string(rd64(lrb, 0)) +
                " and ends at " + std::to_string(rd64(lrb, w.lights)) + ", expected 0 and " +
                std::to_string(w.runs) + " runs; file corrupt");
  }
  if (rd64(nzb, 0) != 0 || rd64(nzb, w.runs) != w.nonZeros) {
    return fail(who + ": run offsets start at " + std::to_string(rd64(nzb, 0)) + " and end at " +
                std::to_string(rd64(nzb, w.runs)) + ", expected 0 and " +
                std::to_string(w.nonZeros) + " non-zeros; file corrupt");
  }
  const int q = w.quantized ? (1 << (w.bits - 1)) - 1 : 0;
  for (std::uint64_t j = 0; j < w.lights; ++j) {
    const std::uint64_t h0 = rd64(lrb, j), h1 = rd64(lrb, j + 1);
    if (h1 < h0 || h1 > w.runs) {
      return fail(who + ": light " + std::to_string(j) + " has runs " + std::to_string(h0) + ".." +
                  std::to_string(h1) + ", not increasing within " + std::to_string(w.runs) +
                  "; file corrupt");
    }
    std::uint64_t prevBlock = 0;
    for (std::uint64_t h = h0; h < h1; ++h) {
      const std::uint32_t b = rd32(blk, h);
      if (b >= blocks || (h > h0 && b <= prevBlock)) {
        return fail(who + ": run " + std::to_string(h) + " of light " + std::to_string(j) +
                    " is for block " + std::to_string(b) + " (" + std::to_string(blocks) +
                    " blocks, increasing per light); file corrupt");
      }
      prevBlock = b;
      const std::uint64_t e0 = rd64(nzb, h), e1 = rd64(nzb, h + 1);
      const std::uint64_t blockRows = std::min<std::uint64_t>(
          core::kWaveletBlockRows,
          std::uint64_t{w.rows} - std::uint64_t{b} * core::kWaveletBlockRows);
      if (e1 <= e0 || e1 > w.nonZeros || e1 - e0 > blockRows) {
        return fail(who + ": run " + std::to_string(h) + " spans non-zeros " + std::to_string(e0) +
                    ".." + std::to_string(e1) + " (1.." + std::to_string(blockRows) +
                    " expected, within " + std::to_string(w.nonZeros) + "); file corrupt");
      }
      for (std::uint64_t e = e0; e < e1; ++e) {
        if (idx[e] >= blockRows || (e > e0 && idx[e] <= idx[e - 1])) {
          return fail(who + ": non-zero " + std::to_string(e) + " has in-block row " +
                      std::to_string(idx[e]) + " (block of " + std::to_string(blockRows) +
                      " rows, increasing within a run); file corrupt");
        }
      }
      if (w.quantized) {
        const float s = rdf(scl, h);
        if (!std::isfinite(s) || !(s > 0.0f)) {
          return fail(who + ": run " + std::to_string(h) + " has scale " + std::to_string(s) +
                      ", expected finite and > 0; file corrupt");
        }
      }
    }
  }
  for (std::uint64_t e = 0; e < w.nonZeros; ++e) {
    if (w.quantized) {
      const int v = static_cast<std::int8_t>(val[e]);
      if (v == 0 || v < -q || v > q) {
        return fail(who + ": value " + std::to_string(e) + " is " + std::to_string(v) +
                    ", outside ±" + std::to_string(q) + " or zero; file corrupt");
      }
    } else if (!std::isfinite(rdf(val, e))) {
      return fail(who + ": value " + std::to_string(e) + " is not finite; file corrupt");
    }
  }
  for (std::uint64_t j = 0; j < w.lights; ++j) {
    const float v = rdf(nrm, j);
    if (!std::isfinite(v) || v < 0.0f) {
      return fail(who + ": column norm " + std::to_string(j) + " is " + std::to_string(v) +
                  ", expected finite and >= 0; file corrupt");
    }
  }
  for (std::uint64_t k = 0; k < std::uint64_t{w.rows} * 3; ++k) {
    if (!std::isfinite(rdf(alb, k))) {
      return fail(who + ": albedo of row " + std::to_string(k / 3) + " is not finite" +
                  "; file corrupt");
    }
  }
  header.contentChecked = true;
  return core::Status::ok();
}

}  // namespace penumbra::runtime
