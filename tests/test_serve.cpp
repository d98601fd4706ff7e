// warpreel serve as a browser sees it: the server started in-process on a free port and asked
// over HTTP, hostile requests included.
#include <atomic>
#include <thread>

#include <httplib.h>
#include <catch2/catch.hpp>

#include "cli.h"
#include "math/error.h"
#include "scene/load.h"
#include "serve/server.h"

namespace warpreel {
namespace {

constexpr const char* kScene = R"(title = "serve test"
[points]
pattern = "jittered"
count = 10000
seed = 3

[[stage]]
warp = "square"

[[stage]]
warp = "ggx_ndf"
alpha_x = 0.3
alpha_y = 0.3
)";

/// A served scene file and a client for it.
struct Served {
  test::TempDir dir{"serve"};
  std::string scene = (dir.path / "ggx.toml").string();
  std::unique_ptr<serve::Server> server;
  int port = 0;

  Served() {
    test::WriteFile(scene, kScene);
    serve::Options options;
    options.scene = scene;
    options.port = 0;
    options.log = false;
    server = std::make_unique<serve::Server>(options);
    port = server->Start();
  }
  httplib::Client Client() const {
    httplib::Client cli("127.0.0.1", port);
    cli.set_read_timeout(60);
    return cli;
  }
  httplib::Result Get(const std::string& path) const { return Client().Get(path.c_str()); }
  /// What the scene loader says of these overrides (the server must answer with exactly this).
  std::string LoaderMessage(const std::vector<std::string>& sets) const {
    try {
      LoadScene(scene, sets);
    } catch (const UserError& e) {
      return std::string(e.what()) + "\n";
    }
    return "(loaded without error)";
  }
};

std::string Status(const httplib::Result& r) {
  return r ? std::to_string(r->status) + " " + r->body.substr(0, 300)
           : "no answer: " + httplib::to_string(r.error());
}

}  // namespace

TEST_CASE("serve: the page, its script and style are served from the binary", "[serve]") {
  Served s;
  auto page = s.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type").starts_with("text/html"));
  CHECK(page->body.find("app.js") != std::string::npos);
  for (const char* asset : {"/index.html", "/app.js", "/style.css"}) {
    auto r = s.Get(asset);
    INFO(asset << ": " << Status(r));
    REQUIRE(r);
    CHECK(r->status == 200);
    CHECK(r->body.size() > 100);
  }
  auto info = s.Get("/api/scene");
  REQUIRE(info);
  CHECK(info->status == 200);
  CHECK(info->body.find("\"name\":\"alpha_x\"") != std::string::npos);
  CHECK(info->body.find("\"path\":\"stage.2\"") != std::string::npos);
}

TEST_CASE("serve: frame.svg draws the DrawList's dots and follows alpha_x", "[serve]") {
  Served s;
  auto a = s.Get("/api/frame.svg?stage=2");
  REQUIRE(a);
  INFO(Status(a));
  REQUIRE(a->status == 200);
  CHECK(a->get_header_value("Content-Type").starts_with("image/svg+xml"));
  CHECK(a->body.find("<circle") != std::string::npos);
  auto b = s.Get("/api/frame.svg?stage=2&set=stage.2.alpha_x=0.05");
  REQUIRE(b);
  REQUIRE(b->status == 200);
  CHECK(b->body.find("<circle") != std::string::npos);
  CHECK(a->body != b->body);
  // The same settings twice give the same picture
  auto a2 = s.Get("/api/frame.svg?stage=2");
  REQUIRE(a2);
  CHECK(a2->body == a->body);
  auto frame = s.Get("/api/frame.svg?frame=40");
  REQUIRE(frame);
  CHECK(frame->status == 200);
}

TEST_CASE("serve: the still matches warpreel stage run with the page's command", "[serve]") {
  Served s;
  const std::string query = "stage=2&set=stage.2.alpha_x=0.07&set=points.count=2000";
  auto png = s.Get("/api/frame.png?" + query);
  REQUIRE(png);
  INFO(Status(png));
  REQUIRE(png->status == 200);
  CHECK(png->body.substr(0, 8) == "\x89PNG\r\n\x1a\n");
  auto command = s.Get("/api/command?" + query);
  REQUIRE(command);
  REQUIRE(command->status == 200);
  INFO(command->body);
  CHECK(command->body.find("warpreel render ") != std::string::npos);
  CHECK(command->body.find("--set stage.2.alpha_x=0.07 --set points.count=2000") !=
        std::string::npos);
  // {"render":"...","still":"warpreel stage ... -o ggx_stage2.png"}: run the still's command
  auto at = command->body.find("\"still\":\"warpreel stage ");
  REQUIRE(at != std::string::npos);
  std::string still = command->body.substr(at + 18);
  still = still.substr(0, still.find('"'));
  REQUIRE(still.find("-o ggx_stage2.png") != std::string::npos);
  auto run = test::RunWarpreel(still, s.dir.path);
  INFO(run.output);
  REQUIRE(run.status == 0);
  CHECK(test::ReadFile(s.dir.path / "ggx_stage2.png") == png->body);
}

