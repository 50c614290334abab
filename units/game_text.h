// cvrsplat::units — the game's text files: system.txt colours and alpha.txt lists.
//
// parse_game_text splits a SMAC text file into sections: a line "#NAME" opens
// section NAME (names compare case-insensitively; "##" lines are comments);
// its rows are the following lines up to the first blank line, the next
// header or the end, skipping lines that start with ';'. Each row keeps its
// 1-based line number, byte offset and comma-separated fields, trimmed.
//
// parse_system_txt and parse_alpha_txt read the sections the unit builder
// needs (engine-units §1, §2.1); #VEH_LIGHT_DIR_MAP is optional, as in the
// game (parse_light_dir). Names are kept exactly as the file spells
// them ("'Copter", "Fission Plant"). Every error (missing section, too few
// rows, a field that is not a number, a #UNITS reference to an unknown name)
// is an Error whose file is the label, whose chunk_path is "#SECTION line N"
// and whose offset is the line's byte offset. Nothing throws. Cost: one pass.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"

namespace cvrsplat::units {

struct TextRow {
  int line = 0;          // 1-based
  uint64_t offset = 0;   // byte offset of the line
  std::string text;      // the whole line, CR removed
  std::vector<std::string> fields;  // split at commas, trimmed
};

struct TextSection {
  std::string name;      // without '#', as spelled
  int line = 0;
  uint64_t offset = 0;
  std::vector<TextRow> rows;
};

struct GameText {
  std::string label;
  std::vector<TextSection> sections;
  // First section named NAME (case-insensitive, without '#'), or nullptr.
  const TextSection* find(std::string_view name) const;
};

GameText parse_game_text(std::string_view text, const std::string& label = {});

// ---- system.txt (engine-units §2.1) ----

// `#VEH_LIGHT_DIR_MAP` read as the game reads it (engine-details §7, "The
// shipped light", 0x4564a5): the first line "#VEH_LIGHT_DIR_MAP" in any case,
// then the very next line's comma-separated numbers as x, y, z in that order,
// each parsed by the game's number reader (leading blanks, an optional sign,
// a 0x / 0b / 0d prefix for hex / binary / decimal, else C atoi: digits up
// to the first other character, so "6.5" reads 6); a missing number is 0.
// Values saturate at the int range. No sign change, no axis swap.
struct LightDir {
  std::array<int, 3> xyz{};
  int line = 0;          // 1-based line of the numbers
  uint64_t offset = 0;   // its byte offset
};

// nullopt when the file has no such key.
std::optional<LightDir> parse_light_dir(std::string_view text);

struct SystemColours {
  std::array<int, 8> vehicle{};              // #VEHICLECOLORING values as written, slot order
  std::array<std::string, 8> slot_names;     // the text after each value ("GAIAN GREEN")
  std::array<int, 4> armour{};               // #ARMORCOLORING: Plasma, Silksteel, Neutronium, Antimatter
  std::array<std::string, 4> armour_names;
  int trans_colour = 0, trans_begin = 0, trans_end = 0;  // #ARMORCOLORING_TRANS
  std::optional<LightDir> light_dir;         // #VEH_LIGHT_DIR_MAP; nullopt = no such key

  // The palette index the game uses: value + 10, wrapped to a byte (`add eax,0xa; and eax,0xff`).
  static uint8_t game_index(int value) { return static_cast<uint8_t>((value + 10) & 0xff); }
};

core::Result<SystemColours> parse_system_txt(std::string_view text, const std::string& label = {});

// ---- alpha.txt (engine-units §1) ----

enum Triad : int { kLand = 0, kSea = 1, kAir = 2 };

struct ChassisRow {
  std::string name;           // field 0 ("'Copter" keeps its apostrophe)
  int speed = 0, triad = 0, range = 0, missile = 0, cargo = 0, cost = 0;
  std::string preq;
  int line = 0;
};
struct WeaponRow {
  std::string name, short_name;
  int offence = 0;            // -1 = Psi
  int mode = 0;               // 0..2 combat; 7 transport .. 12 artifact
  int cost = 0;
  std::string preq;
  int line = 0;
};
struct DefenseRow {
  std::string name, short_name;
  int rating = 0;             // -1 = Psi
  int mode = 0, cost = 0;
  std::string preq;
  int line = 0;
};
struct ReactorRow {
  std::string name, short_name;
  int power = 0;
  std::string preq;
  int line = 0;
};
struct AbilityRow {
  std::string name;
  int cost = 0;
  std::string preq, abbrev;
  uint32_t flags = 0;         // the binary flag field, rightmost digit = bit 0
  std::string description;
  int line = 0;
};
struct UnitRow {              // #UNITS, the predefined prototypes
  std::string name;
  int chassis = 0, weapon = 0, armour = 0;  // row ids in the lists above
  uint32_t abilities = 0;     // rightmost digit = ability row 0
  int line = 0;
};

struct AlphaLists {
  std::vector<ChassisRow> chassis;     // #CHASSIS, 9 rows
  std::vector<WeaponRow> weapons;      // #WEAPONS, 21 rows
  std::vector<DefenseRow> defenses;    // #DEFENSES, 10 rows
  std::vector<ReactorRow> reactors;    // #REACTORS, 4 rows
  std::vector<AbilityRow> abilities;   // #ABILITIES, up to 32 rows (one mask bit each)
  std::vector<UnitRow> units;          // #UNITS, the count on its first line
};

// Row counts the base game's builder indexes (engine-units §1); extra rows are ignored.
inline constexpr size_t kChassisRows = 9, kWeaponRows = 21, kDefenseRows = 10, kReactorRows = 4;

core::Result<AlphaLists> parse_alpha_txt(std::string_view text, const std::string& label = {});

}  // namespace cvrsplat::units
