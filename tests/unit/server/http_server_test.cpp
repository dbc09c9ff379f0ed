#include "net/http_server.hpp"

#include <thread>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>

#include "api/plan_request.hpp"
#include "stream/stream_encoder.hpp"
#include "tauex/io/json_reader.hpp"
#include "temp_dir.hpp"
#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

/// A run for testing the runs machinery without an engine algorithm: `steps` scans of one new
/// voxel each (with energy and a joint sample), stopping early when canceled.
struct ScriptedExecutor {
  runs::RunOutcome operator()(const session::RunSetup& setup, EventSink& sink,
                              const CancelToken* cancel, const std::string&) const {
    const long long steps = setup.request.params.getInt("steps");
    const long long delay_ms = setup.request.params.getInt("step_delay_ms");
    runs::RunOutcome outcome;
    double energy = 0.0;
    for (long long k = 0; k < steps; ++k) {
      if (cancel->canceled()) {
        outcome.status = RunStatus::kCanceled;
        outcome.finished.reason = StopReason::kCanceled;
        return outcome;
      }
      ScanApplied scan;
      scan.step = static_cast<int>(k);
      scan.t = 0.1 * static_cast<double>(k);
      VoxelChange v;
      v.key[0] = static_cast<std::uint16_t>(k);
      v.state = VoxelState::kFree;
      scan.changes.push_back(v);
      scan.volumes.explored = 0.01 * static_cast<double>(k + 1);
      sink.onEvent(scan);
      RobotMoved moved;
      moved.step = scan.step;
      moved.t = {scan.t};
      moved.q = {VecX::Constant(6, 0.01 * static_cast<double>(k))};
      sink.onEvent(moved);
      energy += 1.0;
      sink.onEvent(EnergySpent{scan.step, scan.t, energy});
      if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    }
    outcome.finished.reason = StopReason::kCompleted;
    outcome.finished.steps = static_cast<int>(steps);
    outcome.finished.energy = energy;
    sink.onEvent(outcome.finished);
    outcome.status = RunStatus::kSucceeded;
    return outcome;
  }
};

std::vector<AlgorithmInfo> scriptedAlgorithms() {
  return {{"scripted",
           "exploration",
           "scripted",
           "test run: one voxel per step",
           {ParamSpec::integer("steps", 5, 0, 1000000, "number of steps"),
            ParamSpec::integer("step_delay_ms", 0, 0, 1000, "pause after each step", "ms")}}};
}

/// A server on a free loopback port with a temporary data directory.
class ServerFixture : public ::testing::Test {
 protected:
  void SetUp() override { start(""); }
  void TearDown() override { stop(); }

  void start(const std::string& token) {
    store_ = std::make_unique<Store>(dir_.str());
    library_ = std::make_unique<SceneLibrary>(tauex::testing::scenesDir(), *store_);
    runs_ = std::make_unique<RunManager>(*store_, *library_, scriptedAlgorithms(), 2,
                                         std::vector<int>{}, ScriptedExecutor{});
    ApiConfig api_config;
    api_config.token = token;
    api_config.web_dir = (dir_.path() / "no-web").string();
    api_config.openapi_file = defaultOpenapiFile();
    api_config.build_type = "test";
    api_ = std::make_unique<Api>(api_config, *library_, *runs_);
    ServerConfig config;
    config.bind = "127.0.0.1";
    config.port = 0;
    config.max_body = 64 * 1024;
    config.max_scene_body = 256 * 1024;
    config.max_header = 2048;
    server_ = std::make_unique<HttpServer>(config, *api_);
    port_ = server_->start();
  }

  void stop() {
    if (runs_) runs_->shutdown();
    server_.reset();
    api_.reset();
    runs_.reset();
    library_.reset();
    store_.reset();
  }

  tcp::socket connect() {
    tcp::socket socket(ioc_);
    socket.connect({net::ip::make_address("127.0.0.1"), port_});
    return socket;
  }

