#pragma once
// A byte stream that saves or loads the small state of a run (the solver's counters and ledger,
// a scenario's observables, the run driver's position) for a checkpoint (checkpoint.hpp). One
// member function per class visits its state with io(); the same call saves and loads, so the
// list of what is saved and the list of what is restored cannot differ. Values are copied as their
// bytes (doubles exactly: a restarted run continues bitwise); containers are length-prefixed, and
// a load that runs past the end or finds an impossible length throws std::runtime_error (the
// checkpoint code turns it into a refusal naming the file).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace cermet::mca {

class StateStream {
 public:
  /// A stream to save into.
  StateStream() = default;
  /// A stream that loads from `bytes`.
  explicit StateStream(std::vector<std::uint8_t> bytes)
      : loading_(true), bytes_(std::move(bytes)) {}

  bool loading() const { return loading_; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  /// Loading: whether every byte was read (a stream of another layout leaves some, or runs out).
  bool at_end() const { return pos_ == bytes_.size(); }

  /// Trivially copyable values (numbers, flags, enums, plain structs of numbers).
  template <class T>
  std::enable_if_t<std::is_trivially_copyable_v<T>> io(T& value) {
    raw(&value, sizeof(T));
  }
  template <class T>
  std::enable_if_t<std::is_trivially_copyable_v<T>> io(std::vector<T>& values) {
    std::uint64_t n = values.size();
    io(n);
    if (loading_) {
      if (n > (bytes_.size() - pos_) / (sizeof(T) > 0 ? sizeof(T) : 1))
        throw std::runtime_error("state stream: a list longer than the data");
      values.resize(std::size_t(n));
    }
    if (n > 0) raw(values.data(), std::size_t(n) * sizeof(T));
  }
  void io(std::string& text) {
    std::vector<char> chars(text.begin(), text.end());
    io(chars);
    if (loading_) text.assign(chars.begin(), chars.end());
  }
  /// Lists of other values (strings, pairs, objects), element by element.
  template <class T>
  std::enable_if_t<!std::is_trivially_copyable_v<T>> io(std::vector<T>& values) {
    std::uint64_t n = values.size();
    io(n);
    if (loading_) {
      if (n > bytes_.size() - pos_) throw std::runtime_error("state stream: a list too long");
      values.resize(std::size_t(n));
    }
    for (auto& v : values) io(v);
  }
  template <class A, class B>
  void io(std::pair<A, B>& pair) {
    io(pair.first);
    io(pair.second);
  }
  /// JSON as CBOR: numbers keep every bit (NaN and infinities too).
  void io(nlohmann::json& value) {
    std::vector<std::uint8_t> cbor;
    if (!loading_) cbor = nlohmann::json::to_cbor(value);
    io(cbor);
    if (loading_) value = nlohmann::json::from_cbor(cbor);
  }
  /// Objects with a `void checkpoint_state(StateStream&)` member.
  template <class T>
  auto io(T& object) -> decltype(object.checkpoint_state(*this)) {
    object.checkpoint_state(*this);
  }

 private:
  void raw(void* data, std::size_t size) {
    if (loading_) {
      if (size > bytes_.size() - pos_) throw std::runtime_error("state stream: data ends early");
      std::memcpy(data, bytes_.data() + pos_, size);
      pos_ += size;
    } else {
      const std::size_t at = bytes_.size();
      bytes_.resize(at + size);
      std::memcpy(bytes_.data() + at, data, size);
    }
  }
  bool loading_ = false;
  std::vector<std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace cermet::mca
