// cvrsplat::render — the game's camera and projection setup in float32.
//
// Internal to the renderer. Every value the game stores as float32 is
// rounded to float32 here at the same point (engine-details §7); the
// arithmetic between two stores is done in double, which stands in for the
// x87's extended precision. This file is compiled with -ffp-contract=off so
// no fused multiply-add changes a rounding.
#pragma once

#include <cstdint>

#include "core/model.h"
#include "render/light_table.h"

namespace cvrsplat::render {

struct Camera {
  float C[9]{};   // camera rotation (engine-details §7: angle 1.0466667 rad)
  float R[9]{};   // facing rotation Rz(k·0.785375)
  float Q[9]{};   // C·R with rows scaled by s, s, 0.5 (engine-details §1.1)
  float tv[3]{};  // (s·T.x + 128.5, s·T.y + 128.5, (T.z + 65535)·0.5)
  float s = 0;
};

Camera make_camera(int facing, float s);

// Per object (engine-details §1.3): P = Q·M·upp, t = Q·L + tv.
struct Projection {
  float P[9]{};
  float t[3]{};
};
Projection project_object(const Camera& cam, const core::Mat3f& M, const core::Vec3f& L,
                          float upp);

// 24.8 rounding half away from zero of 256·v (engine-details §2).
int32_t round_fixed(float v);

// Chain start (engine-details §2): f = float32(P·pos + t), rounded once.
struct FixedStart {
  int32_t x, y;
  uint32_t z;  // 16.16
};
FixedStart chain_start(const Projection& p, const int16_t pos[3]);

// engine-render §1.1: L_obj = P⁻¹·(S·(C·L)), which is (R·M)⁻¹·L, quantised.
LightAngles object_light(const Camera& cam, const Projection& p, float upp,
                         const core::Vec3f& light);

}  // namespace cvrsplat::render
