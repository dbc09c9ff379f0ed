#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "api/api.hpp"
#include "net/access_log.hpp"
#include "tauex/core/parallel.hpp"

namespace tauex::server {

/// Limits and settings of the connection layer.
struct ServerConfig {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8080;                   ///< 0 picks a free port
  std::size_t io_threads = 2;                  ///< I/O threads, and as many handler threads
  std::size_t max_body = 1u << 20;             ///< request body limit [bytes]
  std::size_t max_scene_body = 16u << 20;      ///< body limit of POST /scenes and /robots [bytes]
  std::size_t max_header = 8192;               ///< request header limit [bytes]
  std::chrono::seconds idle_timeout{30};       ///< per request read / response or frame write
  std::chrono::seconds handshake_timeout{10};  ///< WebSocket handshake
  std::chrono::seconds drain_timeout{5};       ///< reading the rest of a refused request, in all
  std::size_t stream_queue_frames = 1024;      ///< live frames a stream client may lag behind
  std::vector<std::string> allowed_origins;    ///< extra Origins allowed to open streams
  /// Host header names (without port) the server answers; "*" any. Empty: the loopback names
  /// (localhost, 127.0.0.1, ::1) when bound to a loopback address, else start() refuses.
  std::vector<std::string> allowed_hosts;
  /// Open connections (HTTP and streams); more are answered 503 and closed. Also kept below
  /// the process's descriptor limit.
  std::size_t max_connections = 4096;
  std::size_t max_viewers = 64;  ///< stream clients of one run; more get 429 too_many_viewers
  std::string access_log = "-";  ///< "-" standard output, "" none, else a file (AccessLog)
};

/// The Beast HTTP/1.1 + WebSocket server: one strand per connection on a pool of I/O
/// threads, request handlers on their own pool, streams fed by the runs' hubs.
class HttpServer {
 public:
  HttpServer(ServerConfig config, Api& api);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds, listens and starts the threads. \return the port listened on.
  /// \throws tauex::Error invalid_argument when the address cannot be bound.
  std::uint16_t start();
  /// Stops accepting, closes every connection and joins the threads. Idempotent.
  void stop();
  /// Blocks until SIGINT or SIGTERM.
  static int waitForSignal();

  const ServerConfig& config() const { return config_; }
  Api& api() { return api_; }
  boost::asio::io_context& handlers() { return handlers_; }
  AccessLog& accessLog() { return access_log_; }
  /// Whether a request with this Host header may be answered (the allow-list; no Host: yes).
  bool hostAllowed(std::string_view host) const;

  /// Counts a connection while it lives.
  class ConnectionSlot {
   public:
    explicit ConnectionSlot(std::atomic<std::size_t>& count) : count_(&count) { ++*count_; }
    ~ConnectionSlot() { --*count_; }
    ConnectionSlot(const ConnectionSlot&) = delete;
    ConnectionSlot& operator=(const ConnectionSlot&) = delete;

   private:
    std::atomic<std::size_t>* count_;
  };
  std::atomic<std::size_t>& connectionCount() { return connections_; }

 private:
  void accept();

  ServerConfig config_;
  Api& api_;
  // Before the I/O context: sessions it still holds when it is destroyed use them.
  std::atomic<std::size_t> connections_{0};
  std::size_t max_connections_ = 0;
  AccessLog access_log_;
  boost::asio::io_context ioc_;
  boost::asio::io_context handlers_;  ///< request handlers, run by handler_threads_
  /// Keeps handlers_ running while idle; reset on stop() so that its threads finish the queue.
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> handlers_work_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer accept_timer_;  ///< backoff when out of descriptors
  WorkerThreads io_threads_, handler_threads_;
  std::atomic<bool> stopped_{false};
};

/// Whether a WebSocket upgrade from `origin` may proceed: no Origin (not a browser), an
/// Origin whose host:port is `host` (same origin), or one of `allowed`.
bool originAllowed(const std::string& origin, const std::string& host,
                   const std::vector<std::string>& allowed);

}  // namespace tauex::server
