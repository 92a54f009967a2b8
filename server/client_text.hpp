#pragma once
// client_text: a client-given string (session id, file name, mask path) as it may appear in a
// status message or a log line. Unbounded or raw, a hostile id would make every NOT_FOUND echo
// megabytes into the trailers and the log, and a newline in it would forge log lines.

#include <cstddef>
#include <string>
#include <string_view>

namespace acsmesh::server {

// At most max_chars printable ASCII characters of s; others become '?'; a cut string ends in
// "...(N bytes)".
std::string client_text(std::string_view s, std::size_t max_chars = 64);

}  // namespace acsmesh::server
