// cvrsplat::core — error values for untrusted input.
//
// Every function that reads bytes from outside returns Result<T>: either the
// value or an Error naming the file, the chunk path (e.g.
// "FILE/SCENE_CONTAINER/OBJECT_CONTAINER[3]/GEOMETRY_CONTAINER/VOXEL_OBJECT"),
// the absolute byte offset and what was expected, and a kind that callers
// (and tests) branch on instead of the message text. Nothing here throws or
// asserts on bad input; Result is a small std::expected stand-in because
// Debian 12's GCC 12 ships <expected> only for C++23. make_error builds an
// Error; CVRSPLAT_TRY and CVRSPLAT_RETURN_IF_ERROR pass a failed Result's
// error on to the caller.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace cvrsplat::core {

enum class ErrorKind : uint8_t {
  format,    // the bytes are not what the format allows (the default)
  io,        // the system refused: open, read, write, rename (the message holds errno's text)
  limit,     // the input is well-formed but over a stated cap (depth, size, count)
  not_found, // a named file, section, part or component does not exist
  usage,     // the caller's arguments contradict each other or the input
};

// "format", "io", "limit", "not_found", "usage".
const char* kind_name(ErrorKind kind);

// The kind of a failed system call's errno: not_found when the path (or a
// folder on it) does not exist (ENOENT, ENOTDIR), else io.
ErrorKind errno_kind(int err);

struct Error {
  std::string file;        // path or label of the input; may be empty
  std::string chunk_path;  // slash-separated chunk names; may be empty
  uint64_t offset = 0;     // absolute byte offset in the input
  std::string message;     // what was expected and what was found
  ErrorKind kind = ErrorKind::format;

  // "file: chunk/path @0x1a2b: message". The file is left out when empty;
  // the offset is shown with a chunk path or when it is not 0.
  std::string to_string() const;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T&& value) : v_(std::move(value)) {}          // NOLINT: implicit by design
  Result(const T& value) : v_(value) {}                // NOLINT: implicit by design
  // Constructs the value in place (a large T is then never moved).
  template <class... Args>
  explicit Result(std::in_place_t, Args&&... args) : v_(std::in_place_index<0>, std::forward<Args>(args)...) {}
  Result(Error error) : v_(std::move(error)) {}        // NOLINT: implicit by design

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(v_); }
  Error& error() { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Result<void> equivalent.
struct Ok {};
using Status = Result<Ok>;

inline Error make_error(ErrorKind kind, std::string file, std::string chunk_path, uint64_t offset,
                        std::string message) {
  return Error{std::move(file), std::move(chunk_path), offset, std::move(message), kind};
}
inline Error make_error(ErrorKind kind, std::string file, std::string message) {
  return make_error(kind, std::move(file), {}, 0, std::move(message));
}
// No file: the input has no name here (bytes in memory, arguments); a caller
// that knows the file sets Error::file on the way up.
inline Error make_error(ErrorKind kind, std::string message) {
  return make_error(kind, {}, {}, 0, std::move(message));
}

// CVRSPLAT_TRY(var, expr): evaluates EXPR (a Result<T>); when it failed,
// returns its Error from the enclosing function (which returns any Result),
// else declares VAR holding the value. CVRSPLAT_RETURN_IF_ERROR(expr) is the
// same for a Status, or for a Result whose value is not needed.
#define CVRSPLAT_TRY(var, expr) \
  auto var##_r = (expr);        \
  if (!var##_r) return var##_r.error(); \
  auto var = std::move(var##_r.value())

#define CVRSPLAT_RETURN_IF_ERROR(expr)                                 \
  do {                                                                 \
    if (auto cvrsplat_status_ = (expr); !cvrsplat_status_)             \
      return std::move(cvrsplat_status_.error());                      \
  } while (0)

}  // namespace cvrsplat::core
