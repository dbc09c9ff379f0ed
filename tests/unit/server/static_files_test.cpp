#include "http/static_files.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace tauex::server {
namespace {

namespace fs = std::filesystem;

TEST(StaticPath, NormalisesHarmlessTargets) {
  EXPECT_EQ(staticRelativePath("/"), "");
  EXPECT_EQ(staticRelativePath("/index.html"), "index.html");
  EXPECT_EQ(staticRelativePath("/assets/app.js?v=3"), "assets/app.js");
  EXPECT_EQ(staticRelativePath("/assets//./app.js#x"), "assets/app.js");
  EXPECT_EQ(staticRelativePath("/a%20b.js"), "a b.js");
}

TEST(StaticPath, RefusesEscapes) {
  for (const char* bad :
       {"/../etc/passwd", "/assets/../../x", "/%2e%2e/etc/passwd", "/..%2fetc", "/a%2Fb", "/a%5cb",
        "/a\\b", "/a%00b", "/a%", "relative", "/..", "/a/%2E%2E/b"}) {
    EXPECT_FALSE(staticRelativePath(bad).has_value()) << bad;
  }
}

TEST(StaticPath, ContentTypes) {
  EXPECT_EQ(contentTypeFor("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(contentTypeFor("app.JS"), "text/javascript; charset=utf-8");
  EXPECT_EQ(contentTypeFor("style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(contentTypeFor("data.json"), "application/json");
  EXPECT_EQ(contentTypeFor("x.wasm"), "application/wasm");
  EXPECT_EQ(contentTypeFor("image.svg"), "image/svg+xml");
  EXPECT_EQ(contentTypeFor("noext"), "application/octet-stream");
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(ResolveStatic, ServesFilesIndexAndFallback) {
  testing::TempDir dir;
  const fs::path web = dir.path() / "dist";
  write(web / "index.html", "<html>app</html>");
  write(web / "assets" / "app.js", "console.log(1)");
  write(web / "docs" / "index.html", "<html>docs</html>");

  std::optional<StaticFile> f = resolveStatic(web.string(), "/");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<html>app</html>");
  f = resolveStatic(web.string(), "/assets/app.js?v=1");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(f->body, "console.log(1)");
  f = resolveStatic(web.string(), "/docs/");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<html>docs</html>");
  // A client-side route (no extension) gets the app; a missing asset does not.
  f = resolveStatic(web.string(), "/runs/42");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->body, "<html>app</html>");
  EXPECT_FALSE(resolveStatic(web.string(), "/assets/missing.js"));
  EXPECT_FALSE(resolveStatic(web.string(), "/../dist/index.html"));
}

TEST(ResolveStatic, SymlinksOutOfTheWebDirAreNotServed) {
  testing::TempDir dir;
  const fs::path web = dir.path() / "dist";
  write(web / "index.html", "app");
  write(dir.path() / "secret.txt", "secret");
  fs::create_symlink(dir.path() / "secret.txt", web / "leak.txt");
  EXPECT_FALSE(resolveStatic(web.string(), "/leak.txt"));
}

TEST(ResolveStatic, HelpfulPageWithoutABuiltClient) {
  testing::TempDir dir;
  const std::optional<StaticFile> f = resolveStatic((dir.path() / "missing").string(), "/");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->content_type, "text/html; charset=utf-8");
  EXPECT_NE(f->body.find("has not been built"), std::string::npos);
  EXPECT_FALSE(resolveStatic((dir.path() / "missing").string(), "/app.js"));
}

}  // namespace
}  // namespace tauex::server
