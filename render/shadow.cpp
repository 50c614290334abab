// Compiled with -ffp-contract=off (render/CMakeLists.txt): the shadow matrix
// is float32 setup like the object pass (engine-details §7).
#include "render/shadow.h"

#include <array>
#include <cmath>

#include "render/camera.h"
#include "render/detail/fixed_steps.h"

namespace cvrsplat::render {
namespace {

inline float f32(double v) { return float(v); }

// Levels and colours of a shadow are never looked at; the walk still reads
// them, so every object points at this zero table (2048 normals + gather pad).
const uint8_t* zero_levels() {
  static const std::array<uint8_t, 2048 + 4> zeros{};
  return zeros.data();
}

// engine-details §4: Sh = [[1,0,a],[0,1,b],[0,0,0]] with a = −Lx/Lz,
// b = −Ly/Lz; the x/y matrix is C·Sh·R scaled by s; the offsets are the
// object pass's (scene position and plane height h are 0); no depth row.
Camera shadow_camera(const Camera& cam, const core::Vec3f& L) {
  float lz = L[2];
  if (std::fabs(lz) < 1e-6f) lz = lz < 0 ? -1e-6f : 1e-6f;
  const float a = f32(-double(L[0]) / lz), b = f32(-double(L[1]) / lz);
  const float sh[9] = {1, 0, a, 0, 1, b, 0, 0, 0};
  float csh[9], q[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      csh[3 * i + j] = f32(double(cam.C[3 * i]) * sh[j] + double(cam.C[3 * i + 1]) * sh[3 + j] +
                           double(cam.C[3 * i + 2]) * sh[6 + j]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      q[3 * i + j] = f32(double(csh[3 * i]) * cam.R[j] + double(csh[3 * i + 1]) * cam.R[3 + j] +
                         double(csh[3 * i + 2]) * cam.R[6 + j]);
  Camera out = cam;
  for (int j = 0; j < 3; ++j) {
    out.Q[j] = f32(double(q[j]) * cam.s);
    out.Q[3 + j] = f32(double(q[3 + j]) * cam.s);
    out.Q[6 + j] = 0;
  }
  out.tv[2] = 0;
  return out;
}

}  // namespace

core::Vec3f shadow_vector(const ViewSpec& spec) {
  // engine-details §7: the game's shadow vector comes from hard-coded
  // constants (0x4c920c), never from VEH_LIGHT_DIR_MAP.
  const core::Vec3f light = spec.shadow_light.value_or(kBuiltinLight);
  const Camera cam = make_camera(0, 1.f);
  // C is a rotation, so C⁻¹ = Cᵀ.
  core::Vec3f v;
  for (int j = 0; j < 3; ++j)
    v[j] = f32(double(cam.C[j]) * light[0] + double(cam.C[3 + j]) * light[1] +
               double(cam.C[6 + j]) * light[2]);
  return v;
}

void prepare_shadow(const Scene& scene, const ViewSpec& spec, const Canvas& canvas,
                    PreparedView& out) {
  // The object pass chooses what is drawn (LOD, frame, hidden objects, the
  // chains the engine draws); the shadow pass replaces only the projection.
  prepare_view(scene, spec, canvas, out);
  out.want_rgb555 = false;
  const Camera sh = shadow_camera(make_camera(spec.facing, out.scale), shadow_vector(spec));
  for (PreparedObject& o : out.objects) {
    const Projection pr = project_object(sh, o.matrix, o.location, o.lod->units_per_voxel);
    std::copy(pr.P, pr.P + 9, o.P);
    std::copy(pr.t, pr.t + 3, o.t);
    detail::fixed_matrix(pr.P, o.mr);
    o.cover_half_x = 0.5f * (std::fabs(pr.P[0]) + std::fabs(pr.P[1]) + std::fabs(pr.P[2]));
    o.cover_half_y = 0.5f * (std::fabs(pr.P[3]) + std::fabs(pr.P[4]) + std::fabs(pr.P[5]));
    o.level_of_normal = zero_levels();
    o.rgb555_table = nullptr;
    for (uint32_t c = 0; c < o.chain_count; ++c) {
      ChainStart& cs = out.chains[o.first_chain + c];
      const FixedStart fs = chain_start(pr, cs.pos);
      cs.x = fs.x;
      cs.y = fs.y;
      cs.z = fs.z;  // 0: the depth row is 0
    }
  }
}

void draw_shadow(const PreparedView& shadow, Frame& scratch) {
  static const PaletteRgb black{};
  draw_prepared(shadow, black, scratch, kOutIndex);
}

}  // namespace cvrsplat::render
