// One bounds-checked byte codec for granshear's binary formats, the stream's records and the
// checkpoint: host values (little-endian, as stream.cpp asserts), arrays of them, and vectors
// and strings prefixed by their length. A reader never reads past its bytes nor allocates more
// than they could hold: a damaged length is an InputError, never a crash or a huge allocation.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "error.hpp"

namespace gs {

/// Appends to a byte buffer.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<unsigned char>& buffer) : m_buffer(buffer) {}
  template <class T>
  void put(const T& value) {
    put_array(&value, 1);
  }
  template <class T>
  void put_array(const T* data, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    m_buffer.insert(m_buffer.end(), bytes, bytes + n * sizeof(T));
  }
  /// The length as a Size, then the elements.
  template <class Size, class T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<Size>(v.size()));
    put_array(v.data(), v.size());
  }
  template <class Size>
  void put_string(const std::string& s) {
    put(static_cast<Size>(s.size()));
    put_array(s.data(), s.size());
  }

 private:
  std::vector<unsigned char>& m_buffer;
};

/// Reads from bytes it does not own; `what` names them in errors ("frame record",
/// "run.h5.checkpoint: the checkpoint").
class ByteReader {
 public:
  ByteReader(std::span<const unsigned char> bytes, std::string what) : m_bytes(bytes), m_what(std::move(what)) {}
  template <class T>
  T get() {
    T value;
    get_array(&value, 1);
    return value;
  }
  template <class T>
  void get_array(T* data, std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n > remaining() / sizeof(T)) throw InputError(m_what + " is shorter than its fields");
    if (n == 0) return;  // an empty array may have no storage: memcpy needs valid pointers
    std::memcpy(data, m_bytes.data() + m_pos, n * sizeof(T));
    m_pos += n * sizeof(T);
  }
  /// n elements, n given (a count read before); refused when the bytes left cannot hold them.
  template <class T>
  void get_vector(std::vector<T>& v, std::uint64_t n) {
    if (n > remaining() / sizeof(T)) throw InputError(m_what + " claims an array longer than itself");
    v.resize(n);
    get_array(v.data(), n);
  }
  /// A length as a Size, then that many elements.
  template <class Size, class T>
  void get_vector(std::vector<T>& v) {
    get_vector(v, get<Size>());
  }
  /// A length as a Size, then the text; at most `longest` characters.
  template <class Size>
  std::string get_string(std::uint64_t longest = UINT64_MAX) {
    const auto n = static_cast<std::uint64_t>(get<Size>());
    if (n > remaining() || n > longest) throw InputError(m_what + " claims a text longer than itself");
    std::string s(n, '\0');
    get_array(s.data(), n);
    return s;
  }
  std::size_t remaining() const { return m_bytes.size() - m_pos; }
  bool finished() const { return m_pos == m_bytes.size(); }

 private:
  std::span<const unsigned char> m_bytes;
  std::string m_what;
  std::size_t m_pos = 0;
};

}  // namespace gs
