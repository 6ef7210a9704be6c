#pragma once
// Test helper: runs the real `handeye serve` executable on an ephemeral port with simulated
// devices and a temporary data directory, and talks HTTP/1.1 to it with a small synchronous
// Boost.Beast client.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace handeye::test {

using nlohmann::json;

struct HttpReply {
  int status = 0;
  std::map<std::string, std::string> headers;
  std::string body;
  json json_body() const { return json::parse(body); }
  std::string header(const std::string& name) const {
    auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

inline std::filesystem::path handeye_executable() {
  return std::filesystem::path(HANDEYE_BINARY_DIR) / "server" / "handeye";
}

inline std::filesystem::path make_temp_dir(const std::string& tag) {
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("handeye-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

class DaemonProcess {
 public:
  // `config` is merged into a test default (port 0, simulated devices with instant moves).
  explicit DaemonProcess(const json& overrides = json::object(),
                         const std::filesystem::path& data_dir = {},
                         std::map<std::string, std::string> env = {})
      : dir_(make_temp_dir("daemon")),
        data_dir_(data_dir.empty() ? dir_ / "data" : data_dir),
        env_(std::move(env)) {
    config_ = {{"listen", "127.0.0.1:0"},
               {"data_dir", data_dir_.string()},
               {"log", {{"level", "warn"}}},
               {"devices",
                {{"timeout_ms", 20000},
                 {"robot",
                  {{"type", "simulated"},
                   {"options", {{"linear_speed_mm_s", 0}, {"angular_speed_deg_s", 0}}}}}}}};
    config_.merge_patch(overrides);
    start();
  }
  ~DaemonProcess() {
    stop(SIGKILL);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  void start() {
    const auto config_path = dir_ / "config.json";
    std::ofstream(config_path) << config_.dump(2);
    const auto port_file = dir_ / "port";
    std::filesystem::remove(port_file);
    log_path_ = dir_ / "daemon.log";
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const auto& [k, v] : env_) ::setenv(k.c_str(), v.c_str(), 1);
      const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 2);
        ::dup2(fd, 1);
      }
      const std::string exe = handeye_executable().string();
      const std::string cfg = config_path.string();
      const std::string pf = port_file.string();
      ::execl(exe.c_str(), exe.c_str(), "serve", "--config", cfg.c_str(), "--port-file", pf.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      std::ifstream in(port_file);
      if (in >> port_) return;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        throw std::runtime_error("handeye serve exited at start: " + log());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    throw std::runtime_error("handeye serve did not write its port: " + log());
  }

  // Sends `signal` and waits; returns the exit code (or 128 + signal).
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return 128 + WTERMSIG(status);
  }

  std::string log() const {
    std::ifstream in(log_path_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  HttpReply request(const std::string& method, const std::string& target,
                    const std::string& body = "",
                    std::map<std::string, std::string> headers = {}) const {
    namespace beast = boost::beast;
    namespace http = beast::http;
    boost::asio::io_context ioc;
    beast::tcp_stream stream(ioc);
    stream.expires_after(std::chrono::seconds(300));
    stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"),
                                                  static_cast<unsigned short>(port_)));
    http::request<http::string_body> req(http::string_to_verb(method), target, 11);
    req.set(http::field::host, "127.0.0.1");
    if (!body.empty()) req.set(http::field::content_type, "application/json");
    for (const auto& [k, v] : headers) req.set(k, v);
    req.body() = body;
    req.prepare_payload();
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(64 << 20);
    http::read(stream, buffer, parser);
    HttpReply reply;
    reply.status = static_cast<int>(parser.get().result_int());
    for (const auto& field : parser.get())
      reply.headers[std::string(field.name_string())] = std::string(field.value());
    reply.body = parser.get().body();
    beast::error_code ignored;
    stream.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
    return reply;
  }
  HttpReply get(const std::string& target) const { return request("GET", target); }
  HttpReply post(const std::string& target, const json& body = json::object(),
                 std::map<std::string, std::string> headers = {}) const {
    return request("POST", target, body.dump(), std::move(headers));
  }

  // Polls GET /v1/jobs/{id} until it is over; returns the last snapshot.
  json wait_job(const std::string& id, int seconds = 120) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    json job;
    while (std::chrono::steady_clock::now() < deadline) {
      job = get("/v1/jobs/" + id).json_body();
      const std::string state = job.value("state", "");
      if (state != "queued" && state != "running") return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return job;
  }

  int port() const { return port_; }
  const std::filesystem::path& data_dir() const { return data_dir_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_, data_dir_, log_path_;
  std::map<std::string, std::string> env_;
  json config_;
  pid_t pid_ = -1;
  int port_ = 0;
};

// Rotation angle (degrees) and translation distance between two 4x4 matrices given as rows.
inline void transform_difference(const json& a, const json& b, double& translation,
                                 double& angle_deg) {
  double trace = 0.0, t2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double dt = a[i][3].get<double>() - b[i][3].get<double>();
    t2 += dt * dt;
  }
  for (int i = 0; i < 3; ++i)  // trace(Aᵀ·B)
    for (int k = 0; k < 3; ++k) trace += a[k][i].get<double>() * b[k][i].get<double>();
  translation = std::sqrt(t2);
  const double c = std::clamp((trace - 1.0) / 2.0, -1.0, 1.0);
  angle_deg = std::acos(c) * 180.0 / 3.14159265358979323846;
}

}  // namespace handeye::test
