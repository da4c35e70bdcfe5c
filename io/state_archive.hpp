#pragma once
// The interface through which solvers save and restore their state (checkpoints, issue 9): named
// typed 1-D arrays and texts. Header only and free of HDF5, so lbm/, dem/ and coupling/ can write
// their state without linking io/ (they take any archive with these members; io/checkpoint.hpp
// implements it on an HDF5 file). Names may contain '/' (groups: "dem/particles/x").
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace io {

enum class ElementType : std::uint8_t { f32, f64, i8, u8, i16, u16, i32, u32, i64, u64 };

template <class T>
constexpr ElementType element_type_of() {
  static_assert(std::is_arithmetic_v<T>, "state arrays hold numbers");
  if constexpr (std::is_floating_point_v<T>) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    return sizeof(T) == 4 ? ElementType::f32 : ElementType::f64;
  } else {
    constexpr bool s = std::is_signed_v<T>;
    if constexpr (sizeof(T) == 1) return s ? ElementType::i8 : ElementType::u8;
    else if constexpr (sizeof(T) == 2) return s ? ElementType::i16 : ElementType::u16;
    else if constexpr (sizeof(T) == 4) return s ? ElementType::i32 : ElementType::u32;
    else return s ? ElementType::i64 : ElementType::u64;
  }
}

// A state array that is missing, of another type or of another size than the restoring object
// expects (a checkpoint of another scene or version).
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  virtual ~StateWriter() = default;
  virtual void write_raw(const std::string& name, ElementType type, const void* data, std::size_t n) = 0;
  virtual void write_text(const std::string& name, const std::string& text) = 0;

  template <class T>
  void put(const std::string& name, const T* data, std::size_t n) { write_raw(name, element_type_of<T>(), data, n); }
  template <class T>
  void put(const std::string& name, const std::vector<T>& v) { put(name, v.data(), v.size()); }
  template <class T>
  void put_value(const std::string& name, T x) { put(name, &x, 1); }
};

class StateReader {
 public:
  virtual ~StateReader() = default;
  virtual bool has(const std::string& name) const = 0;
  virtual std::size_t size(const std::string& name) const = 0;  // StateError if missing
  // Reads exactly n elements of `type`; StateError if missing, of another type or size.
  virtual void read_raw(const std::string& name, ElementType type, void* data, std::size_t n) const = 0;
  virtual std::string read_text(const std::string& name) const = 0;

  template <class T>  // into existing storage of exactly n elements (pointers held elsewhere stay valid)
  void get(const std::string& name, T* data, std::size_t n) const { read_raw(name, element_type_of<T>(), data, n); }
  template <class T>  // resized to the stored size
  void get(const std::string& name, std::vector<T>& v) const {
    v.resize(size(name));
    get(name, v.data(), v.size());
  }
  template <class T>
  T value(const std::string& name) const {
    T x{};
    get(name, &x, 1);
    return x;
  }
};

}  // namespace io
