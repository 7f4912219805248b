#pragma once
/// \file archive.h
/// Flat byte archives of plain values, to send results between the processes of one job
/// (the same binary on every rank: no versioning, native byte order).
///
/// One function lists a type's fields for both directions:
///
///   template <class A> void fields(A& a, Record& r) { a(r.id, r.name, r.pose.R, r.pose.t); }
///   ByteWriter w;  fields(w, record);             // w.bytes() -> gather
///   ByteReader r(bytes, "records");  fields(r, copy);
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pcl_gaml::parallel {

namespace detail {
/// Fixed-size Eigen matrices and the like: contiguous data() of SizeAtCompileTime scalars.
template <class T, class = void>
struct IsFixedMatrix : std::false_type {};
template <class T>
struct IsFixedMatrix<T, std::void_t<decltype(T::SizeAtCompileTime), decltype(std::declval<T&>().data())>>
    : std::bool_constant<(T::SizeAtCompileTime > 0)> {};
}  // namespace detail

class ByteWriter {
 public:
  template <class... T>
  void operator()(const T&... values) {
    (put(values), ...);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<std::uint64_t>(v.size()));
      bytes_.append(v);
    } else if constexpr (detail::IsFixedMatrix<T>::value) {
      raw(v.data(), sizeof(*v.data()) * T::SizeAtCompileTime);
    } else {
      put(static_cast<std::uint64_t>(v.size()));  // a std::vector of any of these
      for (const auto& x : v) put(x);
    }
  }
  void raw(const void* p, size_t n) { bytes_.append(static_cast<const char*>(p), n); }
  std::string bytes_;
};

class ByteReader {
 public:
  /// `what` names the archive in the error a short or corrupt one raises.
  ByteReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <class... T>
  void operator()(T&... values) {
    (get(values), ...);
  }
  bool atEnd() const { return pos_ == bytes_.size(); }

 private:
  template <class T>
  void get(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      v.assign(take(count()), 0);
      if (!v.empty()) std::memcpy(&v[0], bytes_.data() + pos_ - v.size(), v.size());
    } else if constexpr (detail::IsFixedMatrix<T>::value) {
      raw(v.data(), sizeof(*v.data()) * T::SizeAtCompileTime);
    } else {
      v.resize(count());
      for (auto& x : v) get(x);
    }
  }
  std::uint64_t count() {
    std::uint64_t n = 0;
    raw(&n, sizeof(n));
    if (n > bytes_.size() - pos_) fail();  // every element takes at least one byte
    return n;
  }
  size_t take(std::uint64_t n) {
    if (n > bytes_.size() - pos_) fail();
    pos_ += n;
    return static_cast<size_t>(n);
  }
  void raw(void* p, size_t n) {
    take(n);
    std::memcpy(p, bytes_.data() + pos_ - n, n);
  }
  [[noreturn]] void fail() const {
    throw std::runtime_error(what_ + ": archive ends early (" + std::to_string(bytes_.size()) + " bytes)");
  }
  const std::string& bytes_;
  std::string what_;
  size_t pos_ = 0;
};

}  // namespace pcl_gaml::parallel
