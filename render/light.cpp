// Compiled with -ffp-contract=off (render/CMakeLists.txt): the normalisation
// must round as the game's x87 double sqrt and divide do.
#include "render/light.h"

#include <cmath>

namespace cvrsplat::render {

std::optional<core::Vec3f> light_vector(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  if (!(n > 0) || !std::isfinite(n)) return std::nullopt;
  return core::Vec3f{float(x / n), float(y / n), float(z / n)};
}

}  // namespace cvrsplat::render
