#include "http_server.hpp"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cmath>
#include <random>

#include "api_error.hpp"
#include "log.hpp"

namespace handeye::server {
namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::string new_request_id() {
  thread_local std::mt19937_64 engine{std::random_device{}()};
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(engine()));
  return buffer;
}

bool acceptable_request_id(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id)
    if (c < 0x21 || c > 0x7e) return false;
  return true;
}

bool token_matches(const std::string& expected, const std::string& given) {
  // Constant time in the length of the expected token.
  unsigned char diff = static_cast<unsigned char>(expected.size() != given.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : 0));
  return diff == 0;
}

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, HttpServer& server)
      : stream_(std::move(socket)), server_(server), timer_(stream_.get_executor()) {
    // Beast reads max(512, free capacity) bytes per call: without room a 5 KB solve request
    // took ~10 recvmsg calls.
    buffer_.reserve(kReadBufferBytes);
    beast::error_code ec;
    const auto endpoint = stream_.socket().remote_endpoint(ec);
    client_ = ec ? "unknown" : endpoint.address().to_string();  // once, not a syscall a request
  }

  void run() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(true); });
  }

 private:
  void read(bool first) {
    parser_.emplace();
    parser_->body_limit(server_.config().http.body_limit_bytes);
    parser_->header_limit(16 * 1024);
    const int timeout = first ? server_.config().http.header_timeout_ms
                              : server_.config().http.keep_alive_timeout_ms;
    stream_.expires_after(std::chrono::milliseconds(timeout));
    // The header first: a declared length over the limit is refused before any body is read.
    http::async_read_header(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_header(ec); });
  }

  void on_header(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == net::error::eof) return close();
    // The parser checks a declared Content-Length against the limit as the header completes.
    if (ec == http::error::body_limit) return refuse_body();
    if (ec) return close();  // timeout or broken connection: nothing sensible to answer
    stream_.expires_after(std::chrono::milliseconds(server_.config().http.header_timeout_ms));
    auto read_body = [self = shared_from_this()] {
      http::async_read(self->stream_, self->buffer_, *self->parser_,
                       [self](beast::error_code ec, std::size_t) { self->on_read(ec); });
    };
    // curl sends "Expect: 100-continue" before large bodies and waits a second without it.
    if (beast::iequals(parser_->get()[http::field::expect], "100-continue")) {
      auto go_on = std::make_shared<http::response<http::empty_body>>(http::status::continue_, 11);
      return http::async_write(
          stream_, *go_on,
          [self = shared_from_this(), go_on, read_body](beast::error_code ec, std::size_t) {
            if (ec) return self->close();
            read_body();
          });
    }
    read_body();
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == net::error::eof) return close();
    if (ec == http::error::body_limit) return refuse_body();  // chunked, no declared length
    if (ec) return close();
    begin_request();
    keep_alive_ = parser_->get().keep_alive();
    HttpServer::Dispatch dispatch = server_.resolve(request_);
    if (dispatch.immediate) return write(std::move(*dispatch.immediate));
    if (!dispatch.route->blocking) return write(server_.handle(request_, dispatch.route));
    // Device I/O: off the event loop, then back onto this session's strand.
    net::post(server_.workers(), [self = shared_from_this(), route = dispatch.route] {
      Response response = self->server_.handle(self->request_, route);
      net::post(self->stream_.get_executor(), [self, response = std::move(response)]() mutable {
        self->write(std::move(response));
      });
    });
  }

  // 413, then the connection ends without a reset: the rest of the body the client may still be
  // sending is read and dropped (drain) before the socket closes.
  void refuse_body() {
    begin_request();
    keep_alive_ = false;
    draining_ = true;
    write(problem_response(
        ApiError(413, "body_too_large",
                 "the request body exceeds " +
                     std::to_string(server_.config().http.body_limit_bytes) + " bytes",
                 "(body)", "send a smaller document or raise http.body_limit_bytes"),
        request_));
  }

  Request& begin_request() {
    started_ = std::chrono::steady_clock::now();
    auto& message = parser_->get();
    request_ = Request{};
    request_.method = std::string(message.method_string());
    request_.target = std::string(message.target());
    parse_target(request_.target, request_.path, request_.query);
    request_.body = std::move(message.body());
    request_.content_type = std::string(message[http::field::content_type]);
    request_.authorization = std::string(message[http::field::authorization]);
    request_.client = client_;
    const std::string id(message["X-Request-Id"]);
    request_.request_id = acceptable_request_id(id) ? id : new_request_id();
    return request_;
  }

  void write(Response response) {
    status_ = response.status;
    if (request_.mutating) server_.audit(request_, status_);
    if (response.events) return write_event_stream(std::move(response));
    auto message = std::make_shared<http::response<http::string_body>>();
    message->version(11);
    message->result(static_cast<unsigned>(response.status));
    message->set(http::field::server, "handeye/" HANDEYE_VERSION);
    message->set(http::field::content_type, response.content_type);
    message->set("X-Request-Id", request_.request_id);
    for (auto& [name, value] : response.headers) message->set(name, value);
    if (request_.method != "HEAD") message->body() = std::move(response.body);
    message->keep_alive(keep_alive_);
    message->prepare_payload();
    if (request_.method == "HEAD") message->content_length(response.body.size());
    stream_.expires_after(std::chrono::milliseconds(server_.config().http.header_timeout_ms));
    http::async_write(stream_, *message,
                      [self = shared_from_this(), message](beast::error_code ec, std::size_t) {
                        self->log_request();
                        if (ec) return self->close();
                        if (self->draining_) return self->drain();
                        if (!self->keep_alive_) return self->close();
                        self->read(false);
                      });
  }

  void log_request() const {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started_)
            .count();
    server::log_request(status_, request_.method, request_.path, std::round(ms * 1000.0) / 1000.0,
                        request_.request_id, request_.client);
  }

  // text/event-stream: the header, then whatever the stream yields every 100 ms until it ends;
  // the body ends with the connection (curl -N shows events as they come).
  void write_event_stream(Response response) {
    events_ = std::move(response.events);
    std::string head =
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n"
        "Connection: close\r\nX-Request-Id: " +
        request_.request_id + "\r\n\r\n";
    stream_.expires_never();
    log_request();
    pending_ = std::move(head);
    events_->poll(cursor_, pending_);
    flush_events();
  }

  void flush_events() {
    net::async_write(stream_, net::buffer(pending_),
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (ec) return self->close();
                       self->pending_.clear();
                       self->poll_events();
                     });
  }

  void poll_events() {
    const bool more = events_->poll(cursor_, pending_);
    if (!pending_.empty()) return flush_events();
    if (!more) return close();
    timer_.expires_after(std::chrono::milliseconds(100));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->close();
      self->poll_events();
    });
  }

  // After the 413: no more sending, read whatever still comes (bounded in bytes and time), then
  // close. Closing with unread data would make the kernel answer with a reset, and the client
  // could lose the 413 it has not read yet.
  void drain() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.expires_after(std::chrono::milliseconds(server_.config().http.header_timeout_ms));
    drain_buffer_.resize(64 * 1024);
    read_some_to_drop();
  }
  void read_some_to_drop() {
    stream_.async_read_some(net::buffer(drain_buffer_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              // Bounded: past 64 MiB (or the timeout) it is a flood, not a body.
                              if (ec || self->drained_ > kMaxDrainBytes) return self->close();
                              self->read_some_to_drop();
                            });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  HttpServer& server_;
  net::steady_timer timer_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  Request request_;
  bool keep_alive_ = true;
  int status_ = 0;
  std::chrono::steady_clock::time_point started_;
  std::shared_ptr<EventStream> events_;
  std::size_t cursor_ = 0;
  std::string pending_;
  bool draining_ = false;
  std::vector<char> drain_buffer_;
  std::size_t drained_ = 0;
  std::string client_;  // the peer's address
  static constexpr std::size_t kMaxDrainBytes = 64u << 20;
  static constexpr std::size_t kReadBufferBytes = 64u << 10;
};

