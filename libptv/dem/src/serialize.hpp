#pragma once
// Raw binary read/write of PODs and vectors for checkpoints (private).
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "ptv/core/error.hpp"

namespace ptv::dem {

template <class T>
void write_pod(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T read_pod(std::istream& in) {
  T v{};
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) throw InputError("dem checkpoint: truncated file");
  return v;
}
template <class T>
void write_vec(std::ostream& o, const std::vector<T>& v) {
  write_pod(o, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void read_vec(std::istream& in, std::vector<T>& v) {
  const auto n = read_pod<std::uint64_t>(in);
  if (n > (1ull << 34)) throw InputError("dem checkpoint: corrupt vector length");
  v.resize(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw InputError("dem checkpoint: truncated file");
}
inline void write_str(std::ostream& o, const std::string& s) {
  write_pod(o, static_cast<std::uint64_t>(s.size()));
  o.write(s.data(), static_cast<std::streamsize>(s.size()));
}
inline std::string read_str(std::istream& in) {
  const auto n = read_pod<std::uint64_t>(in);
  if (n > (1ull << 30)) throw InputError("dem checkpoint: corrupt string length");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) throw InputError("dem checkpoint: truncated file");
  return s;
}

}  // namespace ptv::dem
