// cvrsplat::render — what one view draws: the scene, the options, the canvas.
//
// A Scene is an ordered list of parts (a single file is a scene of one part).
// Every object of every part is drawn into one shared depth buffer, parts in
// order and each part's objects in file order, which is the game's stream
// order (engine-details §7): ties in depth keep the first voxel drawn.
// ViewSpec holds every option of `cvrsplat render`; its defaults reproduce
// the game's own unit view (docs/render.md lists them).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/model.h"
#include "render/light.h"

namespace cvrsplat::render {

using ColourTable = std::array<uint8_t, core::kLevels * core::kColours>;  // [level][colour]
using PaletteRgb = std::array<std::array<uint8_t, 3>, core::kColours>;

struct ScenePart {
  const core::Model* model = nullptr;  // geometry (and animation unless anim is set)
  const core::Model* anim = nullptr;   // animation taken by object index (`--anim`); nullptr = own
  core::Vec3f offset{};                // scene units, added to every object location
  int frame = -1;                      // -1: the ViewSpec's frame; frames wrap per model
  const ColourTable* colour_table = nullptr;  // replaces the model's shade table (faction/armour)
};

struct Scene {
  std::vector<ScenePart> parts;
  const PaletteRgb* palette = nullptr;  // RGB of the indices; nullptr = first part's palette

  static Scene of(const core::Model& model, const core::Model* anim = nullptr) {
    Scene s;
    s.parts.push_back(ScenePart{&model, anim, {}, -1, nullptr});
    return s;
  }
  const PaletteRgb& rgb() const;
};

enum class LightModel { engine, lambert, flat };
enum class SplatMode { engine, cover };
enum class ColourPath { palette, material };

// The destination: width × height pixels with the scene origin at (ax, ay).
struct Canvas {
  int width = 0, height = 0;
  int ax = 0, ay = 0;
  bool operator==(const Canvas&) const = default;
};

struct ViewSpec {
  int facing = 0;   // k: scene rotation Rz(k·3.1415/4) about c2, taken mod 8
  int frame = 0;    // wraps (frame mod frames)
  int zoom = 0;     // s = 0.07·(zoom+16)/16, cell and anchor scaled by (zoom+16)/16
  std::optional<float> scale;      // px per scene unit, replaces the zoom's scale
  int scale_num = 1, scale_den = 1;  // then multiplied by num/den (unit scale tweaks)
  int lod = -1;                    // -1: the engine's rule; else forced (clamped to the chain)
  core::Vec3f offset{};            // scene units, added to every location of every part
  LightModel light_model = LightModel::engine;
  // The shading light, a float32 unit vector in the world frame after the
  // facing, used as given (light_vector() makes one from any direction).
  core::Vec3f light = kShippedLight;
  // The shadow pass's light, same frame; nullopt = the game's own (−1, 1, 1)/√3,
  // which does not follow `light` (render/light.h).
  std::optional<core::Vec3f> shadow_light;
  bool light_travels = false;      // lambert only: light is the direction light travels (ℓ = −L)
  int level = 23;                  // flat: the level of every voxel (clamped to 0..23)
  SplatMode splat = SplatMode::engine;
  ColourPath colour = ColourPath::palette;
  bool fit = false;                // grow the canvas to the extent over all facings and frames
  std::optional<Canvas> canvas;    // explicit destination; replaces the cell (and fit)
};

// The game's cell for a zoom: 100×75 and anchor (50, 50), scaled by
// (zoom+16)/16 with C integer division (engine-details §1.4).
Canvas game_cell(int zoom);

// Pixels per scene unit for the spec, as the game computes it in float32.
float view_scale(const ViewSpec& spec);

}  // namespace cvrsplat::render
