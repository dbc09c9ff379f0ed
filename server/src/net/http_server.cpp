#include "net/http_server.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <iostream>
#include <limits>
#include <optional>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <sys/resource.h>

#include "http/problem.hpp"
#include "tauex/core/version.hpp"

namespace tauex::server {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

bool originAllowed(const std::string& origin, const std::string& host,
                   const std::vector<std::string>& allowed) {
  if (origin.empty() || std::find(allowed.begin(), allowed.end(), origin) != allowed.end()) {
    return true;
  }
  const std::size_t scheme = origin.find("://");
  if (scheme == std::string::npos) return false;
  return origin.substr(scheme + 3) == host;
}

namespace {

/// The host name of a Host header value, lower-case, without port or IPv6 brackets.
std::string hostName(std::string_view host) {
  std::string_view part = host.substr(0, host.find(':'));
  if (!host.empty() && host.front() == '[') {
    part = host.substr(1, host.find(']') - 1);  // to the end when there is no ']'
  } else if (host.find(':') != host.rfind(':')) {
    part = host;  // a bare IPv6 address (as --allowed-hosts may give it)
  }
  std::string name = lowerCase(part);
  while (!name.empty() && name.back() == '.') name.pop_back();
  return name;
}

/// The 503 written to a connection over the cap before it is closed.
constexpr std::string_view kBusyResponse =
    "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/problem+json\r\n"
    "Retry-After: 1\r\nConnection: close\r\nContent-Length: 192\r\n\r\n"
    "{\"type\":\"urn:tauex:problem:too_many_connections\",\"title\":\"Service Unavailable\","
    "\"status\":503,\"detail\":\"the server has as many connections as it takes\","
    "\"code\":\"too_many_connections\",\"errors\":[]}";

/// One WebSocket stream client: drains its ClientQueue with one write in flight, and reads
/// (and ignores) what the client sends so that pings, pongs and close are handled.
class StreamSession : public std::enable_shared_from_this<StreamSession> {
 public:
  StreamSession(tcp::socket&& socket, std::shared_ptr<RunHub> hub,
                std::unique_ptr<RunHub::ViewerSeat> seat, HttpServer& server)
      : slot_(server.connectionCount()),
        ws_(std::move(socket)),
        write_timer_(ws_.get_executor()),
        hub_(std::move(hub)),
        seat_(std::move(seat)),
        config_(server.config()) {}

  ~StreamSession() {
    if (queue_) hub_->unsubscribe(queue_.get());
  }

  void start(HttpRequest request, std::string subprotocol) {
    beast::get_lowest_layer(ws_).expires_never();
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = config_.handshake_timeout;
    timeouts.idle_timeout = std::chrono::seconds(300);
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& res) {
      res.set(http::field::server, std::string("tauex/") + kVersion);
      if (!subprotocol.empty()) res.set(http::field::sec_websocket_protocol, subprotocol);
    }));
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(request,
                     beast::bind_front_handler(&StreamSession::onAccept, shared_from_this()));
  }

 private:
  void onAccept(beast::error_code ec) {
    if (ec) return;
    std::weak_ptr<StreamSession> weak = shared_from_this();
    queue_ = std::make_shared<ClientQueue>(config_.stream_queue_frames, [weak] {
      if (auto self = weak.lock()) {
        net::post(self->ws_.get_executor(), [self] {
          self->pump();
        });
      }
    });
    hub_->subscribe(queue_);
    read();
  }

  void read() {
    ws_.async_read(buffer_, beast::bind_front_handler(&StreamSession::onRead, shared_from_this()));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec) {
      closed_ = true;
      return;
    }
    buffer_.consume(buffer_.size());
    read();
  }

  void pump() {
    if (writing_ || closed_) return;
    current_ = queue_->pop();
    if (!current_) return;
    writing_ = true;
    ws_.binary(current_->binary);
    // A frame that cannot be written in time (a client that stopped reading) ends the stream.
    write_timer_.expires_after(config_.idle_timeout);
    write_timer_.async_wait([weak = weak_from_this()](beast::error_code ec) {
      auto self = weak.lock();
      if (ec || !self || !self->writing_) return;
      self->closed_ = true;
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
    });
    ws_.async_write(net::buffer(current_->data),
                    beast::bind_front_handler(&StreamSession::onWrite, shared_from_this()));
  }

  void onWrite(beast::error_code ec, std::size_t) {
    writing_ = false;
    write_timer_.cancel();
    current_.reset();
    if (ec) {
      closed_ = true;
      return;
    }
    pump();
  }

  HttpServer::ConnectionSlot slot_;
  websocket::stream<beast::tcp_stream> ws_;
  net::steady_timer write_timer_;
  std::shared_ptr<RunHub> hub_;
  std::unique_ptr<RunHub::ViewerSeat> seat_;  ///< after hub_: given back before the hub goes
  const ServerConfig& config_;
  std::shared_ptr<ClientQueue> queue_;
  beast::flat_buffer buffer_;
  FramePtr current_;
  bool writing_ = false;
  bool closed_ = false;
};