TEST_CASE("serve: bad values get 400 with the scene loader's own message", "[serve]") {
  Served s;
  struct Case {
    std::string query;
    std::vector<std::string> sets;  ///< the loader's message for these is the expected body
  };
  const Case cases[] = {
      {"set=stage.2.alpha_x=-1", {"stage.2.alpha_x=-1"}},
      {"set=stage.2.alpha_x=nan", {"stage.2.alpha_x=nan"}},
      {"set=stage.2.alpha_x=NaN", {"stage.2.alpha_x=NaN"}},
      {"set=points.count=1e12", {"points.count=1e12"}},
      {"set=points.count=1000000000000", {"points.count=1000000000000"}},
      {"set=stage.2.alpha_z=0.1", {"stage.2.alpha_z=0.1"}},
      {"set=stage.9.alpha_x=0.1", {"stage.9.alpha_x=0.1"}},
      {"set=points.pattern=%22hex%22", {"points.pattern=\"hex\""}},
  };
  for (const Case& c : cases)
    for (const char* api :
         {"/api/frame.svg?stage=2&", "/api/frame.png?", "/api/stats?", "/api/command?"}) {
      auto r = s.Get(api + c.query);
      INFO(api << c.query << " -> " << Status(r));
      REQUIRE(r);
      CHECK(r->status == 400);
      CHECK(r->body == s.LoaderMessage(c.sets));
    }
  // Bounds of the server itself, beyond the loader's
  for (const char* query :
       {"/api/frame.svg?set=points.count=300000", "/api/frame.svg?bogus=1",
        "/api/frame.svg?frame=100000", "/api/frame.svg?frame=-1", "/api/frame.svg?frame=1.5",
        "/api/frame.svg?w=100000", "/api/frame.svg?w=3840&h=2160&h=9", "/api/frame.svg?stage=7",
        "/api/frame.svg?panel=2", "/api/frame.svg?frame=1&stage=1", "/api/scene?frame=1",
        "/?x=1"}) {
    auto r = s.Get(query);
    INFO(query << " -> " << Status(r));
    REQUIRE(r);
    CHECK(r->status == 400);
    CHECK(r->body.size() > 10);
  }
  auto unknown = s.Get("/api/frame.svg?stag=2");
  REQUIRE(unknown);
  CHECK(unknown->body.find("unknown query parameter \"stag\"; did you mean \"stage\"") !=
        std::string::npos);
  auto huge = s.Get("/api/frame.svg?set=points.count=300000");
  REQUIRE(huge);
  CHECK(huge->body.find("at most 200000") != std::string::npos);
  // And it keeps serving
  auto ok = s.Get("/api/frame.svg?stage=2");
  REQUIRE(ok);
  CHECK(ok->status == 200);
}

TEST_CASE("serve: paths outside the page are 404, methods other than GET 405", "[serve]") {
  Served s;
  for (const char* path :
       {"/../CMakeLists.txt", "/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2fetc%2fpasswd",
        "/assets/serve/app.js", "/api/../../etc/passwd", "/api/%2e%2e/index.html", "//etc/passwd",
        "/app.js/..", "/api/frame.svg/../../x", "/api/nothing", "/index.html%00.png"}) {
    auto r = s.Get(path);
    INFO(path << " -> " << Status(r));
    REQUIRE(r);
    CHECK(r->status == 404);
  }
  auto post = s.Client().Post("/api/frame.svg", "x", "text/plain");
  REQUIRE(post);
  CHECK(post->status == 405);
  auto del = s.Client().Delete("/");
  REQUIRE(del);
  CHECK(del->status == 405);
  // A page elsewhere whose DNS name points at 127.0.0.1 is not answered
  auto rebound = s.Client().Get("/api/scene", {{"Host", "evil.example:80"}});
  REQUIRE(rebound);
  CHECK(rebound->status == 403);
  auto ok = s.Get("/");
  REQUIRE(ok);
  CHECK(ok->status == 200);
}

