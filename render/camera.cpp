// Compiled with -ffp-contract=off (render/CMakeLists.txt): see camera.h.
#include "render/camera.h"

#include <cmath>

namespace cvrsplat::render {
namespace {

inline float f32(double v) { return float(v); }

// Row-major 3×3 product with one float32 store per element (0x644280).
void mul33(const float* a, const float* b, float* out) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] = f32(double(a[3 * i]) * b[j] + double(a[3 * i + 1]) * b[3 + j] +
                           double(a[3 * i + 2]) * b[6 + j]);
}

// Matrix · vector with one float32 store per element (0x6444a0).
void mul3v(const float* m, const float* v, float* out) {
  for (int i = 0; i < 3; ++i)
    out[i] = f32(double(m[3 * i]) * v[0] + double(m[3 * i + 1]) * v[1] +
                 double(m[3 * i + 2]) * v[2]);
}

}  // namespace

Camera make_camera(int facing, float s) {
  Camera cam;
  cam.s = s;
  // engine-details §7: the up vector turns by −3.14/3 = −1.0466667 rad.
  const float ca = 1.0466667f;
  const float c = f32(std::cos(double(ca))), sn = f32(std::sin(double(ca)));
  const float C[9] = {1, 0, 0, 0, c, -sn, 0, -sn, -c};
  // cvr-format §4.4: angle = k·0.785375 (float32), R = Rz(angle).
  const float ang = f32(double(facing & 7) * double(0.785375f));
  const float co = f32(std::cos(double(ang))), si = f32(std::sin(double(ang)));
  const float R[9] = {co, -si, 0, si, co, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) { cam.C[i] = C[i]; cam.R[i] = R[i]; }
  mul33(C, R, cam.Q);
  // engine-details §1.1 step 6 and §1.5: rows 0, 1 times s, row 2 times zs = 0.5.
  for (int j = 0; j < 3; ++j) {
    cam.Q[j] = f32(double(cam.Q[j]) * s);
    cam.Q[3 + j] = f32(double(cam.Q[3 + j]) * s);
    cam.Q[6 + j] = f32(double(cam.Q[6 + j]) * 0.5);
  }
  // §1.2: camPos = −10000·C_row2; T = C·(scenePos − camPos) with scenePos = 0.
  float cam_pos[3], d[3], T[3];
  for (int j = 0; j < 3; ++j) cam_pos[j] = f32(-double(C[6 + j]) * 10000.0);
  for (int j = 0; j < 3; ++j) d[j] = f32(0.0 - double(cam_pos[j]));
  mul3v(C, d, T);
  // §1.1 steps 6–8: tx = s·T.x + (W>>1) + 0.5 with the 256-wide scratch window.
  const float sTx = f32(double(s) * T[0]), sTy = f32(double(s) * T[1]);
  cam.tv[0] = f32(double(sTx) + 128.0 + 0.5);
  cam.tv[1] = f32(double(sTy) + 128.0 + 0.5);
  cam.tv[2] = f32((double(T[2]) + 65535.0) * 0.5);
  return cam;
}

Projection project_object(const Camera& cam, const core::Mat3f& M, const core::Vec3f& L,
                          float upp) {
  Projection p;
  float QM[9];
  mul33(cam.Q, M.data(), QM);
  for (int i = 0; i < 9; ++i) p.P[i] = f32(double(QM[i]) * upp);
  float QL[3];
  mul3v(cam.Q, L.data(), QL);
  for (int i = 0; i < 3; ++i) p.t[i] = f32(double(QL[i]) + cam.tv[i]);
  return p;
}

int32_t round_fixed(float v) {
  // engine-details §2: m' = float32(256·v); ftol(m' ± 0.5) with chop.
  const double m = double(f32(double(v) * 256.0));
  const double r = m < 0 ? m - 0.5 : m + 0.5;
  if (!(r > -2147483648.0 && r < 2147483648.0)) return r < 0 ? INT32_MIN : INT32_MAX;
  return int32_t(r);
}

FixedStart chain_start(const Projection& p, const int16_t pos[3]) {
  float f[3];
  for (int i = 0; i < 3; ++i)
    f[i] = f32(double(p.P[3 * i]) * pos[0] + double(p.P[3 * i + 1]) * pos[1] +
               double(p.P[3 * i + 2]) * pos[2] + p.t[i]);
  FixedStart s;
  s.x = round_fixed(f[0]);
  s.y = round_fixed(f[1]);
  s.z = uint32_t(round_fixed(f[2])) << 8;  // engine-render §2: round(256·z) << 8
  return s;
}

LightAngles object_light(const Camera& cam, const Projection& p, float upp,
                         const core::Vec3f& light) {
  // 0x648a20: v = S·(C·L) with S = diag(s·upp, s·upp, 0.5·upp), then P⁻¹·v.
  float CL[3];
  mul3v(cam.C, light.data(), CL);
  const float su = f32(double(cam.s) * upp), zu = f32(0.5 * upp);
  const float v[3] = {f32(double(su) * CL[0]), f32(double(su) * CL[1]), f32(double(zu) * CL[2])};
  const float* m = p.P;
  const double c00 = double(m[4]) * m[8] - double(m[5]) * m[7];
  const double c01 = double(m[5]) * m[6] - double(m[3]) * m[8];
  const double c02 = double(m[3]) * m[7] - double(m[4]) * m[6];
  const double det = double(m[0]) * c00 + double(m[1]) * c01 + double(m[2]) * c02;
  if (det == 0 || !std::isfinite(det)) return quantise_light(0, 0, 1);
  float inv[9];
  inv[0] = f32(c00 / det);
  inv[1] = f32((double(m[2]) * m[7] - double(m[1]) * m[8]) / det);
  inv[2] = f32((double(m[1]) * m[5] - double(m[2]) * m[4]) / det);
  inv[3] = f32(c01 / det);
  inv[4] = f32((double(m[0]) * m[8] - double(m[2]) * m[6]) / det);
  inv[5] = f32((double(m[2]) * m[3] - double(m[0]) * m[5]) / det);
  inv[6] = f32(c02 / det);
  inv[7] = f32((double(m[1]) * m[6] - double(m[0]) * m[7]) / det);
  inv[8] = f32((double(m[0]) * m[4] - double(m[1]) * m[3]) / det);
  float lo[3];
  mul3v(inv, v, lo);
  return quantise_light(lo[0], lo[1], lo[2]);
}

}  // namespace cvrsplat::render
