// Internal: the tokenizer the text mesh readers share (PLY ascii, OBJ, OFF, ASCII STL). It reads
// from a byte range that need not be NUL-terminated, never past its end, and parses numbers with
// std::from_chars (locale-independent; "nan" and "inf" parse, and preparation rejects them).
#pragma once

#include <charconv>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace penumbra::bake::detail {

class TextCursor {
 public:
  TextCursor(const unsigned char* begin, const unsigned char* end)
      : p_(reinterpret_cast<const char*>(begin)), end_(reinterpret_cast<const char*>(end)) {}

  bool atEnd() const { return p_ >= end_; }
  std::size_t remaining() const { return atEnd() ? 0 : std::size_t(end_ - p_); }
  std::size_t line() const { return line_; }

  // Spaces, tabs and carriage returns; newlines too when `newlines`.
  void skipBlanks(bool newlines) {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\f' || *p_ == '\v' ||
                         (newlines && *p_ == '\n'))) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  // Past the next newline (or to the end).
  void nextLine() {
    while (p_ < end_ && *p_ != '\n') ++p_;
    if (p_ < end_) {
      ++p_;
      ++line_;
    }
  }
  bool atLineEnd() {
    skipBlanks(false);
    return p_ >= end_ || *p_ == '\n';
  }
  // The next whitespace-free word on this line ("" at the line's end).
  std::string_view word() {
    skipBlanks(false);
    const char* start = p_;
    while (p_ < end_ && !isBlank(*p_)) ++p_;
    return {start, std::size_t(p_ - start)};
  }
  // The next word on this line, left unread.
  std::string_view peekWord() {
    const char* save = p_;
    const std::string_view w = word();
    p_ = save;
    return w;
  }
  // The next word anywhere ahead (newlines skipped; "" at the end).
  std::string_view anyWord() {
    skipBlanks(true);
    return word();
  }
  bool number(double* out, bool acrossLines = false) {
    skipBlanks(acrossLines);
    const char* s = p_;
    if (s < end_ && *s == '+') ++s;  // from_chars takes no leading '+'
    const auto r = std::from_chars(s, end_, *out);
    if (r.ec != std::errc() || (r.ptr < end_ && !isBlank(*r.ptr))) return false;
    p_ = r.ptr;
    return true;
  }
  bool integer(std::int64_t* out, bool acrossLines = false) {
    skipBlanks(acrossLines);
    const char* s = p_;
    if (s < end_ && *s == '+') ++s;
    const auto r = std::from_chars(s, end_, *out);
    if (r.ec != std::errc() || (r.ptr < end_ && !isBlank(*r.ptr) && *r.ptr != '/')) return false;
    p_ = r.ptr;
    return true;
  }
  // Consumes one character if it is `c`.
  bool take(char c) {
    if (p_ < end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }
  const unsigned char* position() const { return reinterpret_cast<const unsigned char*>(p_); }

 private:
  static bool isBlank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }
  const char* p_;
  const char* end_;
  std::size_t line_ = 1;
};

}  // namespace penumbra::bake::detail
