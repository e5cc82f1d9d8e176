#pragma once
// OrRefusal<T>: what a reader, a check or a solve of data gives back: the value, or the Refusal
// saying why there is none (solver/refusal.h). A step that yields nothing but may refuse returns
// std::optional<Refusal> instead. Reading value() of a refusal is a programming error and throws.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "solver/refusal.h"

namespace canyon {

template <class T>
class OrRefusal {
 public:
  OrRefusal(T value) : content_(std::in_place_index<0>, std::move(value)) {}
  OrRefusal(Refusal refusal) : content_(std::in_place_index<1>, std::move(refusal)) {}

  bool ok() const { return content_.index() == 0; }
  explicit operator bool() const { return ok(); }

  // Throws std::logic_error carrying the refusal's reason when !ok().
  const T& value() const& { return require(); }
  T& value() & { return const_cast<T&>(require()); }
  T&& value() && { return std::move(const_cast<T&>(require())); }
  const T& operator*() const& { return require(); }
  T& operator*() & { return value(); }
  T&& operator*() && { return std::move(value()); }
  const T* operator->() const { return &require(); }
  T* operator->() { return &value(); }

  // Throws std::logic_error when ok().
  const Refusal& refusal() const {
    if (ok()) throw std::logic_error("OrRefusal::refusal() of an accepted value");
    return std::get<1>(content_);
  }
  // The refusal's reason; empty when ok() (for messages).
  std::string reason() const { return ok() ? std::string() : std::get<1>(content_).reason; }
  // The refusal, or nullopt when there is a value.
  std::optional<Refusal> refused() const {
    if (ok()) return std::nullopt;
    return std::get<1>(content_);
  }

 private:
  const T& require() const {
    if (!ok()) throw std::logic_error("OrRefusal::value() of a refusal: " + std::get<1>(content_).reason);
    return std::get<0>(content_);
  }
  std::variant<T, Refusal> content_;
};

}  // namespace canyon
