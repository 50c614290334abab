// cvrsplat::core — a fixed-size table that a decoded Model shares with the
// bytes it was decoded from.
//
// SharedTable<A> (A a std::array of bytes or byte triples) holds a
// shared_ptr to a const A: either a view into bytes someone else owns (the
// file bytes a Model was decoded from, kept alive by the pointer's control
// block) or a table of its own. The decoder makes the palette and shade
// tables views of PALETTE_DATA instead of copying its 6.9 KB (the largest
// fixed cost of a small file's decode); code that builds models writes them
// like the std::array they replace.
//
// Contract:
// - Reading never copies: get(), operator const A&, const operator[], data()
//   and iteration read the shared table.
// - Writing (non-const operator[], data(), begin(), assignment from an A)
//   first gives this table a copy of its own unless it already holds the
//   only reference to one, so the bytes viewed are never written and a copy
//   of a Model never sees the other's writes (copy on write).
// - Copying or moving shares (a reference count, no table copy); the viewed
//   bytes live as long as any table viewing them.
// - A default table is all zero (a null pointer reading one constant: no
//   allocation); a moved-from table is all zero too.
// - Not safe to write from one thread while another copies the same table
//   (as for any non-const access to a std::array).
#pragma once

#include <cstddef>
#include <memory>
#include <utility>

namespace cvrsplat::core {

template <class A>
class SharedTable {
 public:
  using value_type = typename A::value_type;

  SharedTable() = default;
  explicit SharedTable(const A& table) : p_(std::make_shared<A>(table)), own_(true) {}
  // A view of `table`, which lies in memory that `owner` keeps alive and unchanged.
  template <class Owner>
  static SharedTable view(const std::shared_ptr<Owner>& owner, const A* table) {
    SharedTable t;
    t.p_ = std::shared_ptr<const A>(owner, table);
    return t;
  }

  SharedTable(const SharedTable&) = default;
  SharedTable& operator=(const SharedTable&) = default;
  SharedTable(SharedTable&& o) noexcept : p_(std::move(o.p_)), own_(std::exchange(o.own_, false)) {}
  SharedTable& operator=(SharedTable&& o) noexcept {
    p_ = std::move(o.p_);
    own_ = std::exchange(o.own_, false);
    return *this;
  }
  SharedTable& operator=(const A& table) {
    mutable_table() = table;
    return *this;
  }

  const A& get() const { return p_ ? *p_ : zero(); }
  operator const A&() const { return get(); }  // NOLINT(google-explicit-constructor): reads as the A it replaces
  size_t size() const { return get().size(); }
  const value_type& operator[](size_t i) const { return get()[i]; }
  const value_type* data() const { return get().data(); }
  auto begin() const { return get().begin(); }
  auto end() const { return get().end(); }

  value_type& operator[](size_t i) { return mutable_table()[i]; }
  value_type* data() { return mutable_table().data(); }
  auto begin() { return mutable_table().begin(); }
  auto end() { return mutable_table().end(); }
  void fill(const value_type& v) { mutable_table().fill(v); }

  // Whether it views bytes it does not own (a decoded Model's source).
  bool is_view() const { return p_ && !own_; }

  friend bool operator==(const SharedTable& a, const SharedTable& b) {
    return a.p_ == b.p_ || a.get() == b.get();
  }

 private:
  // The table to write: this table's own, copied first when it is shared or a view.
  A& mutable_table() {
    if (!own_ || p_.use_count() != 1) {
      p_ = std::make_shared<A>(get());
      own_ = true;
    }
    return const_cast<A&>(*p_);  // made by make_shared<A> above or in the constructor: not const
  }
  static const A& zero() {
    static const A z{};
    return z;
  }

  std::shared_ptr<const A> p_;  // null: all zero
  bool own_ = false;  // p_ was made by this table (or a copy of it), so it may be written when unshared
};

}  // namespace cvrsplat::core
