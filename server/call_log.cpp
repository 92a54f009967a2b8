#include "call_log.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "client_text.hpp"
#include "service_error.hpp"

namespace acsmesh::server {

namespace {
bool g_json = false;
}

void init_logging(const std::string& level, const std::string& format) {
  g_json = format == "json";
  auto logger = spdlog::stderr_logger_mt("acsmesh-server");
  // JSON: the message is the rest of an object built by the callers.
  logger->set_pattern(g_json ? R"({"ts":"%Y-%m-%dT%H:%M:%S.%fZ","level":"%l",%v})"
                             : "%Y-%m-%dT%H:%M:%S.%e %l %v",
                      spdlog::pattern_time_type::utc);
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
}

void log_event(const std::string& event, const std::string& message, bool warning) {
  const auto lvl = warning ? spdlog::level::warn : spdlog::level::info;
  if (g_json) {
    nlohmann::json j = {{"event", event}, {"message", message}};
    // Invalid UTF-8 in a message must not throw out of the call (it would end it UNKNOWN).
    std::string body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    spdlog::log(lvl, "{}", body.substr(1, body.size() - 2));
  } else {
    spdlog::log(lvl, "{} {}", event, message);
  }
}

void CallRecord::finish(const grpc::Status& status) const {
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto lvl = status.ok() ? spdlog::level::info : spdlog::level::warn;
  if (g_json) {
    nlohmann::json j = {{"event", "call"},
                        {"method", method},
                        {"session", client_text(session)},
                        {"owner", owner},
                        {"bytes_in", bytes_in},
                        {"bytes_out", bytes_out},
                        {"ms", ms},
                        {"status", code_name(status.error_code())},
                        {"message", status.error_message()}};
    // Invalid UTF-8 in a message must not throw out of the call (it would end it UNKNOWN).
    std::string body = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    spdlog::log(lvl, "{}", body.substr(1, body.size() - 2));
  } else {
    spdlog::log(lvl,
                "call method={} session={} owner={} bytes_in={} bytes_out={} ms={:.2f} status={}{}",
                method, session.empty() ? "-" : client_text(session), owner.empty() ? "-" : owner,
                bytes_in, bytes_out, ms, code_name(status.error_code()),
                status.ok() ? "" : " message=\"" + status.error_message() + "\"");
  }
}

}  // namespace acsmesh::server
