// The one exception family harmex throws at its library boundary. The CLI turns any of
// these into a one-line message and exit code 2. Not converging, or finding no frontier,
// is a status in a result struct, never an exception.
#pragma once

#include <stdexcept>
#include <string>

namespace harmex {

/// Base of every error harmex throws; what() is a message a user can act on.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter or argument outside its valid range (a NaN pose, a zero resolution).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A file that cannot be opened, read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A file that opened but whose content is malformed (file, field, what was expected).
class ParseError : public Error {
 public:
  using Error::Error;
};

}  // namespace harmex
