#pragma once
// Text of a fixed capacity, stored inline: what the real-time loop writes
// into events and results never allocates (docs/teleop.md "The loop thread").
// Text beyond the capacity is cut, and the cut is marked with "...", so a
// reader knows there was more. Converts to std::string_view (and to
// std::string, for the non-real-time side that keeps it).

#include <algorithm>
#include <array>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>

namespace lapsurgie {

template <std::size_t Capacity>
class BoundedText {
  static_assert(Capacity >= 8, "room for some text and the cut mark");

 public:
  static constexpr std::size_t kCapacity = Capacity;
  static constexpr std::size_t npos = std::string_view::npos;

  constexpr BoundedText() noexcept = default;
  // Implicit: a literal, a view or a string is text of any capacity.
  BoundedText(std::string_view text) noexcept { append(text); }      // NOLINT(google-explicit-constructor)
  BoundedText(const char* text) noexcept { append(std::string_view(text)); }  // NOLINT
  BoundedText(const std::string& text) noexcept { append(std::string_view(text)); }  // NOLINT
  template <std::size_t Other>
  BoundedText(const BoundedText<Other>& text) noexcept {  // NOLINT(google-explicit-constructor)
    append(text.view());
  }

  BoundedText& append(std::string_view text) noexcept {
    if (truncated_) return *this;
    const std::size_t room = Capacity - size_;
    if (text.size() <= room) {
      std::copy(text.begin(), text.end(), data_.begin() + static_cast<std::ptrdiff_t>(size_));
      size_ += text.size();
    } else {
      std::copy_n(text.begin(), room, data_.begin() + static_cast<std::ptrdiff_t>(size_));
      size_ = Capacity;
      mark_cut();
    }
    data_[size_] = '\0';
    return *this;
  }
  template <std::size_t Other>
  BoundedText& append(const BoundedText<Other>& text) noexcept {
    return append(text.view());
  }
  BoundedText& append(const char* text) noexcept { return append(std::string_view(text)); }
  BoundedText& append(const std::string& text) noexcept { return append(std::string_view(text)); }

  /// Appends printf-formatted text (vsnprintf into the free space: no allocation).
#if defined(__GNUC__)
  __attribute__((format(printf, 2, 3)))
#endif
  BoundedText& append_format(const char* format, ...) noexcept {
    va_list arguments;
    va_start(arguments, format);
    append_vformat(format, arguments);
    va_end(arguments);
    return *this;
  }
#if defined(__GNUC__)
  __attribute__((format(printf, 2, 0)))
#endif
  BoundedText& append_vformat(const char* format, va_list arguments) noexcept {
    if (truncated_) return *this;
    const std::size_t room = Capacity - size_;
    const int length = std::vsnprintf(data_.data() + size_, room + 1, format, arguments);
    if (length < 0) {
      data_[size_] = '\0';
      return *this;
    }
    if (static_cast<std::size_t>(length) > room) {
      size_ = Capacity;
      mark_cut();
    } else {
      size_ += static_cast<std::size_t>(length);
    }
    data_[size_] = '\0';
    return *this;
  }

  template <typename Text>
  BoundedText& operator+=(const Text& text) noexcept {
    return append(text);
  }

  void clear() noexcept {
    size_ = 0;
    truncated_ = false;
    data_[0] = '\0';
  }

  [[nodiscard]] std::string_view view() const noexcept { return {data_.data(), size_}; }
  operator std::string_view() const noexcept { return view(); }  // NOLINT(google-explicit-constructor)
  operator std::string() const { return std::string(view()); }   // NOLINT(google-explicit-constructor)
  [[nodiscard]] std::string str() const { return std::string(view()); }
  [[nodiscard]] const char* c_str() const noexcept { return data_.data(); }
  [[nodiscard]] const char* data() const noexcept { return data_.data(); }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t length() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Whether text was cut at the capacity (it then ends with "...").
  [[nodiscard]] bool truncated() const noexcept { return truncated_; }
  [[nodiscard]] std::size_t find(std::string_view text, std::size_t from = 0) const noexcept {
    return view().find(text, from);
  }
  [[nodiscard]] bool starts_with(std::string_view text) const noexcept { return view().starts_with(text); }
  [[nodiscard]] bool ends_with(std::string_view text) const noexcept { return view().ends_with(text); }

  friend bool operator==(const BoundedText& a, std::string_view b) noexcept { return a.view() == b; }
  friend bool operator==(const BoundedText& a, const char* b) noexcept { return a.view() == std::string_view(b); }
  friend bool operator==(const BoundedText& a, const std::string& b) noexcept { return a.view() == b; }
  template <std::size_t Other>
  friend bool operator==(const BoundedText& a, const BoundedText<Other>& b) noexcept {
    return a.view() == b.view();
  }
  friend std::ostream& operator<<(std::ostream& out, const BoundedText& text) { return out << text.view(); }
  // Concatenation into a std::string: for the side that words errors off
  // the loop (it allocates; the loop appends instead).
  friend std::string operator+(const std::string& a, const BoundedText& b) { return a + std::string(b.view()); }
  friend std::string operator+(const char* a, const BoundedText& b) { return std::string(a) + std::string(b.view()); }
  friend std::string operator+(const BoundedText& a, const std::string& b) { return std::string(a.view()) + b; }
  friend std::string operator+(const BoundedText& a, const char* b) { return std::string(a.view()) + b; }

 private:
  // The mark replaces the last characters kept, never part of one: a cut
  // inside a UTF-8 sequence ("°", "µ") would leave text that JSON refuses.
  void mark_cut() noexcept {
    truncated_ = true;
    constexpr std::string_view kCut = "...";
    std::size_t at = Capacity - kCut.size();
    while (at > 0 && (static_cast<unsigned char>(data_[at]) & 0xC0u) == 0x80u) --at;
    std::copy(kCut.begin(), kCut.end(), data_.begin() + static_cast<std::ptrdiff_t>(at));
    size_ = at + kCut.size();
  }

  std::array<char, Capacity + 1> data_{};
  std::size_t size_ = 0;
  bool truncated_ = false;
};

}  // namespace lapsurgie
