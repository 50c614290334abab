// cvrsplat::render — what in a scene would draw wrongly without an error.
//
// scene_warnings lists, once each, the problems that still leave something
// drawable but make the picture wrong or partial (class 11):
// a part whose file had no PALETTE_DATA (black voxels), and objects whose
// animation gives a non-finite location or matrix in some frame (they are
// not drawn in those frames: prepare_view skips a non-finite projection).
// A scene with nothing drawn at all is the caller's error, not a warning.
#pragma once

#include <string>
#include <vector>

#include "render/view.h"

namespace cvrsplat::render {

std::vector<std::string> scene_warnings(const Scene& scene);

}  // namespace cvrsplat::render
