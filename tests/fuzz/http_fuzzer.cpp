// libFuzzer target: request routing and HTTP request handling. One input is the raw bytes of
// an HTTP/1.1 request; Beast parses it with the server's header and body limits, and a parsed
// request goes to Api::handle (the router, the handlers and the problem mapping) of a real
// server stack (SQLite store in a temp data dir, the built-in scenes, the job pool) without
// sockets. WebSocket upgrades go through the checks the connection layer makes before it
// accepts one. Handle must never throw and never answer 500 (bad input gets a 4xx), every
// error must be a problem+json document whose status matches, and Content-Length must match
// the body. Runs it creates are canceled at once so that the next input finds a free slot.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <nlohmann/json.hpp>

#include "api/api.hpp"
#include "http/problem.hpp"
#include "http/router.hpp"
#include "jobs/run_manager.hpp"
#include "library/scene_library.hpp"
#include "net/http_server.hpp"
#include "storage/store.hpp"
#include "tauex/runs/run.hpp"

namespace {

namespace fs = std::filesystem;
namespace http = boost::beast::http;
using namespace tauex::server;

struct Fixture {
  std::string data_dir;
  std::unique_ptr<Store> store;
  std::unique_ptr<SceneLibrary> library;
  std::unique_ptr<RunManager> runs;
  std::unique_ptr<Api> open;     ///< no token
  std::unique_ptr<Api> guarded;  ///< --token fuzz-token
  std::vector<std::string> origins{"http://127.0.0.1:5173"};

  Fixture() {
    data_dir =
        (fs::temp_directory_path() / ("tauex-fuzz-http-" + std::to_string(::getpid()))).string();
    fs::remove_all(data_dir);
    store = std::make_unique<Store>(data_dir);
    store->runs().recover();
    library = std::make_unique<SceneLibrary>(TAUEX_SOURCE_DIR "/scenes", *store);
    runs = std::make_unique<RunManager>(*store, *library, runs::runAlgorithms(), 1);
    ApiConfig config;
    config.web_dir = TAUEX_SOURCE_DIR "/web/dist";
    config.openapi_file = TAUEX_SOURCE_DIR "/api/openapi.yaml";
    config.build_type = "fuzz";
    open = std::make_unique<Api>(config, *library, *runs);
    config.token = "fuzz-token";
    guarded = std::make_unique<Api>(config, *library, *runs);
  }
  ~Fixture() {
    guarded.reset();
    open.reset();
    runs.reset();
    library.reset();
    store.reset();
    std::error_code ec;
    fs::remove_all(data_dir, ec);
  }
};

[[noreturn]] void fail(const std::string& what, const HttpRequest& req, const HttpResponse& res) {
  std::cerr << "fuzz_http: " << what << "\nrequest:\n" << req << "\nresponse:\n" << res << "\n";
  std::abort();
}

void checkResponse(const HttpRequest& req, const HttpResponse& res) {
  const int status = static_cast<int>(res.result_int());
  if (status < 200 || status > 599) fail("status out of range", req, res);
  if (status == 500) fail("bad input answered with 500 instead of a 4xx", req, res);
  if (req.method() != http::verb::head) {
    const auto length = res.find(http::field::content_length);
    if (status != 204 && (length == res.end() ||
                          std::string(length->value()) != std::to_string(res.body().size()))) {
      fail("Content-Length does not match the body", req, res);
    }
  }
  if (status < 400) return;
  if (toStd(res[http::field::content_type]) != "application/problem+json") {
    fail("an error without application/problem+json", req, res);
  }
  if (req.method() == http::verb::head) return;
  const nlohmann::json problem = nlohmann::json::parse(res.body(), nullptr, false);
  if (!problem.is_object() || !problem.contains("code") || !problem["code"].is_string() ||
      problem["code"].get<std::string>().empty() || problem.value("status", 0) != status) {
    fail("a malformed problem document", req, res);
  }
}

/// What the connection layer checks before it accepts an upgrade (net/http_server.cpp).
void upgradeChecks(const Fixture& f, const HttpRequest& req) {
  std::string path;
  std::map<std::string, std::string> query;
  try {
    parseTarget(toStd(req.target()), path, query);
  } catch (const HttpError& e) {
    if (e.problem().status != 400) std::abort();
  }
  originAllowed(std::string(req[http::field::origin]), std::string(req[http::field::host]),
                f.origins);
  std::string echo;
  const std::string protocols(req[http::field::sec_websocket_protocol]);
  if (f.guarded->authorizedSubprotocol(protocols, echo) && echo != "bearer") std::abort();
}

void cancelCreated(Fixture& f, const HttpResponse& res) {
  if (res.result() != http::status::accepted) return;
  const std::string location(res[http::field::location]);
  const std::string prefix = "/api/v1/runs/";
  if (location.rfind(prefix, 0) != 0) return;
  try {
    f.runs->cancel(location.substr(prefix.size()));
  } catch (const HttpError&) {
    // Finished already.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Fixture fixture;
  http::request_parser<http::string_body> parser;
  parser.header_limit(8192);
  parser.body_limit(1u << 20);
  parser.eager(true);
  boost::beast::error_code ec;
  boost::asio::const_buffer rest(data, size);
  while (rest.size() > 0 && !parser.is_done()) {
    const std::size_t used = parser.put(rest, ec);
    if (ec == http::error::need_more) {
      ec = {};
      break;
    }
    if (ec || used == 0) break;
    rest += used;
  }
  if (!ec && !parser.is_done() && parser.got_some()) parser.put_eof(ec);
  if (ec || !parser.is_done()) return 0;
  HttpRequest req = parser.release();

  if (boost::beast::websocket::is_upgrade(req)) upgradeChecks(fixture, req);
  fixture.guarded->authorized(req);
  const bool reading = req.method() == http::verb::get || req.method() == http::verb::head;
  HttpResponse res = fixture.open->handle(req);
  checkResponse(req, res);
  cancelCreated(fixture, res);
  if (reading) {
    HttpResponse guarded = fixture.guarded->handle(req);
    checkResponse(req, guarded);
  }
  return 0;
}
