#pragma once
// Decoded<T>: the outcome of checking and converting one received wire sample into a solver type:
// the value, or the reason it was rejected with a DIAGNOSTIC_* code. The sample's vehicle id,
// time and seq are kept either way, so a rejection can be published as a Diagnostic
// (idl/conversions/diagnostic.h) and counted per vehicle.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "solver/time.h"

namespace canyon {

// Identity of a wire sample: who sent it, for when, which one.
struct WireHeader {
  std::string vehicle_id;
  GpsNanos time = 0;
  std::uint64_t seq = 0;
};

template <class T>
class Decoded {
 public:
  static Decoded accept(T value, WireHeader header) {
    Decoded d(std::move(header));
    d.value_.emplace(std::move(value));
    return d;
  }
  static Decoded reject(std::string reason, std::int32_t code, WireHeader header) {
    Decoded d(std::move(header));
    d.reason_ = std::move(reason);
    d.code_ = code;
    return d;
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  // Throws std::logic_error carrying the rejection reason when !ok().
  const T& value() const& { return require(); }
  T&& value() && { return std::move(const_cast<T&>(require())); }

  const std::string& reason() const { return reason_; }  // empty when ok
  std::int32_t code() const { return code_; }            // DIAGNOSTIC_*; 0 when ok
  const WireHeader& header() const { return header_; }

 private:
  explicit Decoded(WireHeader header) : header_(std::move(header)) {}
  const T& require() const {
    if (!value_) throw std::logic_error("Decoded::value() of a rejected sample: " + reason_);
    return *value_;
  }

  WireHeader header_;
  std::optional<T> value_;
  std::string reason_;
  std::int32_t code_ = 0;
};

}  // namespace canyon