TEST_CASE("serve: a burst is answered at once, by a picture or a 503, and serving goes on",
          "[serve]") {
  Served s;
  constexpr int kClients = 24;
  std::atomic<int> ok{0}, busy{0}, other{0};
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i)
    clients.emplace_back([&, i] {
      auto r =
          s.Get("/api/frame.png?stage=2&set=stage.2.alpha_x=" + std::to_string(0.05 + 0.01 * i));
      if (r && r->status == 200)
        ++ok;
      else if (r && r->status == 503)
        ++busy;
      else
        ++other;
    });
  for (std::thread& t : clients) t.join();
  INFO(ok << " pictures, " << busy << " busy, " << other << " other");
  CHECK(ok >= 1);
  CHECK(other == 0);
  CHECK(ok + busy == kClients);
  auto after = s.Get("/api/frame.svg?stage=2");
  REQUIRE(after);
  CHECK(after->status == 200);
}

TEST_CASE("serve: stats give the chi-square p-value of the stage shown", "[serve]") {
  Served s;
  auto r = s.Get("/api/stats?stage=2&set=stage.2.alpha_x=0.2");
  REQUIRE(r);
  INFO(Status(r));
  REQUIRE(r->status == 200);
  CHECK(r->body.find("\"warp\":\"ggx_ndf\"") != std::string::npos);
  CHECK(r->body.find("alpha_x=0.2") != std::string::npos);
  CHECK(r->body.find("\"passed\":true") != std::string::npos);
  auto h = s.Get("/api/histogram.svg?stage=2&set=stage.2.alpha_x=0.2");
  REQUIRE(h);
  CHECK(h->status == 200);
  CHECK(h->body.find("<rect") != std::string::npos);
  // A frame during the first stage's hold is about the square
  auto square = s.Get("/api/stats?frame=0");
  REQUIRE(square);
  CHECK(square->body.find("\"warp\":\"square\"") != std::string::npos);
}

TEST_CASE("serve: scenes of panels take panel.P.stage.K paths", "[serve]") {
  serve::Options options;
  options.scene = "ggx";
  options.port = 0;
  options.log = false;
  serve::Server server(options);
  int port = server.Start();
  httplib::Client cli("127.0.0.1", port);
  auto info = cli.Get("/api/scene");
  REQUIRE(info);
  CHECK(info->body.find("\"path\":\"panel.2.stage.2\"") != std::string::npos);
  auto a = cli.Get("/api/frame.svg?panel=2&stage=2");
  auto b = cli.Get("/api/frame.svg?panel=2&stage=2&set=panel.2.stage.2.alpha_x=0.5");
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == 200);
  CHECK(b->status == 200);
  CHECK(a->body != b->body);
  server.Stop();
}

TEST_CASE("serve: a bad scene fails before binding, a taken port with a message", "[serve]") {
  serve::Options options;
  options.scene = "no_such_scene";
  CHECK_THROWS_AS(serve::Server(options), UserError);
  serve::Options first;
  first.port = 0;
  first.log = false;
  serve::Server a(first);
  serve::Options second = first;
  second.port = a.Start();
  serve::Server b(second);
  CHECK_THROWS_WITH(b.Bind(), Catch::Contains("cannot listen on 127.0.0.1"));
}

TEST_CASE("serve: the scene file is followed on disk, a broken edit answered with its error",
          "[serve]") {
  Served s;
  auto first = s.Get("/api/version");
  REQUIRE(first);
  REQUIRE(first->status == 200);
  CHECK_THAT(first->body, Catch::Contains("\"error\":null"));
  auto again = s.Get("/api/version");
  REQUIRE(again);
  CHECK(again->body == first->body);  // nothing changed, the same version

  // An edit that loads: a new version, and the pictures and the scene read the new file
  test::WriteFile(s.scene, std::string(kScene) + "\n[view]\nscale = 1.5\n");
  auto edited = s.Get("/api/version");
  REQUIRE(edited);
  CHECK(edited->body != first->body);
  CHECK_THAT(edited->body, Catch::Contains("\"error\":null"));
  auto scene = s.Get("/api/scene");
  REQUIRE(scene);
  CHECK(scene->status == 200);

  // A broken edit: its line, column and message, as the loader gives them
  test::WriteFile(s.scene, std::string(kScene) + "\n[[stage]]\nwarp = \"cosine_hemisphre\"\n");
  auto broken = s.Get("/api/version");
  REQUIRE(broken);
  CHECK(broken->status == 200);
  CHECK_THAT(broken->body, Catch::Contains("ggx.toml:") &&
                               Catch::Contains("did you mean \\\"cosine_hemisphere\\\"?"));
  auto picture = s.Get("/api/frame.svg?stage=1");
  REQUIRE(picture);
  CHECK(picture->status == 400);
  // Mended: a newer version without an error
  test::WriteFile(s.scene, kScene);
  auto mended = s.Get("/api/version");
  REQUIRE(mended);
  CHECK_THAT(mended->body, Catch::Contains("\"error\":null"));
  CHECK(mended->body != edited->body);
}

}  // namespace warpreel
