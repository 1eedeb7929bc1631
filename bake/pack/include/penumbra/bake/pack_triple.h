// What a pack stores of an object's triple product data (format 1.6; docs/PACK_FORMAT.md "Triple
// product"; reader: runtime::PackView::triple, runtime/triple_relight.h for the quantities): the
// per-vertex visibility rows (bake::bakeTripleVisibility) and the BRDF tables of its material
// (core::buildBrdfTable), which several objects may share.
#pragma once

#include <penumbra/core/brdf_table.h>
#include <penumbra/core/haar_rows.h>

#include <memory>
#include <vector>

namespace penumbra::bake {

// One material: 1..4 lobes on one layout (each table's layout equal to `layout`).
struct PackTripleMaterial {
  core::BrdfTableLayout layout;
  std::vector<core::BrdfTable> lobes;
};

struct PackTriple {
  core::HaarRows visibility;  // rows = the object's vertices, face size = the material's
  // Objects holding the same pointer share one TMAT and its TLOBs in the file.
  std::shared_ptr<const PackTripleMaterial> material;
};

}  // namespace penumbra::bake