// Single-threaded contexts: the hint lets asio skip the locking a shared scheduler needs.
std::vector<std::unique_ptr<net::io_context>> make_contexts(int threads) {
  std::vector<std::unique_ptr<net::io_context>> contexts;
  for (int i = 0; i < std::max(threads, 1); ++i)
    contexts.push_back(std::make_unique<net::io_context>(1));
  return contexts;
}

}  // namespace

Response problem_response(const ApiError& error, const Request& request) {
  Response response =
      Response::json(problem_document(error, request.path, request.request_id), error.status);
  response.content_type = "application/problem+json";
  if (error.status == 401)
    response.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"handeye\"");
  return response;
}

HttpServer::HttpServer(const DaemonConfig& config, const Router& router, net::thread_pool& workers,
                       AuditHook audit)
    : config_(config),
      router_(router),
      workers_(workers),
      audit_(std::move(audit)),
      contexts_(make_contexts(config.http.threads)),
      acceptor_(*contexts_.front()) {
  // Each context's run() returns only on stop(), not when its connections are idle.
  for (auto& context : contexts_) work_.push_back(net::make_work_guard(*context));
}

HttpServer::~HttpServer() {
  stop();
}

void HttpServer::listen() {
  beast::error_code ec;
  const auto address = net::ip::make_address(config_.host, ec);
  if (ec) throw ConfigError("listen", "'" + config_.host + "' is not an IP address");
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(config_.port));
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(endpoint, ec);
  if (ec)
    throw std::runtime_error("cannot listen on " + config_.host + ":" +
                             std::to_string(config_.port) + ": " + ec.message());
  acceptor_.listen(net::socket_base::max_listen_connections);
  port_ = acceptor_.local_endpoint().port();
  accepting_ = true;
  accept();
}

