#include "http/router.hpp"

#include <gtest/gtest.h>

#include "http/problem.hpp"

namespace tauex::server {
namespace {

HttpResponse named(const std::string& name) {
  HttpResponse res{http::status::ok, 11};
  res.body() = name;
  return res;
}

Router sampleRouter() {
  Router r;
  r.add(http::verb::get, "/api/v1/runs", [](const RequestContext&) {
    return named("list");
  });
  r.add(http::verb::post, "/api/v1/runs", [](const RequestContext&) {
    return named("create");
  });
  r.add(http::verb::get, "/api/v1/runs/{id}", [](const RequestContext& c) {
    return named("get " + c.param("id"));
  });
  r.add(http::verb::delete_, "/api/v1/runs/{id}", [](const RequestContext& c) {
    return named("delete " + c.param("id"));
  });
  r.add(http::verb::get, "/api/v1/runs/{id}/trace", [](const RequestContext& c) {
    return named("trace " + c.param("id"));
  });
  return r;
}

std::string call(const Router& r, http::verb method, const std::string& path) {
  std::map<std::string, std::string> params;
  const Handler& h = r.match(method, path, params);
  HttpRequest req{method, path, 11};
  return h(RequestContext{req, path, {}, params}).body();
}

TEST(Router, MatchesLiteralAndParameterSegments) {
  const Router r = sampleRouter();
  EXPECT_EQ(call(r, http::verb::get, "/api/v1/runs"), "list");
  EXPECT_EQ(call(r, http::verb::post, "/api/v1/runs"), "create");
  EXPECT_EQ(call(r, http::verb::get, "/api/v1/runs/abc"), "get abc");
  EXPECT_EQ(call(r, http::verb::delete_, "/api/v1/runs/abc"), "delete abc");
  EXPECT_EQ(call(r, http::verb::get, "/api/v1/runs/x7/trace"), "trace x7");
  // A trailing slash names the same resource.
  EXPECT_EQ(call(r, http::verb::get, "/api/v1/runs/"), "list");
}

TEST(Router, HeadIsServedByGet) {
  const Router r = sampleRouter();
  EXPECT_EQ(call(r, http::verb::head, "/api/v1/runs/q"), "get q");
}

TEST(Router, UnknownPathIs404) {
  const Router r = sampleRouter();
  try {
    call(r, http::verb::get, "/api/v1/runs/a/b/c");
    FAIL() << "expected 404";
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().status, 404);
    EXPECT_EQ(e.problem().code, "not_found");
  }
}

TEST(Router, WrongMethodIs405WithAllow) {
  const Router r = sampleRouter();
  try {
    call(r, http::verb::put, "/api/v1/runs/abc");
    FAIL() << "expected 405";
  } catch (const HttpError& e) {
    EXPECT_EQ(e.problem().status, 405);
    EXPECT_EQ(e.problem().code, "method_not_allowed");
    ASSERT_EQ(e.problem().headers.size(), 1u);
    EXPECT_EQ(e.problem().headers[0].first, "Allow");
    EXPECT_EQ(e.problem().headers[0].second, "DELETE, GET");
  }
}

TEST(ParseTarget, DecodesPathAndQuery) {
  std::string path;
  std::map<std::string, std::string> query;
  parseTarget("/api/v1/runs?status=running&limit=5&label=a+b%21&flag#frag", path, query);
  EXPECT_EQ(path, "/api/v1/runs");
  EXPECT_EQ(query.at("status"), "running");
  EXPECT_EQ(query.at("limit"), "5");
  EXPECT_EQ(query.at("label"), "a b!");
  EXPECT_EQ(query.at("flag"), "");
  parseTarget("/api/v1/scenes/my%20scene", path, query);
  EXPECT_EQ(path, "/api/v1/scenes/my scene");
  EXPECT_TRUE(query.empty());
}

TEST(ParseTarget, MalformedEscapeIs400) {
  std::string path;
  std::map<std::string, std::string> query;
  for (const char* bad : {"/a%", "/a%2", "/a%zz", "/a?x=%g1"}) {
    try {
      parseTarget(bad, path, query);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const HttpError& e) {
      EXPECT_EQ(e.problem().status, 400) << bad;
      EXPECT_EQ(e.problem().code, "invalid_request") << bad;
    }
  }
}

TEST(ParseTarget, EverySpellingOfAPathIsOnePath) {
  std::string path;
  std::map<std::string, std::string> query;
  for (const char* target :
       {"/api/v1/plans", "/api/v1/plans/", "//api//v1/plans", "/api/v1/%70lans", "/api/v1/./plans",
        "/api/v1/x/../plans", "/../api/v1/plans?x=1", "/api/v1/plans/."}) {
    parseTarget(target, path, query);
    EXPECT_EQ(path, "/api/v1/plans") << target;
  }
  EXPECT_EQ(normalizePath(""), "/");
  EXPECT_EQ(normalizePath("/.."), "/");
  EXPECT_EQ(routePath("/a%zz"), "");
}

TEST(PercentDecode, DecodesEveryByte) {
  std::string out;
  ASSERT_TRUE(percentDecode("%41%62%2f%00x", out));
  EXPECT_EQ(out, std::string("Ab/\0x", 5));
}

}  // namespace
}  // namespace tauex::server
