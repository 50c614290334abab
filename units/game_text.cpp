#include "units/game_text.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdint>

namespace cvrsplat::units {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool iequal(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    out.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  // A trailing comma ("..., None,") leaves one empty field that is not data.
  if (out.size() > 1 && out.back().empty()) out.pop_back();
  return out;
}

// Text before a ';' comment (system.txt labels: "LABYRINTH BLUE  ;This was 208").
std::string before_comment(const std::string& s) {
  return std::string(trim(std::string_view(s).substr(0, s.find(';'))));
}

struct Reader {
  const GameText& text;

  // make_error with the section and line as the chunk path and the row's
  // offset (the context these thin wrappers add); bad text unless KIND says.
  core::Error error(const TextSection& s, int line, uint64_t offset, std::string msg,
                    core::ErrorKind kind = core::ErrorKind::format) const {
    return core::make_error(kind, text.label, "#" + s.name + " line " + std::to_string(line), offset,
                            std::move(msg));
  }
  core::Error error(const TextSection& s, const TextRow& r, std::string msg,
                    core::ErrorKind kind = core::ErrorKind::format) const {
    return error(s, r.line, r.offset, std::move(msg), kind);
  }

  core::Result<const TextSection*> section(std::string_view name, size_t min_rows) const {
    const TextSection* s = text.find(name);
    if (!s) {
      std::string path(1, '#');
      path.append(name);  // (built by append: GCC 12 warns falsely on "#" + string)
      return core::make_error(core::ErrorKind::not_found, text.label, path, 0,
                              "section " + path + " not found");
    }
    if (s->rows.size() < min_rows)
      return error(*s, s->line, s->offset,
                   "expected at least " + std::to_string(min_rows) + " rows, found " + std::to_string(s->rows.size()));
    return s;
  }

  core::Result<std::string> field(const TextSection& s, const TextRow& r, size_t i) const {
    if (i >= r.fields.size())
      return error(s, r, "expected at least " + std::to_string(i + 1) + " comma-separated fields, found " +
                             std::to_string(r.fields.size()));
    return r.fields[i];
  }

  core::Result<int> number(const TextSection& s, const TextRow& r, size_t i) const {
    // Not CVRSPLAT_TRY: GCC 12 warns falsely (maybe-uninitialized) on a view
    // of the moved-out string; the view of the Result's own value is clean.
    auto f = field(s, r, i);
    if (!f) return f.error();
    std::string_view v = f.value();
    if (!v.empty() && v.front() == '+') v.remove_prefix(1);
    int out = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (v.empty() || ec != std::errc{} || end != v.data() + v.size())
      return error(s, r, "field " + std::to_string(i + 1) + ": expected an integer, found \"" + f.value() + "\"");
    return out;
  }

  // "Name, Name2, n, n, n, ..., Preq" (#WEAPONS, #DEFENSES).
  struct Named3 {
    std::string name, name2;
    std::array<int, 3> n;
    std::string preq;
    int line;
  };
  core::Result<Named3> named3(const TextSection& s, const TextRow& r, size_t preq_field) const {
    Named3 v{};
    v.line = r.line;
    for (size_t i = 0; i < 3; ++i) {
      CVRSPLAT_TRY(n, number(s, r, 2 + i));
      v.n[i] = n;
    }
    auto name = field(s, r, 0), name2 = field(s, r, 1), preq = field(s, r, preq_field);
    if (!preq) return preq.error();
    v.name = name.value(), v.name2 = name2.value(), v.preq = preq.value();
    return v;
  }

  core::Result<uint32_t> bits(const TextSection& s, const TextRow& r, size_t i) const {
    CVRSPLAT_TRY(v, field(s, r, i));
    if (v.empty() || v.size() > 32 || v.find_first_not_of("01") != std::string::npos)
      return error(s, r, "field " + std::to_string(i + 1) + ": expected up to 32 binary digits, found \"" + v + "\"");
    uint32_t out = 0;
    for (char c : v) out = (out << 1) | static_cast<uint32_t>(c - '0');
    return out;
  }
};

template <class Row>
int find_row(const std::vector<Row>& rows, std::string_view name, bool short_name) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if constexpr (requires { rows[i].short_name; })
      if (short_name && iequal(rows[i].short_name, name)) return static_cast<int>(i);
    if (iequal(rows[i].name, name)) return static_cast<int>(i);
  }
  return -1;
}

// The game's number reader on one field (parse_light_dir's contract).
int game_number(std::string_view f) {
  size_t i = 0;
  while (i < f.size() && (f[i] == ' ' || f[i] == '\t')) ++i;
  bool negative = false;
  if (i < f.size() && (f[i] == '-' || f[i] == '+')) negative = f[i++] == '-';
  int base = 10;
  if (i + 1 < f.size() && f[i] == '0') {
    const char p = static_cast<char>(std::tolower(static_cast<unsigned char>(f[i + 1])));
    base = p == 'x' ? 16 : p == 'b' ? 2 : 10;
    if (p == 'x' || p == 'b' || p == 'd') i += 2;
  }
  int64_t v = 0;
  for (; i < f.size(); ++i) {
    const int c = std::tolower(static_cast<unsigned char>(f[i]));
    const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : 99;
    if (d >= base) break;
    v = std::min<int64_t>(v * base + d, int64_t{1} << 32);  // saturates below
  }
  if (negative) v = -v;
  return static_cast<int>(std::clamp<int64_t>(v, INT32_MIN, INT32_MAX));
}

