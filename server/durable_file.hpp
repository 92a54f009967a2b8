#pragma once
// Durable files: write-and-fsync and directory fsync, the steps of a crash-safe replace (write
// a temporary, fsync it, rename it over the final name, fsync the directory), and a bounded
// whole-file read.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace acsmesh::server {

// Creates or truncates path, writes bytes and fsyncs; std::system_error naming path on failure.
void write_synced(const std::filesystem::path& path, std::string_view bytes);
// Writes only the first `prefix` bytes (fault injection: a write cut short), fsynced.
void write_synced_prefix(const std::filesystem::path& path, std::string_view bytes,
                         std::size_t prefix);
// rename(2) from -> to; std::system_error on failure (durable after sync_directory).
void rename_file(const std::filesystem::path& from, const std::filesystem::path& to);
// fsyncs a directory so that the renames and unlinks in it are durable.
void sync_directory(const std::filesystem::path& dir);
// The whole file; std::system_error if unreadable, std::length_error if over max_bytes.
std::string read_whole_file(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace acsmesh::server
