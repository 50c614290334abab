#include "units/components.h"

#include <cctype>

namespace cvrsplat::units {
namespace {

std::string display(const std::string& s) { return !s.empty() && s[0] == '\'' ? s.substr(1) : s; }

// Names a row answers to: its full name and, when the list has one, its short name.
template <class Row>
std::vector<std::string> row_names(const Row& r) {
  std::vector<std::string> n{r.name};
  if constexpr (requires { r.short_name; }) n.push_back(r.short_name);
  return n;
}

// Whether WORDS occurs in NAME starting and ending at word boundaries.
bool has_words(const std::string& name, const std::string& words) {
  if (words.empty()) return false;
  for (size_t at = name.find(words); at != std::string::npos; at = name.find(words, at + 1)) {
    const size_t end = at + words.size();
    if ((at == 0 || name[at - 1] == ' ') && (end == name.size() || name[end] == ' ')) return true;
  }
  return false;
}

template <class Row>
core::Result<int> find_in(const std::vector<Row>& rows, std::string_view what, std::string_view name) {
  const std::string want = normalise_name(name);
  int found = -1;
  for (size_t i = 0; i < rows.size(); ++i) {
    for (const auto& n : row_names(rows[i])) {
      if (normalise_name(n) != want) continue;
      if (found >= 0 && found != static_cast<int>(i))
        return core::make_error(core::ErrorKind::usage, std::string(what) + " \"" + std::string(name) +
                                                            "\" is ambiguous: " + rows[found].name + " or " +
                                                            rows[i].name);
      found = static_cast<int>(i);
    }
  }
  if (found >= 0) return found;
  // Else the one row with the input as whole words of a name ("sheath", "steel").
  std::vector<int> partial;
  for (size_t i = 0; i < rows.size(); ++i)
    for (const auto& n : row_names(rows[i]))
      if (has_words(normalise_name(n), want)) {
        partial.push_back(static_cast<int>(i));
        break;
      }
  if (partial.size() == 1) return partial[0];
  std::string valid;
  for (const auto& r : rows) valid += (valid.empty() ? "" : ", ") + display(r.name);
  return core::make_error(core::ErrorKind::not_found, "unknown " + std::string(what) + " \"" +
                                                          std::string(name) + "\"; one of: " + valid);
}

template <class Row>
std::vector<std::string> names_of(const std::vector<Row>& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(display(r.name));
  return out;
}

template <class Row>
std::string name_at(const std::vector<Row>& rows, int id) {
  if (id >= 0 && static_cast<size_t>(id) < rows.size()) return display(rows[static_cast<size_t>(id)].name);
  std::string n(1, '#');  // (appended: GCC 12 warns falsely on "#" + string)
  return n.append(std::to_string(id));
}

}  // namespace

std::string normalise_name(std::string_view s) {
  std::string out;
  for (char ch : s) {
    char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (c == '_' || c == '-' || std::isspace(static_cast<unsigned char>(c))) c = ' ';
    if (c == '\'' && out.empty()) continue;
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

core::Result<int> Components::find_chassis(std::string_view n) const { return find_in(alpha.chassis, "chassis", n); }
core::Result<int> Components::find_weapon(std::string_view n) const { return find_in(alpha.weapons, "weapon", n); }
core::Result<int> Components::find_armour(std::string_view n) const { return find_in(alpha.defenses, "armour", n); }
core::Result<int> Components::find_ability(std::string_view n) const {
  return find_in(alpha.abilities, "ability", n);
}
core::Result<int> Components::find_reactor(std::string_view n) const {
  auto r = find_in(alpha.reactors, "reactor", n);
  if (!r) return r;
  return r.value() + 1;  // engine-units §1: prototype byte = row + 1
}

std::string Components::chassis_name(int id) const { return name_at(alpha.chassis, id); }
std::string Components::weapon_name(int id) const { return name_at(alpha.weapons, id); }
std::string Components::armour_name(int id) const { return name_at(alpha.defenses, id); }
std::string Components::reactor_name(int r) const { return r == 0 ? std::string{} : name_at(alpha.reactors, r - 1); }
std::string Components::ability_name(int row) const { return name_at(alpha.abilities, row); }

std::vector<std::string> Components::chassis_names() const { return names_of(alpha.chassis); }
std::vector<std::string> Components::weapon_names() const { return names_of(alpha.weapons); }
std::vector<std::string> Components::armour_names() const { return names_of(alpha.defenses); }
std::vector<std::string> Components::reactor_names() const { return names_of(alpha.reactors); }
std::vector<std::string> Components::ability_names() const { return names_of(alpha.abilities); }

}  // namespace cvrsplat::units
