// Checkpoints of running objects: a flat binary buffer that each part of a run writes its
// state into and reads it back from, in the same order. Numbers are stored as their bytes
// (doubles bit for bit), so a restored run continues exactly as the original would have.
// The buffer is for one build on one machine: it is not a file format to exchange.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace curious::common {

// A checkpoint that does not fit what reads it: one line saying what was expected.
class StateError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  template <typename T>
  requires std::is_arithmetic_v<T>
  void put(T value) {
    const auto* bytes = reinterpret_cast<const char*>(&value);
    data_.append(bytes, sizeof(T));
  }
  template <typename T>
  requires std::is_arithmetic_v<T>
  void put(const std::vector<T>& values) {
    put<std::uint64_t>(values.size());
    for (T value : values) put(value);
  }
  void put(const std::string& text) {
    put<std::uint64_t>(text.size());
    data_.append(text);
  }
  // A named section: read back with StateReader::expect, so that a checkpoint read by the
  // wrong code, or in the wrong order, is refused rather than misread.
  void tag(const char* name) { put(std::string(name)); }

  const std::string& data() const { return data_; }

 private:
  std::string data_;
};

class StateReader {
 public:
  explicit StateReader(const std::string& data) : data_(data) {}

  template <typename T>
  requires std::is_arithmetic_v<T> T get() {
    if (data_.size() - position_ < sizeof(T)) throw StateError("checkpoint ends too early");
    T value;
    std::memcpy(&value, data_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
  }
  template <typename T>
  requires std::is_arithmetic_v<T> std::vector<T> get_vector() {
    const auto size = get<std::uint64_t>();
    if (size > (data_.size() - position_) / sizeof(T)) {
      throw StateError("checkpoint ends too early");
    }
    std::vector<T> values(size);
    for (auto& value : values) value = get<T>();
    return values;
  }
  // A vector whose size the reader knows: a checkpoint of another model is refused.
  template <typename T>
  requires std::is_arithmetic_v<T> std::vector<T> get_vector(std::size_t expected,
                                                             const char* what) {
    std::vector<T> values = get_vector<T>();
    if (values.size() != expected) {
      throw StateError(std::string("checkpoint holds ") + std::to_string(values.size()) + " " +
                       what + ", this run has " + std::to_string(expected));
    }
    return values;
  }
  std::string get_string() {
    const auto size = get<std::uint64_t>();
    if (size > data_.size() - position_) throw StateError("checkpoint ends too early");
    std::string text = data_.substr(position_, size);
    position_ += size;
    return text;
  }
  void expect(const char* name) {
    const std::string found = get_string();
    if (found != name) {
      throw StateError(std::string("checkpoint holds '") + found + "' where '" + name +
                       "' was expected");
    }
  }
  bool at_end() const { return position_ == data_.size(); }

 private:
  const std::string& data_;
  std::size_t position_ = 0;
};

}  // namespace curious::common