/// One HTTP connection: reads a request (header, then the body with the limit its route
/// allows), hands it to the handler pool, writes the response, and repeats while keep-alive.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, HttpServer& server)
      : slot_(server.connectionCount()),
        stream_(std::move(socket)),
        server_(server),
        config_(server.config()) {
    beast::error_code ec;
    const tcp::endpoint peer = stream_.socket().remote_endpoint(ec);
    if (!ec) peer_ = peer.address().to_string();
  }

  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::readHeader, shared_from_this()));
  }

 private:
  void readHeader() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(config_.max_header));
    // The route's own limit is applied once the header (and so the path) is known: none
    // while the header is read, or Beast would refuse a large Content-Length itself, before
    // the route's limit (and its flag, in the answer) is known. (Not boost::none: Beast 1.74
    // compares a Content-Length with it as an optional, and every length is greater.)
    parser_->body_limit(std::numeric_limits<std::uint64_t>::max());
    method_.clear();
    target_.clear();
    stream_.expires_after(config_.idle_timeout);
    http::async_read_header(stream_, buffer_, *parser_,
                            beast::bind_front_handler(&HttpSession::onHeader, shared_from_this()));
  }

  void onHeader(beast::error_code ec, std::size_t) {
    if (ec) return failRead(ec);
    const auto& req = parser_->get();
    started_ = std::chrono::steady_clock::now();
    method_ = std::string(req.method_string());
    target_ = std::string(req.target());
    if (!server_.hostAllowed(toStd(req[http::field::host]))) {
      return problemAndClose(403, "host_not_allowed",
                             "this server does not answer for host '" +
                                 std::string(req[http::field::host]) + "' (--allowed-hosts)");
    }
    // Scene and robot uploads carry their mesh files: they get the larger limit.
    const std::string route = routePath(toStd(req.target()));
    const bool scene_upload = req.method() == http::verb::post &&
                              (route == "/api/v1/scenes" || route == "/api/v1/robots");
    const std::size_t limit = scene_upload ? config_.max_scene_body : config_.max_body;
    if (parser_->content_length() && *parser_->content_length() > limit) {
      return problemAndClose(413, "payload_too_large",
                             "the request body is over the limit (" + std::to_string(limit) +
                                 " bytes" + (scene_upload ? ", --max-scene-body" : ", --max-body") +
                                 ")");
    }
    parser_->body_limit(limit);
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
  }

  void failRead(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return close();
    if (ec == http::error::body_limit) {
      return problemAndClose(413, "payload_too_large", "the request body is over the limit");
    }
    if (ec == http::error::header_limit) {
      return problemAndClose(431, "header_too_large", "the request header is over the limit");
    }
    if (ec.category() == make_error_code(http::error::bad_target).category()) {
      return problemAndClose(400, "invalid_request", "malformed HTTP request: " + ec.message());
    }
    close();
  }

  void problemAndClose(int status, const std::string& code, const std::string& detail) {
    HttpRequest dummy{http::verb::get, "/", 11};
    HttpResponse res = Api::problemResponse(HttpError(status, code, detail).problem(), dummy);
    res.keep_alive(false);
    linger_ = true;
    write(std::move(res));
  }

  void onRead(beast::error_code ec, std::size_t) {
    if (ec) return failRead(ec);
    HttpRequest req = parser_->release();
    if (websocket::is_upgrade(req)) {
      // Nothing thrown on the upgrade path (a refusal, a damaged stored picture, a database
      // error) may reach the I/O thread: it becomes the problem answer of this request.
      try {
        return upgrade(req);
      } catch (const HttpError& e) {
        return write(Api::problemResponse(e.problem(), req));
      } catch (const std::exception& e) {
        std::cerr << "tauex serve: stream upgrade " << target_ << ": " << e.what() << "\n";
        return problemAndClose(500, "internal_error",
                               "the server failed to open the stream; the log has the details");
      }
    }
    // A status poll answered from memory costs less than the hand-over to the handler pool.
    if (std::optional<HttpResponse> res = server_.api().handleFast(req)) {
      return write(std::move(*res));
    }
    auto self = shared_from_this();
    net::post(server_.handlers(), [self, req = std::move(req)]() mutable {
      // handleAsync maps every error to a response; anything else (out of memory) is logged
      // here instead of ending the request thread, and the idle timeout closes the connection.
      try {
        self->server_.api().handleAsync(std::move(req), [self](HttpResponse res) {
          net::post(self->stream_.get_executor(), [self, res = std::move(res)]() mutable {
            self->write(std::move(res));
          });
        });
      } catch (const std::exception& e) {
        std::cerr << "tauex serve: request thread: " << e.what() << "\n";
      }
    });
  }

  // Opens the stream of /api/v1/runs/{id}/stream. \throws HttpError when it is refused.
  void upgrade(HttpRequest& req) {
    Api& api = server_.api();
    std::string path;
    std::map<std::string, std::string> query;
    parseTarget(toStd(req.target()), path, query);
    const std::string prefix = "/api/v1/runs/";
    const std::string suffix = "/stream";
    if (path.size() <= prefix.size() + suffix.size() || path.rfind(prefix, 0) != 0 ||
        path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0) {
      throw HttpError(404, "not_found", "WebSocket streams live at /api/v1/runs/{id}/stream");
    }
    const std::string id = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
    if (id.find('/') != std::string::npos)
      throw HttpError(404, "not_found", "no stream at " + path);
    const std::string origin(req[http::field::origin]);
    const std::string host(req[http::field::host]);
    if (!originAllowed(origin, host, config_.allowed_origins)) {
      throw HttpError(403, "forbidden_origin", "streams cannot be opened from origin " + origin);
    }
    std::string echo;
    const std::string protocols(req[http::field::sec_websocket_protocol]);
    if (api.tokenRequired() && !api.authorized(req) &&
        !api.authorizedSubprotocol(protocols, echo)) {
      throw HttpError(401, "unauthorized",
                      "streams need the token: 'Authorization: Bearer <token>' or the "
                      "subprotocols 'bearer, <token>'");
    }
    std::shared_ptr<RunHub> hub = api.runs().hub(id);
    std::unique_ptr<RunHub::ViewerSeat> seat = hub->takeSeat(config_.max_viewers);
    if (seat == nullptr) {
      throw HttpError(429, "too_many_viewers",
                      "run '" + id + "' has " + std::to_string(config_.max_viewers) +
                          " viewers, as many as it takes (--max-viewers); retry later")
          .withHeader("Retry-After", "5");
    }
    server_.accessLog().write(peer_, method_, target_, 101, 0,
                              std::chrono::steady_clock::now() - started_);
    std::make_shared<StreamSession>(stream_.release_socket(), std::move(hub), std::move(seat),
                                    server_)
        ->start(std::move(req), echo);
  }

  void write(HttpResponse res) {
    response_ = std::make_shared<HttpResponse>(std::move(res));
    stream_.expires_after(config_.idle_timeout);
    http::async_write(stream_, *response_,
                      beast::bind_front_handler(&HttpSession::onWrite, shared_from_this(),
                                                response_->need_eof()));
  }

  void onWrite(bool close_after, beast::error_code ec, std::size_t) {
    server_.accessLog().write(peer_, method_, target_, response_->result_int(),
                              response_->body().size(),
                              std::chrono::steady_clock::now() - started_);
    if (ec) return;
    if (close_after) return close();
    response_.reset();
    readHeader();
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    if (linger_) {
      // One deadline for all of the draining, however the client paces its bytes.
      stream_.expires_after(config_.drain_timeout);
      drain();
    }
  }

  // After refusing a request early (body or header over the limit) the client may still be
  // sending; reading and discarding the rest (bounded in bytes and in time, --drain-timeout
  // in all) lets it read the response instead of seeing a reset connection.
  void drain() {
    if (drained_ > 2 * config_.max_scene_body) return;
    stream_.async_read_some(net::buffer(scratch_),
                            [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                              self->drained_ += n;
                              if (!ec) self->drain();
                            });
  }

  HttpServer::ConnectionSlot slot_;
  beast::tcp_stream stream_;
  HttpServer& server_;
  const ServerConfig& config_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<HttpResponse> response_;
  bool linger_ = false;
  std::size_t drained_ = 0;
  std::array<char, 16384> scratch_{};
  std::string peer_;    ///< remote address, for the access log
  std::string method_;  ///< of the request being answered, for the access log
  std::string target_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