std::optional<LightDir> read_light_dir(const GameText& gt, std::string_view text) {
  const TextSection* s = gt.find("VEH_LIGHT_DIR_MAP");
  if (!s) return std::nullopt;
  LightDir out;
  out.line = s->line + 1;
  // The line right after the key, whatever it holds (the game reads it as is).
  const size_t eol = text.find('\n', s->offset);
  out.offset = eol == std::string_view::npos ? text.size() : eol + 1;
  std::string_view line = text.substr(out.offset);
  line = line.substr(0, line.find('\n'));
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  for (size_t i = 0, start = 0; i < 3 && start <= line.size(); ++i) {
    const size_t comma = line.find(',', start);
    out.xyz[i] = game_number(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::optional<LightDir> parse_light_dir(std::string_view text) {
  return read_light_dir(parse_game_text(text), text);
}

const TextSection* GameText::find(std::string_view name) const {
  for (const auto& s : sections)
    if (iequal(s.name, name)) return &s;
  return nullptr;
}

GameText parse_game_text(std::string_view text, const std::string& label) {
  GameText out;
  out.label = label;
  TextSection* open = nullptr;
  int line_no = 0;
  for (size_t pos = 0; pos < text.size();) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const uint64_t offset = pos;
    pos = end + 1;
    ++line_no;
    const std::string_view t = trim(line);
    if (t.size() >= 2 && t[0] == '#' && t[1] != '#') {
      // "#NAME" (a trailing comment or spaces after the name are not part of it).
      const size_t stop = t.find_first_of(" \t;", 1);
      out.sections.push_back(TextSection{std::string(t.substr(1, stop == std::string_view::npos ? stop : stop - 1)),
                                         line_no, offset, {}});
      open = &out.sections.back();
      continue;
    }
    if (t.empty() || t[0] == '#') {
      open = nullptr;  // a blank line (or a "##" note) ends the list
      continue;
    }
    if (!open || t[0] == ';') continue;
    open->rows.push_back(TextRow{line_no, offset, std::string(line), split_fields(line)});
  }
  return out;
}

core::Result<SystemColours> parse_system_txt(std::string_view text, const std::string& label) {
  const GameText gt = parse_game_text(text, label);
  const Reader rd{gt};
  SystemColours out;
  // engine-units §2.1: 8 vehicle colours (0x4247b5), 4 armour colours (0x424801), TRANS (0x42484d).
  CVRSPLAT_TRY(veh, rd.section("VEHICLECOLORING", 8));
  for (size_t i = 0; i < 8; ++i) {
    CVRSPLAT_TRY(v, rd.number(*veh, veh->rows[i], 0));
    out.vehicle[i] = v;
    if (veh->rows[i].fields.size() > 1) out.slot_names[i] = before_comment(veh->rows[i].fields[1]);
  }
  CVRSPLAT_TRY(arm, rd.section("ARMORCOLORING", 4));
  for (size_t i = 0; i < 4; ++i) {
    CVRSPLAT_TRY(v, rd.number(*arm, arm->rows[i], 0));
    out.armour[i] = v;
    if (arm->rows[i].fields.size() > 1) out.armour_names[i] = before_comment(arm->rows[i].fields[1]);
  }
  CVRSPLAT_TRY(tr, rd.section("ARMORCOLORING_TRANS", 1));
  CVRSPLAT_TRY(tc, rd.number(*tr, tr->rows[0], 0));
  CVRSPLAT_TRY(tb, rd.number(*tr, tr->rows[0], 1));
  CVRSPLAT_TRY(te, rd.number(*tr, tr->rows[0], 2));
  out.trans_colour = tc, out.trans_begin = tb, out.trans_end = te;
  out.light_dir = read_light_dir(gt, text);
  return out;
}

core::Result<AlphaLists> parse_alpha_txt(std::string_view text, const std::string& label) {
  const GameText gt = parse_game_text(text, label);
  const Reader rd{gt};
  AlphaLists out;

  // #CHASSIS: Names(4 x name,gender), Speed, Triad, Range, Missile, Cargo, Cost, Preq, ...
  CVRSPLAT_TRY(ch, rd.section("CHASSIS", kChassisRows));
  for (size_t i = 0; i < kChassisRows; ++i) {
    const TextRow& r = ch->rows[i];
    ChassisRow c;
    CVRSPLAT_TRY(name, rd.field(*ch, r, 0));
    CVRSPLAT_TRY(speed, rd.number(*ch, r, 8));
    CVRSPLAT_TRY(triad, rd.number(*ch, r, 9));
    CVRSPLAT_TRY(range, rd.number(*ch, r, 10));
    CVRSPLAT_TRY(missile, rd.number(*ch, r, 11));
    CVRSPLAT_TRY(cargo, rd.number(*ch, r, 12));
    CVRSPLAT_TRY(cost, rd.number(*ch, r, 13));
    CVRSPLAT_TRY(preq, rd.field(*ch, r, 14));
    if (triad < kLand || triad > kAir) return rd.error(*ch, r, "triad must be 0, 1 or 2, found " + std::to_string(triad));
    out.chassis.push_back({name, speed, triad, range, missile, cargo, cost, preq, r.line});
  }
  // #REACTORS: Name, Name2, Power, Preq
  CVRSPLAT_TRY(re, rd.section("REACTORS", kReactorRows));
  for (size_t i = 0; i < kReactorRows; ++i) {
    const TextRow& r = re->rows[i];
    CVRSPLAT_TRY(name, rd.field(*re, r, 0));
    CVRSPLAT_TRY(name2, rd.field(*re, r, 1));
    CVRSPLAT_TRY(power, rd.number(*re, r, 2));
    CVRSPLAT_TRY(preq, rd.field(*re, r, 3));
    out.reactors.push_back({name, name2, power, preq, r.line});
  }
  // #WEAPONS: Name, Name2, Offense, Mode, Cost, Icon, Preq
  CVRSPLAT_TRY(we, rd.section("WEAPONS", kWeaponRows));
  for (size_t i = 0; i < kWeaponRows; ++i) {
    CVRSPLAT_TRY(v, rd.named3(*we, we->rows[i], 6));
    out.weapons.push_back({v.name, v.name2, v.n[0], v.n[1], v.n[2], before_comment(v.preq), v.line});
  }
  // #DEFENSES: Name, Name2, Armor, Mode, Cost, Preq
  CVRSPLAT_TRY(de, rd.section("DEFENSES", kDefenseRows));
  for (size_t i = 0; i < kDefenseRows; ++i) {
    CVRSPLAT_TRY(v, rd.named3(*de, de->rows[i], 5));
    out.defenses.push_back({v.name, v.name2, v.n[0], v.n[1], v.n[2], v.preq, v.line});
  }
  // #ABILITIES: Name, Cost, Preq, Abbrev, Flags, Desc (the description may hold ';' and ',').
  CVRSPLAT_TRY(ab, rd.section("ABILITIES", 1));
  for (size_t i = 0; i < ab->rows.size() && i < 32; ++i) {
    const TextRow& r = ab->rows[i];
    CVRSPLAT_TRY(name, rd.field(*ab, r, 0));
    CVRSPLAT_TRY(cost, rd.number(*ab, r, 1));
    CVRSPLAT_TRY(preq, rd.field(*ab, r, 2));
    CVRSPLAT_TRY(abbrev, rd.field(*ab, r, 3));
    CVRSPLAT_TRY(flags, rd.bits(*ab, r, 4));
    std::string desc;
    for (size_t f = 5; f < r.fields.size(); ++f) desc += (f > 5 ? ", " : "") + r.fields[f];
    out.abilities.push_back({name, cost, preq, abbrev, flags, desc, r.line});
  }
  // #UNITS: a count line, then Name, Chassis, Weapon(Name2), Armor(Name2), Plan, Cost, Carry, Preq, Icon, Abilities.
  CVRSPLAT_TRY(un, rd.section("UNITS", 1));
  CVRSPLAT_TRY(count, rd.number(*un, un->rows[0], 0));
  if (count < 0 || static_cast<size_t>(count) + 1 > un->rows.size())
    return rd.error(*un, un->rows[0], "the count line says " + std::to_string(count) + " units, found " +
                                          std::to_string(un->rows.size() - 1) + " rows");
  for (int i = 1; i <= count; ++i) {
    const TextRow& r = un->rows[static_cast<size_t>(i)];
    CVRSPLAT_TRY(name, rd.field(*un, r, 0));
    CVRSPLAT_TRY(chn, rd.field(*un, r, 1));
    CVRSPLAT_TRY(wpn, rd.field(*un, r, 2));
    CVRSPLAT_TRY(arn, rd.field(*un, r, 3));
    CVRSPLAT_TRY(abil, rd.bits(*un, r, 9));
    const int c = find_row(out.chassis, chn, false), w = find_row(out.weapons, wpn, true),
              a = find_row(out.defenses, arn, true);
    if (c < 0) return rd.error(*un, r, "unknown chassis \"" + chn + "\"", core::ErrorKind::not_found);
    if (w < 0) return rd.error(*un, r, "unknown weapon \"" + wpn + "\"", core::ErrorKind::not_found);
    if (a < 0) return rd.error(*un, r, "unknown armour \"" + arn + "\"", core::ErrorKind::not_found);
    out.units.push_back({name, c, w, a, abil, r.line});
  }
  return out;
}

}  // namespace cvrsplat::units
