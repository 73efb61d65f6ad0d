#pragma once
// Misuse and I/O failures are exceptions (torrt::Error and subclasses); expected outcomes such as
// "no path within the budget" are status enums in result structs. Every message names the file,
// field and value involved, on one line.
#include <stdexcept>
#include <string>

namespace torrt {

/// Base of every exception torrt throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter or option is out of its domain (negative step size, p_g outside [0, 1], ...).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A file could not be read or written, or its content is malformed.
class IoError : public Error {
 public:
  using Error::Error;
};

/// The map is unusable for planning (no usable points, too sparse, ...).
class MapError : public Error {
 public:
  using Error::Error;
};

}  // namespace torrt
