#pragma once
// The HTTP/1.1 transport: Boost.Beast, asynchronous, `threads` event-loop threads, each running
// its own io_context with its share of the connections (no strands, no cross-thread wake-ups
// per request; a connection stays on one thread). Requests of
// blocking routes (device I/O) run on the worker pool and their responses are posted back, so
// the event loop never waits on a device. Body size limit, header/body read timeout and
// keep-alive come from HttpConfig. Every request is logged once with its X-Request-Id.
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "config.hpp"
#include "router.hpp"

namespace handeye::server {

class HttpServer {
 public:
  // `audit` is called after every mutating request with (request, status).
  using AuditHook = std::function<void(const Request&, int status)>;

  HttpServer(const DaemonConfig& config, const Router& router, boost::asio::thread_pool& workers,
             AuditHook audit = {});
  ~HttpServer();

  // Binds and listens; throws std::runtime_error when the address is taken.
  void listen();
  unsigned short port() const { return port_; }
  // Runs the event loop on `threads` threads (returns at once).
  void start();
  // Stops accepting; in-flight requests finish.
  void stop_accepting();
  // Stops the event loop and joins its threads.
  void stop();

  // Routing, authentication and error mapping of one request (used by sessions; public for
  // tests of the transport-free part).
  Response handle(Request& request, const Route* route) const;
  struct Dispatch {
    const Route* route = nullptr;
    std::optional<Response> immediate;  // an error response decided before the handler
  };
  Dispatch resolve(Request& request) const;

  const DaemonConfig& config() const { return config_; }
  boost::asio::thread_pool& workers() { return workers_; }
  void audit(const Request& request, int status) const {
    if (audit_) audit_(request, status);
  }

 private:
  void accept();

  DaemonConfig config_;
  const Router& router_;
  boost::asio::thread_pool& workers_;
  AuditHook audit_;
  // One per event-loop thread; the first also runs the acceptor.
  std::vector<std::unique_ptr<boost::asio::io_context>> contexts_;
  std::vector<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_;
  std::size_t next_context_ = 0;  // round robin of accepted connections (acceptor thread only)
  boost::asio::ip::tcp::acceptor acceptor_;
  unsigned short port_ = 0;
  std::vector<std::thread> threads_;
  std::atomic<bool> accepting_{false};
};

// Problem response of an error.
Response problem_response(const struct ApiError& error, const Request& request);

}  // namespace handeye::server