// Runs `ioc` until it is stopped or out of work. A handler that throws ends run(); the thread
// logs it and serves on.
void runLogged(net::io_context& ioc, const char* thread) {
  for (;;) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "tauex serve: " << thread << ": " << e.what() << "\n";
    } catch (...) {
      std::cerr << "tauex serve: " << thread << ": unknown exception\n";
    }
  }
}

}  // namespace

HttpServer::HttpServer(ServerConfig config, Api& api)
    : config_(std::move(config)),
      api_(api),
      access_log_(config_.access_log),
      ioc_(static_cast<int>(std::max<std::size_t>(1, config_.io_threads))),
      handlers_(static_cast<int>(std::max<std::size_t>(1, config_.io_threads))),
      handlers_work_(handlers_.get_executor()),
      acceptor_(net::make_strand(ioc_)),
      accept_timer_(acceptor_.get_executor()) {
  if (config_.allowed_hosts.empty()) {
    // None given: the loopback names, for a loopback address only.
    beast::error_code ec;
    const net::ip::address address = net::ip::make_address(config_.bind, ec);
    TAUEX_CHECK(!ec && address.is_loopback(), ErrorCode::kInvalidArgument, "--allowed-hosts",
                "is required when binding to " + config_.bind +
                    ": the host names clients use to reach the server (e.g. "
                    "--allowed-hosts lab.example.org,10.0.0.5), or '*' for any");
    config_.allowed_hosts = {"localhost", "127.0.0.1", "::1", hostName(config_.bind)};
  }
  for (auto& h : config_.allowed_hosts) h = h == "*" ? h : hostName(h);
  // Descriptors: the soft limit raised to the hard one, and connections kept below it with
  // room for the database, run files and the listening socket.
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    rlimit raised = limit;
    raised.rlim_cur = limit.rlim_max;
    if (::setrlimit(RLIMIT_NOFILE, &raised) == 0) limit = raised;
  }
  constexpr std::size_t kReservedDescriptors = 64;
  max_connections_ = std::max<std::size_t>(1, config_.max_connections);
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur > kReservedDescriptors + 1) {
    max_connections_ =
        std::min<std::size_t>(max_connections_, limit.rlim_cur - kReservedDescriptors);
  }
}

