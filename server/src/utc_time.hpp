#pragma once
// Wall-clock time as the daemon writes it everywhere (store rows, job events, JSON log lines).
#include <string>

namespace handeye::server {

// ISO 8601 UTC timestamp with milliseconds: "2026-12-13T11:22:12.345Z".
std::string utc_timestamp();

}  // namespace handeye::server
