// cvrsplat::sheet — the gallery: one static index.html that shows every
// sheet of a folder (docs/sheets.md#the-gallery).
//
// gallery_page reads DIR's *.json files, keeps the sheets this tool wrote
// (meta.app "cvrsplat" with a meta.cvrsplat block), groups each sheet's
// layer JSONs (shadow, composite, indexed) with it by meta.cvrsplat.name and
// meta.cvrsplat.layers, adds NAME.unit.json where a unit sheet has one, and
// embeds all of it in the page: the page needs no server and no network, and
// works from file:// (Chromium forbids fetch() of local files there). The
// page draws each frame from the TexturePacker JSON as written, so it also
// proves that JSON. Files that are not such sheets, or unreadable, are
// skipped and named in `skipped`; sheets come in file-name order, so the
// same folder always gives the same bytes. Nothing here throws.
//
// RECURSIVE also reads the folders below DIR, down to kGalleryMaxDepth levels
// and without following symbolic links to folders (so a link cycle ends):
// a sheet in SUB/ is shown as SUB/NAME, its images by their paths from DIR.
#pragma once

#include <string>
#include <vector>

#include "core/result.h"

namespace cvrsplat::sheet {

struct Gallery {
  std::string html;
  int sheets = 0;
  std::vector<std::string> skipped;  // "file: why"
};

// A JSON file larger than this is skipped (a 4096-frame, 8-facing sheet is ~15 MB).
inline constexpr size_t kGalleryMaxJsonBytes = 64u << 20;
// Folder levels below DIR that a recursive gallery reads.
inline constexpr int kGalleryMaxDepth = 16;

core::Result<Gallery> gallery_page(const std::string& dir, bool recursive = false);

// gallery_page, then DIR/index.html written atomically.
core::Result<Gallery> write_gallery(const std::string& dir, bool recursive = false);

}  // namespace cvrsplat::sheet