bool HttpServer::hostAllowed(std::string_view host) const {
  const auto& hosts = config_.allowed_hosts;
  return host.empty() || std::find(hosts.begin(), hosts.end(), "*") != hosts.end() ||
         std::find(hosts.begin(), hosts.end(), hostName(host)) != hosts.end();
}

HttpServer::~HttpServer() {
  stop();
}

std::uint16_t HttpServer::start() {
  beast::error_code ec;
  const net::ip::address address = net::ip::make_address(config_.bind, ec);
  TAUEX_CHECK(!ec, ErrorCode::kInvalidArgument, "--bind",
              "'" + config_.bind + "' is not an IP address");
  const tcp::endpoint endpoint{address, config_.port};
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(net::socket_base::max_listen_connections, ec);
  TAUEX_CHECK(!ec, ErrorCode::kInvalidArgument, "--port",
              "cannot listen on " + config_.bind + ":" + std::to_string(config_.port) + ": " +
                  ec.message());
  const std::uint16_t port = acceptor_.local_endpoint().port();
  accept();
  io_threads_.start("tauex-io", std::max<std::size_t>(1, config_.io_threads), [this](std::size_t) {
    runLogged(ioc_, "I/O thread");
  });
  handler_threads_.start("tauex-handler", std::max<std::size_t>(1, config_.io_threads),
                         [this](std::size_t) {
                           runLogged(handlers_, "request thread");
                         });
  return port;
}

void HttpServer::accept() {
  acceptor_.async_accept(net::make_strand(ioc_), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
      if (ec == net::error::no_descriptors || ec.value() == ENFILE || ec == net::error::no_memory ||
          ec == net::error::no_buffer_space) {
        // Out of descriptors: accepting again at once would spin; the pending connections
        // wait in the backlog until some close.
        accept_timer_.expires_after(std::chrono::milliseconds(50));
        return accept_timer_.async_wait([this](beast::error_code timer_ec) {
          if (!timer_ec && acceptor_.is_open()) accept();
        });
      }
    } else if (connections_.load() >= max_connections_) {
      beast::error_code ignored;
      socket.non_blocking(true, ignored);
      socket.write_some(net::buffer(kBusyResponse.data(), kBusyResponse.size()), ignored);
      socket.shutdown(tcp::socket::shutdown_both, ignored);
      socket.close(ignored);
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this)->run();
    }
    accept();
  });
}

void HttpServer::stop() {
  if (stopped_.exchange(true)) return;
  net::post(acceptor_.get_executor(), [this] {
    beast::error_code ec;
    acceptor_.close(ec);
    accept_timer_.cancel();
  });
  // Plans answer from their own workers through the I/O threads: finish them first.
  api_.stopPlans();
  handlers_work_.reset();
  handler_threads_.join();
  ioc_.stop();
  io_threads_.join();
}

int HttpServer::waitForSignal() {
  net::io_context ioc;
  net::signal_set signals(ioc, SIGINT, SIGTERM);
  int received = 0;
  signals.async_wait([&](const beast::error_code&, int sig) {
    received = sig;
  });
  ioc.run();
  return received;
}

}  // namespace tauex::server
