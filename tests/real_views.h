// The renderer tests' sweep over the real game files: every .cvr of the test
// data folder (1 in CVRSPLAT_TEST_SAMPLE under the sanitizers, testutil.h) × the
// given zooms × frames 0 and last × facings 0..7.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <initializer_list>
#include <string>

#include "core/cvr_read.h"
#include "render/render.h"
#include "tests/testutil.h"

namespace cvrsplat::test {

// Calls on_file(path, model, scene) once per file, then on_view(path, model,
// scene, spec) for each of its views (spec.zoom, .frame and .facing set, the
// rest default). A file that fails to decode is a test failure. Returns the
// number of files visited: 0 when the real data is absent.
template <class FileFn, class ViewFn>
int for_each_real_view(std::initializer_list<int> zooms, FileFn&& on_file, ViewFn&& on_view) {
  const auto files = sampled_cvr_files();
  for (const auto& path : files) {
    auto m = core::load_cvr(path);
    if (!m) {
      ADD_FAILURE() << m.error().to_string();
      continue;
    }
    const render::Scene scene = render::Scene::of(*m);
    on_file(path, *m, scene);
    const int last = std::max(1, int(m->frames)) - 1;
    for (int zoom : zooms)
      for (int frame : {0, last})
        for (int facing = 0; facing < 8; ++facing) {
          render::ViewSpec spec;
          spec.zoom = zoom;
          spec.frame = frame;
          spec.facing = facing;
          on_view(path, *m, scene, spec);
        }
  }
  return int(files.size());
}

}  // namespace cvrsplat::test
