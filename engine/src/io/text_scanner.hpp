#pragma once
// TextScanner: walks ASCII mesh files token by token, tracking the line number so that every
// error names where it happened. Numbers are parsed with std::from_chars (locale independent,
// no allocation). Handles LF and CRLF line ends.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

#include "acsmesh/input_error.hpp"

namespace acsmesh::io {

class TextScanner {
 public:
  TextScanner(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  std::size_t line() const { return line_; }
  std::size_t offset() const { return pos_; }
  bool at_end() const { return pos_ >= text_.size(); }
  std::string_view rest() const { return text_.substr(pos_); }

  // Skips spaces and tabs (and a CR directly before a LF) but not line ends.
  void skip_blanks() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\f' || c == '\v' || (c == '\r' && next_is_lf())) {
        ++pos_;
      } else {
        break;
      }
    }
  }

  // Skips all whitespace including line ends.
  void skip_whitespace() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
        ++pos_;
      } else {
        break;
      }
    }
  }

  // True when only blanks remain before the line end (or the end of the text).
  bool at_line_end() {
    skip_blanks();
    return pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '\r';
  }

  // Moves past the current line end; returns false at the end of the text.
  bool next_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ >= text_.size()) return false;
    ++pos_;
    ++line_;
    return pos_ < text_.size();
  }

  // The rest of the current line, without the line end; the position stays at the line end.
  std::string_view rest_of_line() {
    std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::size_t end = pos_;
    if (end > start && text_[end - 1] == '\r') --end;
    return text_.substr(start, end - start);
  }

  // Next whitespace-delimited token on the current line; empty at the line end.
  std::string_view token() {
    skip_blanks();
    std::size_t start = pos_;
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') break;
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }

  // Next token anywhere (crossing line ends), for formats that ignore line structure (OFF).
  std::string_view token_any_line() {
    skip_whitespace();
    return token();
  }

  // Parses a token as a finite double; `what` names the field in the error message.
  double to_double(std::string_view tok, std::string_view what) const {
    if (tok.empty()) fail(InputError::Kind::kMalformed, "missing " + std::string(what));
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (*b == '+') ++b;  // from_chars rejects a leading '+', files use it
    double v = 0.0;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec == std::errc::result_out_of_range) {
      fail(InputError::Kind::kNonFinite,
           std::string(what) + " '" + clip(tok) + "' is out of the double range");
    }
    if (ec != std::errc() || p != e) {
      fail(InputError::Kind::kMalformed, "malformed " + std::string(what) + " '" + clip(tok) + "'");
    }
    if (!std::isfinite(v)) {
      fail(InputError::Kind::kNonFinite,
           std::string(what) + " is not finite ('" + clip(tok) + "')");
    }
    return v;
  }

  // Parses a token as a signed integer.
  std::int64_t to_int(std::string_view tok, std::string_view what) const {
    if (tok.empty()) fail(InputError::Kind::kMalformed, "missing " + std::string(what));
    const char* b = tok.data();
    const char* e = tok.data() + tok.size();
    if (*b == '+') ++b;
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec == std::errc::result_out_of_range) {
      fail(InputError::Kind::kTooLarge, std::string(what) + " '" + clip(tok) + "' is too large");
    }
    if (ec != std::errc() || p != e) {
      fail(InputError::Kind::kMalformed, "malformed " + std::string(what) + " '" + clip(tok) + "'");
    }
    return v;
  }

  [[noreturn]] void fail(InputError::Kind kind, const std::string& detail) const {
    throw InputError(kind, std::string(source_), "line " + std::to_string(line_), detail);
  }

 private:
  bool next_is_lf() const { return pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n'; }
  // Tokens reach error messages, logs and gRPC statuses: bounded and printable ASCII (raw
  // bytes of a binary file are no valid UTF-8 and broke the server's JSON log).
  static std::string clip(std::string_view tok) {
    std::string s(tok.substr(0, 40));
    for (char& c : s) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    }
    return tok.size() > 40 ? s + "..." : s;
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace acsmesh::io