void HttpServer::accept() {
  net::io_context& context = *contexts_[next_context_++ % contexts_.size()];
  acceptor_.async_accept(context, [this](beast::error_code ec, tcp::socket socket) {
    if (!accepting_) return;
    if (!ec) {
      socket.set_option(tcp::no_delay(true), ec);
      std::make_shared<Session>(std::move(socket), *this)->run();
    }
    accept();
  });
}

void HttpServer::start() {
  for (auto& context : contexts_)
    threads_.emplace_back([context = context.get()] { context->run(); });
}

void HttpServer::stop_accepting() {
  net::post(*contexts_.front(), [this] {
    accepting_ = false;
    beast::error_code ignored;
    acceptor_.close(ignored);
  });
}

void HttpServer::stop() {
  for (auto& context : contexts_) context->stop();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

HttpServer::Dispatch HttpServer::resolve(Request& request) const {
  Dispatch dispatch;
  Router::Match match = router_.match(request.method, request.path);
  if (!match.route) {
    if (match.allowed.empty()) {
      dispatch.immediate =
          problem_response(ApiError(404, "no_such_route", "no endpoint " + request.path, "(path)",
                                    "see openapi.yaml or GET /v1/routes for the endpoints"),
                           request);
    } else {
      std::string allow;
      for (const auto& m : match.allowed) allow += (allow.empty() ? "" : ", ") + m;
      Response r = problem_response(
          ApiError(405, "method_not_allowed", request.method + " is not allowed on " + request.path,
                   "(method)", "use one of: " + allow),
          request);
      r.headers.emplace_back("Allow", allow);
      dispatch.immediate = std::move(r);
    }
    return dispatch;
  }
  request.params = std::move(match.params);
  request.mutating = match.route->mutating;
  if (match.route->mutating && !config_.token.empty()) {
    const std::string prefix = "Bearer ";
    if (request.authorization.rfind(prefix, 0) != 0) {
      dispatch.immediate = problem_response(
          ApiError(401, "unauthorized", "this endpoint changes state and needs a bearer token",
                   "Authorization", "send 'Authorization: Bearer <token>'"),
          request);
      return dispatch;
    }
    if (!token_matches(config_.token, request.authorization.substr(prefix.size()))) {
      dispatch.immediate = problem_response(
          ApiError(403, "forbidden", "the bearer token is not the configured one", "Authorization",
                   "use the token of the daemon's config or HANDEYE_TOKEN"),
          request);
      return dispatch;
    }
  }
  dispatch.route = match.route;
  return dispatch;
}

Response HttpServer::handle(Request& request, const Route* route) const {
  try {
    return route->handler(request);
  } catch (const ApiError& e) {
    return problem_response(e, request);
  } catch (const nlohmann::json::exception& e) {
    // A handler read a field with the wrong type without checking it first.
    return problem_response(ApiError(400, "invalid_document", e.what(), "(body)",
                                     "check the field types against openapi.yaml"),
                            request);
  } catch (const std::exception& e) {
    log_event(spdlog::level::err, "handler failed",
              {{"path", request.path}, {"error", e.what()}, {"request_id", request.request_id}});
    return problem_response(ApiError(500, "internal_error", e.what()), request);
  }
}

}  // namespace handeye::server
