// The framing of the project's binary files (the learner's, the agent's and the replay's
// checkpoints): plain values and length-prefixed strings appended to a byte string in the
// machine's byte order (each file carries a byte-order mark), and read back with every read
// bounds-checked. One codec, so the three formats differ only in what they hold.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace quadruped_common {

class ByteWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "plain values only");
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void putBytes(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  // A u64 length, then the bytes.
  void putString(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  // Called with the name of what was being read when the bytes end before it; must throw (the
  // format's own error, naming its file).
  using OnShortRead = std::function<void(const std::string& what)>;

  // Reads bytes[begin, end) (bytes must outlive the reader).
  ByteReader(const std::string& bytes, std::size_t begin, std::size_t end, OnShortRead on_short_read)
      : bytes_(bytes), at_(begin), end_(end), on_short_read_(std::move(on_short_read)) {}

  template <typename T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>, "plain values only");
    T value;
    getBytes(&value, sizeof(T), what);
    return value;
  }
  void getBytes(void* out, std::size_t size, const char* what) {
    need(size, what);
    std::memcpy(out, bytes_.data() + at_, size);
    at_ += size;
  }
  std::string getString(const char* what) {
    const auto size = get<std::uint64_t>(what);
    need(size, what);
    std::string s = bytes_.substr(at_, size);
    at_ += size;
    return s;
  }
  std::size_t offset() const { return at_; }
  bool atEnd() const { return at_ == end_; }

 private:
  void need(std::uint64_t size, const char* what) const {
    if (size > end_ - at_) {
      on_short_read_(what);
      throw std::logic_error("ByteReader: the short-read handler returned");  // it must throw
    }
  }
  const std::string& bytes_;
  std::size_t at_, end_;
  OnShortRead on_short_read_;
};

}  // namespace quadruped_common
