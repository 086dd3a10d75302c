// Library errors are values with a message; only main() chooses the exit code (docs/architecture.md, "Exit codes").
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace ffc {

// A user-facing error. `message` is complete and one line, in the house form
// "file:line:col: error: what was wrong, the bad value quoted, and what would be right"
// (without the leading "ffconform: ", which the CLI adds).
struct Error {
    std::string message;
};

// Either a value or an Error.
template <class T> class Result {
  public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}
    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }
    T& value() { return std::get<0>(state_); }
    const T& value() const { return std::get<0>(state_); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() { return value(); }
    const Error& error() const { return std::get<1>(state_); }

  private:
    std::variant<T, Error> state_;
};

struct Ok {};
using Status = Result<Ok>;

} // namespace ffc
