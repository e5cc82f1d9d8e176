#pragma once
// Bounded IDL strings (string<N>) are generated as char[N + 1] arrays. These copy into and read
// from them without overrunning, and say when a value does not fit.
#include <cstddef>
#include <cstring>
#include <string_view>

namespace canyon {

// Copies `src` into `dst` with its terminating NUL. Returns false, leaving `dst` empty, when src
// is longer than the bound (Capacity - 1) or contains a NUL (which would silently cut it).
template <std::size_t Capacity>
bool copyBounded(char (&dst)[Capacity], std::string_view src) {
  dst[0] = '\0';
  if (src.size() >= Capacity || src.find('\0') != std::string_view::npos) return false;
  std::memcpy(dst, src.data(), src.size());
  dst[src.size()] = '\0';
  return true;
}

// Copies as much of `src` as fits (for human-readable text such as reasons).
template <std::size_t Capacity>
void copyTruncated(char (&dst)[Capacity], std::string_view src) {
  const std::size_t n = src.size() < Capacity ? src.size() : Capacity - 1;
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

// The text up to the first NUL, never reading past the array (a received array always holds one,
// a locally built one might not).
template <std::size_t Capacity>
std::string_view boundedView(const char (&src)[Capacity]) {
  const void* nul = std::memchr(src, '\0', Capacity);
  const std::size_t n = nul ? static_cast<std::size_t>(static_cast<const char*>(nul) - src) : Capacity;
  return std::string_view(src, n);
}

}  // namespace canyon