  http::response<http::string_body> request(http::verb method, const std::string& target,
                                            const std::string& body = "",
                                            const std::string& token = "") {
    tcp::socket socket = connect();
    return exchange(socket, method, target, body, token);
  }

  http::response<http::string_body> exchange(tcp::socket& socket, http::verb method,
                                             const std::string& target,
                                             const std::string& body = "",
                                             const std::string& token = "") {
    http::request<http::string_body> req{method, target, 11};
    req.set(http::field::host, "127.0.0.1");
    // A body-less POST says it is not a simple cross-site request, as a script would.
    if (method == http::verb::post && body.empty()) req.set("X-Requested-With", "test");
    if (!body.empty()) {
      req.set(http::field::content_type, "application/json");
      req.body() = body;
    }
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    req.prepare_payload();
    http::write(socket, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(64u << 20);
    http::read(socket, buffer, parser);
    return parser.release();
  }

  /// A WebSocket upgrade request sent as plain HTTP, to see how the server refuses it.
  http::response<http::string_body> upgrade(
      const std::string& target, const std::vector<std::pair<std::string, std::string>>& headers) {
    tcp::socket socket = connect();
    http::request<http::string_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    req.set(http::field::sec_websocket_version, "13");
    for (const auto& [name, value] : headers) req.set(name, value);
    http::write(socket, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(socket, buffer, res);
    return res;
  }

  static nlohmann::json json(const http::response<http::string_body>& res) {
    return nlohmann::json::parse(res.body());
  }

  static void expectProblem(const http::response<http::string_body>& res, int status,
                            const std::string& code) {
    EXPECT_EQ(res.result_int(), status) << res.body();
    EXPECT_EQ(res[http::field::content_type], "application/problem+json");
    const nlohmann::json j = json(res);
    EXPECT_EQ(j.at("status"), status);
    EXPECT_EQ(j.at("code"), code) << res.body();
    EXPECT_TRUE(j.contains("type") && j.contains("title") && j.contains("detail"));
  }

  /// Polls a run until its status is terminal (bounded by an iteration count).
  nlohmann::json waitForEnd(const std::string& id) {
    nlohmann::json run;
    for (int i = 0; i < 4000; ++i) {
      run = json(request(http::verb::get, "/api/v1/runs/" + id));
      if (isTerminal(parseRunStatus(run.at("status").get<std::string>()).value())) return run;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ADD_FAILURE() << "run " << id << " did not end: " << run.dump();
    return run;
  }

  std::string startRun(long long steps, long long delay_ms) {
    const nlohmann::json body = {{"kind", "exploration"},
                                 {"scene", "E1"},
                                 {"algorithm", "scripted"},
                                 {"params", {{"steps", steps}, {"step_delay_ms", delay_ms}}},
                                 {"seed", 3}};
    const auto res = request(http::verb::post, "/api/v1/runs", body.dump());
    EXPECT_EQ(res.result_int(), 202) << res.body();
    const std::string id = json(res).at("id");
    EXPECT_EQ(res[http::field::location], "/api/v1/runs/" + id);
    return id;
  }

  tauex::testing::TempDir dir_;
  net::io_context ioc_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<SceneLibrary> library_;
  std::unique_ptr<RunManager> runs_;
  std::unique_ptr<Api> api_;
  std::unique_ptr<HttpServer> server_;
  std::uint16_t port_ = 0;
};

TEST_F(ServerFixture, HealthOverKeepAlive) {
  tcp::socket socket = connect();
  for (int i = 0; i < 3; ++i) {
    const auto res = exchange(socket, http::verb::get, "/api/v1/health");
    EXPECT_EQ(res.result_int(), 200);
    EXPECT_EQ(res[http::field::content_type], "application/json");
    EXPECT_TRUE(res.keep_alive());
    const nlohmann::json j = json(res);
    EXPECT_EQ(j.at("status"), "ok");
    EXPECT_TRUE(j.at("version").is_string());
    EXPECT_GE(j.at("uptime_s").get<double>(), 0.0);
  }
}

TEST_F(ServerFixture, RoutingErrorsAreProblems) {
  expectProblem(request(http::verb::get, "/api/v1/nothing"), 404, "not_found");
  const auto res = request(http::verb::put, "/api/v1/health");
  expectProblem(res, 405, "method_not_allowed");
  EXPECT_EQ(res[http::field::allow], "GET");
  expectProblem(request(http::verb::get, "/api/v1/robots/nobot"), 404, "unknown_robot");
  expectProblem(request(http::verb::get, "/api/v1/scenes/nothing"), 404, "unknown_scene");
  expectProblem(request(http::verb::get, "/api/v1/runs/0000"), 404, "run_not_found");
  expectProblem(request(http::verb::get, "/api/v1/runs?limit=0"), 400, "invalid_request");
  expectProblem(request(http::verb::post, "/api/v1/runs", "{not json"), 400, "parse_error");
}

TEST_F(ServerFixture, BodyAndHeaderLimits) {
  const std::string big(70 * 1024, ' ');
  expectProblem(request(http::verb::post, "/api/v1/runs", "{" + big + "}"), 413,
                "payload_too_large");
  tcp::socket socket = connect();
  http::request<http::string_body> req{http::verb::get, "/api/v1/health", 11};
  req.set(http::field::host, "127.0.0.1");
  req.set("X-Padding", std::string(4096, 'a'));
  http::write(socket, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(socket, buffer, res);
  expectProblem(res, 431, "header_too_large");
}

// A Content-Length over every limit is refused from the header, by the route's own limit,
// whose flag the answer names (before, Beast refused it itself with no flag named).
TEST_F(ServerFixture, ContentLengthOverEveryLimitIsRefusedByTheRoutesLimit) {
  for (const auto& [target, flag] :
       {std::pair<std::string, std::string>{"/api/v1/runs", "--max-body"},
        {"/api/v1/scenes", "--max-scene-body"},
        {"//api/v1/%73cenes/", "--max-scene-body"}}) {
    tcp::socket socket = connect();
    const std::string head =
        "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" +
        "Content-Type: application/json\r\nContent-Length: " + std::to_string(1u << 30) +
        "\r\n\r\n";
    net::write(socket, net::buffer(head));
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(socket, buffer, res);
    expectProblem(res, 413, "payload_too_large");
    EXPECT_NE(json(res).at("detail").get<std::string>().find(flag), std::string::npos)
        << target << ": " << res.body();
  }
}

TEST_F(ServerFixture, StaticFilesCannotEscape) {
  EXPECT_EQ(request(http::verb::get, "/").result_int(), 200);
  expectProblem(request(http::verb::get, "/%2e%2e/%2e%2e/etc/passwd"), 404, "not_found");
  expectProblem(request(http::verb::get, "/..%2f..%2fetc%2fpasswd"), 404, "not_found");
}

TEST_F(ServerFixture, RobotsScenesAndUploads) {
  const nlohmann::json robots = json(request(http::verb::get, "/api/v1/robots"));
  ASSERT_FALSE(robots.at("robots").empty());
  EXPECT_EQ(json(request(http::verb::get, "/api/v1/robots/arm6")).at("id"), "arm6");
  const nlohmann::json scene = json(request(http::verb::get, "/api/v1/scenes/four_spheres"));
  EXPECT_GT(scene.at("volumes").at("free_m3").get<double>(), 0.0);
  EXPECT_TRUE(scene.at("builtin").get<bool>());

  const std::string valid =
      io::readTextFile(std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid/scene_table_top.json");
  const auto created = request(http::verb::post, "/api/v1/scenes", valid);
  ASSERT_EQ(created.result_int(), 201) << created.body();
  const std::string id = json(created).at("id");
  EXPECT_EQ(created[http::field::location], "/api/v1/scenes/" + id);
  expectProblem(request(http::verb::post, "/api/v1/scenes", valid), 409, "scene_exists");
  nlohmann::json clash = nlohmann::json::parse(valid);
  clash["id"] = "E1";
  expectProblem(request(http::verb::post, "/api/v1/scenes", clash.dump()), 409, "scene_exists");
  // Validation comes before the id check: this example reuses the id just stored.
  const std::string bad = io::readTextFile(std::string(TAUEX_SOURCE_DIR) +
                                           "/api/examples/invalid/scene_negative_radius.json");
  const auto rejected = request(http::verb::post, "/api/v1/scenes", bad);
  expectProblem(rejected, 422, "invalid_scene");
  EXPECT_EQ(json(rejected).at("errors")[0].at("path"), "obstacles[2].radius");

  // Uploaded scenes survive a restart.
  stop();
  start("");
  EXPECT_EQ(request(http::verb::get, "/api/v1/scenes/" + id).result_int(), 200);
}

TEST_F(ServerFixture, RunLifecycleTraceAndStream) {
  const nlohmann::json algorithms = json(request(http::verb::get, "/api/v1/algorithms"));
  ASSERT_EQ(algorithms.at("algorithms").size(), 1u);
  EXPECT_EQ(algorithms.at("algorithms")[0].at("params")[0].at("name"), "steps");

  const auto unknown = request(http::verb::post, "/api/v1/runs",
                               R"({"kind": "exploration", "scene": "E1", "algorithm": "rf"})");
  expectProblem(unknown, 400, "unknown_algorithm");
  EXPECT_NE(json(unknown).at("detail").get<std::string>().find("scripted"), std::string::npos);
  expectProblem(request(http::verb::post, "/api/v1/runs",
                        R"({"kind": "exploration", "scene": "E1", "algorithm": "scripted",
                            "params": {"steps": -1}})"),
                422, "invalid_parameter");

  const std::string id = startRun(5, 0);
  const nlohmann::json run = waitForEnd(id);
  EXPECT_EQ(run.at("status"), "succeeded");
  EXPECT_EQ(run.at("metrics").at("steps"), 5);
  const nlohmann::json trace = json(request(http::verb::get, "/api/v1/runs/" + id + "/trace"));
  ASSERT_EQ(trace.at("samples").size(), 5u);
  EXPECT_DOUBLE_EQ(trace.at("samples")[4].at("energy").get<double>(), 4.0);
  EXPECT_EQ(
      json(request(http::verb::get, "/api/v1/runs/" + id + "/trajectory")).at("samples").size(),
      5u);
  const nlohmann::json voxels =
      json(request(http::verb::get, "/api/v1/runs/" + id + "/map?format=voxels"));
  EXPECT_EQ(voxels.at("voxels").size(), 5u);
  expectProblem(request(http::verb::get, "/api/v1/runs/" + id + "/map?format=bt"), 404,
                "map_not_available");

  // A viewer of the finished run gets hello and a snapshot with every voxel.
  websocket::stream<tcp::socket> ws(connect());
  ws.handshake("127.0.0.1", "/api/v1/runs/" + id + "/stream");
  beast::flat_buffer buffer;
  ws.read(buffer);
  const nlohmann::json hello = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  EXPECT_EQ(hello.at("type"), "hello");
  EXPECT_EQ(hello.at("run_id"), id);
  buffer.clear();
  ws.read(buffer);
  const nlohmann::json snapshot = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
  EXPECT_EQ(snapshot.at("type"), "snapshot");
  EXPECT_EQ(snapshot.at("status"), "succeeded");
  buffer.clear();
  ws.read(buffer);
  EXPECT_TRUE(ws.got_binary());
  const VoxelFrame frame = decodeVoxelFrame(beast::buffers_to_string(buffer.data()));
  EXPECT_EQ(frame.kind, FrameKind::kVoxelSnapshot);
  EXPECT_EQ(frame.voxels.size(), 5u);
  ws.close(websocket::close_code::normal);

  const auto listed = json(request(http::verb::get, "/api/v1/runs?status=succeeded&limit=1"));
  EXPECT_EQ(listed.at("runs")[0].at("id"), id);
  EXPECT_EQ(request(http::verb::delete_, "/api/v1/runs/" + id).result_int(), 204);
  expectProblem(request(http::verb::get, "/api/v1/runs/" + id), 404, "run_not_found");
}

TEST_F(ServerFixture, CancelAndConcurrencyLimit) {
  const std::string a = startRun(1000000, 1);
  const std::string b = startRun(1000000, 1);
  const auto third = request(http::verb::post, "/api/v1/runs",
                             R"({"kind": "exploration", "scene": "E1", "algorithm": "scripted"})");
  expectProblem(third, 429, "too_many_runs");
  EXPECT_EQ(third[http::field::retry_after], "5");
  expectProblem(request(http::verb::delete_, "/api/v1/runs/" + a), 409, "run_active");
  EXPECT_EQ(request(http::verb::post, "/api/v1/runs/" + a + "/cancel").result_int(), 202);
  EXPECT_EQ(request(http::verb::post, "/api/v1/runs/" + b + "/cancel").result_int(), 202);
  EXPECT_EQ(waitForEnd(a).at("status"), "canceled");
  EXPECT_EQ(waitForEnd(b).at("status"), "canceled");
  expectProblem(request(http::verb::post, "/api/v1/runs/" + a + "/cancel"), 409, "run_finished");
}

TEST_F(ServerFixture, SimplePostsAndForeignHostsAreRefused) {
  tcp::socket socket = connect();
  http::request<http::string_body> req{http::verb::post, "/api/v1/runs/0123/cancel", 11};
  req.set(http::field::host, "127.0.0.1");
  req.set(http::field::content_type, "text/plain");
  req.prepare_payload();
  http::write(socket, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(socket, buffer, res);
  expectProblem(res, 415, "unsupported_media_type");

  tcp::socket other = connect();
  http::request<http::string_body> rebound{http::verb::get, "/api/v1/health", 11};
  rebound.set(http::field::host, "evil.test:80");
  http::write(other, rebound);
  http::response<http::string_body> refused;
  beast::flat_buffer buffer2;
  http::read(other, buffer2, refused);
  expectProblem(refused, 403, "host_not_allowed");
}

TEST_F(ServerFixture, EverySpellingOfARouteIsTheSameRoute) {
  for (const std::string target : {"/api/v1/health/", "//api/v1//health", "/api/v1/./health",
                                   "/api/v1/%68ealth", "/api/v1/x/../health"}) {
    EXPECT_EQ(request(http::verb::get, target).result_int(), 200) << target;
  }
}

TEST_F(ServerFixture, StreamChecksOrigin) {
  const std::string id = startRun(1, 0);
  waitForEnd(id);
  const std::string target = "/api/v1/runs/" + id + "/stream";
  expectProblem(upgrade(target, {{"Origin", "http://evil.example"}}), 403, "forbidden_origin");
  EXPECT_EQ(upgrade(target, {{"Origin", "http://127.0.0.1"}}).result_int(), 101);
  expectProblem(upgrade("/api/v1/runs/nope/stream", {}), 404, "run_not_found");
  expectProblem(upgrade("/api/v1/health", {}), 404, "not_found");
}

TEST_F(ServerFixture, PathsThatDecodeToInvalidUtf8GetProblems) {
  // A problem detail quoting such a path made the JSON serialiser throw out of the error
  // mapping: one GET ended the server.
  const auto run = request(http::verb::get, "/api/v1/runs/%ff%fe");
  expectProblem(run, 404, "run_not_found");
  EXPECT_NE(json(run).at("detail").get<std::string>().find("\xEF\xBF\xBD"), std::string::npos);
  expectProblem(request(http::verb::get, "/api/v1/%c3%28"), 404, "not_found");
  expectProblem(request(http::verb::get, "/api/v1/scenes/%80"), 404, "unknown_scene");
  expectProblem(request(http::verb::delete_, "/api/v1/runs/%ff"), 404, "run_not_found");
  expectProblem(upgrade("/api/v1/runs/%ff/stream", {}), 404, "run_not_found");
  EXPECT_EQ(request(http::verb::get, "/api/v1/health").result_int(), 200);
}

TEST_F(ServerFixture, UploadedMeshesCannotNameFilesOutsideTheUpload) {
  const std::string examples = std::string(TAUEX_SOURCE_DIR) + "/api/examples/valid/";
  nlohmann::json scene = nlohmann::json::parse(io::readTextFile(examples + "scene_mesh.json"));
  const std::string tetra = io::readTextFile(examples + "meshes/tetra.off");
  for (const std::string& file : {examples + "meshes/tetra.off", std::string("../tetra.off"),
                                  std::string("meshes/../../tetra.off")}) {
    scene["obstacles"][0]["file"] = file;
    const auto res = request(http::verb::post, "/api/v1/scenes", scene.dump());
    expectProblem(res, 422, "invalid_scene");
    EXPECT_EQ(json(res).at("errors")[0].at("path"), "obstacles[0].file") << file;
  }
  // The same mesh sent with the upload is accepted.
  scene["obstacles"][0]["file"] = "meshes/tetra.off";
  const nlohmann::json upload = {{"scene", scene}, {"files", {{"meshes/tetra.off", tetra}}}};
  const auto ok = request(http::verb::post, "/api/v1/scenes", upload.dump());
  EXPECT_EQ(ok.result_int(), 201) << ok.body();
}

TEST_F(ServerFixture, PlansAnswerWithTheEngineResult) {
  const std::string body = R"({"scene": "four_spheres", "cost": "ed", "iterations": 120,
                               "seed": 2})";
  const auto res = request(http::verb::post, "/api/v1/plans", body);
  ASSERT_EQ(res.result_int(), 200) << res.body();
  EXPECT_EQ(res[http::field::content_type], "application/json");
  const nlohmann::json plan = json(res);
  // The same query computed here, without the server, gives the same answer.
  const MotionPlanQuery query = planQueryFromJson(nlohmann::json::parse(body), *library_, 20000);
  const nlohmann::json direct = motionPlanJson(query, planMotion(query));
  EXPECT_EQ(plan.at("found"), direct.at("found"));
  EXPECT_EQ(plan.at("path"), direct.at("path"));
  EXPECT_EQ(plan.at("start"), direct.at("start"));
  EXPECT_EQ(plan.at("ed"), direct.at("ed"));
  EXPECT_EQ(plan.at("iterations"), 120);

  const auto capped = request(http::verb::post, "/api/v1/plans",
                              R"({"scene": "four_spheres", "iterations": 20001})");
  expectProblem(capped, 422, "invalid_parameter");
  EXPECT_EQ(json(capped).at("errors")[0].at("path"), "iterations");
  const auto wrong =
      request(http::verb::post, "/api/v1/plans", R"({"scene": "four_spheres", "start": [0, 0]})");
  expectProblem(wrong, 422, "invalid_scenario");
  EXPECT_EQ(json(wrong).at("errors")[0].at("path"), "start");
  expectProblem(request(http::verb::post, "/api/v1/plans", "{\"scene\": "), 400, "parse_error");
  expectProblem(request(http::verb::post, "/api/v1/plans", R"({"scene": "nowhere"})"), 404,
                "unknown_scene");
  expectProblem(request(http::verb::get, "/api/v1/plans"), 405, "method_not_allowed");
}

TEST_F(ServerFixture, StatusPollsFromMemoryEqualTheGeneralRoute) {
  const std::string id = startRun(3, 0);
  waitForEnd(id);
  const std::string target = "/api/v1/runs/" + id;
  ASSERT_NE(store_->runs().cached(id), nullptr);
  for (const http::verb method : {http::verb::get, http::verb::head}) {
    HttpRequest req{method, target, 11};
    const std::optional<HttpResponse> fast = api_->handleFast(req);
    ASSERT_TRUE(fast.has_value());
    const HttpResponse general = api_->handle(req);
    EXPECT_EQ(fast->result_int(), 200);
    EXPECT_EQ(fast->result_int(), general.result_int());
    EXPECT_EQ(fast->body(), general.body());
    EXPECT_EQ((*fast)[http::field::content_type], general[http::field::content_type]);
    EXPECT_EQ((*fast)[http::field::content_length], general[http::field::content_length]);
  }
  // Over the socket the answer is the same document.
  EXPECT_EQ(json(request(http::verb::get, target)),
            json(api_->handle({http::verb::get, target, 11})));
  // Everything else takes the general route.
  for (const std::string& other :
       std::vector<std::string>{target + "?x=1", target + "/trace", std::string("/api/v1/runs/"),
                                std::string("/api/v1/runs/nope"), "/api/v1/runs/%61"}) {
    EXPECT_FALSE(api_->handleFast({http::verb::get, other, 11}).has_value()) << other;
  }
  EXPECT_FALSE(api_->handleFast({http::verb::delete_, target, 11}).has_value());
  // A deleted run is not answered from memory any more.
  ASSERT_EQ(request(http::verb::delete_, target).result_int(), 204);
  EXPECT_FALSE(api_->handleFast({http::verb::get, target, 11}).has_value());
  expectProblem(request(http::verb::get, target), 404, "run_not_found");
}

class TokenServer : public ServerFixture {
 protected:
  void SetUp() override { start("s3cret"); }
};

TEST_F(TokenServer, MutatingCallsAndStreamsNeedTheToken) {
  EXPECT_EQ(request(http::verb::get, "/api/v1/health").result_int(), 200);
  const std::string body = R"({"kind": "exploration", "scene": "E1", "algorithm": "scripted",
                               "params": {"steps": 1}})";
  expectProblem(request(http::verb::post, "/api/v1/runs", body), 401, "unauthorized");
  expectProblem(request(http::verb::post, "/api/v1/plans", R"({"scene": "E1"})"), 401,
                "unauthorized");
  expectProblem(request(http::verb::post, "/api/v1/runs", body, "wrong"), 401, "unauthorized");
  const auto ok = request(http::verb::post, "/api/v1/runs", body, "s3cret");
  ASSERT_EQ(ok.result_int(), 202) << ok.body();
  const std::string id = json(ok).at("id");

  const std::string target = "/api/v1/runs/" + id + "/stream";
  expectProblem(upgrade(target, {}), 401, "unauthorized");
  expectProblem(upgrade(target, {{"Sec-WebSocket-Protocol", "bearer, nope"}}), 401, "unauthorized");
  EXPECT_EQ(upgrade(target, {{"Authorization", "Bearer s3cret"}}).result_int(), 101);
  websocket::stream<tcp::socket> ws(connect());
  ws.set_option(websocket::stream_base::decorator([](websocket::request_type& req) {
    req.set(http::field::sec_websocket_protocol, "bearer, s3cret");
  }));
  websocket::response_type res;
  ws.handshake(res, "127.0.0.1", "/api/v1/runs/" + id + "/stream");
  EXPECT_EQ(res[http::field::sec_websocket_protocol], "bearer");
  beast::flat_buffer buffer;
  ws.read(buffer);
  EXPECT_EQ(nlohmann::json::parse(beast::buffers_to_string(buffer.data())).at("type"), "hello");
  ws.close(websocket::close_code::normal);
}

}  // namespace
}  // namespace tauex::server
