#include "serve/server.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>

#include "math/error.h"
#include "render/png_memory.h"
#include "render/raster.h"
#include "render/svg.h"
#include "scene/load.h"
#include "serve/api.h"
#include "serve/assets.h"
#include "serve/json.h"
#include "serve/queue.h"
#include "serve/stats.h"

namespace warpreel::serve {
namespace {

using httplib::Request;
using httplib::Response;

constexpr std::string_view kViewKeys[] = {"set", "frame", "panel", "stage", "w", "h"};
constexpr std::string_view kStatsKeys[] = {"set", "frame", "panel", "stage"};
constexpr std::string_view kSceneKeys[] = {"set"};

// The page loads its script and style from here and its pictures as blobs; nothing else
constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

// A charset parameter keeps cpp-httplib from compressing: on loopback, brotli or gzip of an SVG
// costs more time than the bytes it saves
constexpr const char* kSvgType = "image/svg+xml; charset=utf-8";
constexpr const char* kJsonType = "application/json; charset=utf-8";
constexpr const char* kTextType = "text/plain; charset=utf-8";

bool IsLoopback(const std::string& host) {
  return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

std::string ContentType(std::string_view name) {
  if (name.ends_with(".html")) return "text/html; charset=utf-8";
  if (name.ends_with(".js")) return "text/javascript; charset=utf-8";
  if (name.ends_with(".css")) return "text/css; charset=utf-8";
  if (name.ends_with(".svg")) return kSvgType;
  if (name.ends_with(".png")) return "image/png";
  return "application/octet-stream";
}

// Requests carry user text; a log line must not carry terminal escapes
std::string Printable(std::string_view s, std::size_t limit = 300) {
  std::string out;
  for (char c : s.substr(0, limit))
    out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  return s.size() > limit ? out + "..." : out;
}

/// The picture as PNG or SVG.
void Send(Response& res, const DrawList& list, bool png) {
  if (!png) return res.set_content(ToSvg(list), kSvgType);
  // One rasterizer per worker thread keeps its surface and dot sprites between requests
  thread_local Rasterizer rasterizer;
  res.set_content(EncodePng(rasterizer.draw(list)), "image/png");
}

void Fail(Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(message + "\n", kTextType);
}

double MillisecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct Server::Impl {
  Options options;
  bool panels_in_file = false;
  int port = -1;
  httplib::Server server;
  std::counting_semaphore<> picture_slots, stats_slots;
  StatsCache stats;
  std::thread thread;
  // What Version() last saw of the scene file
  std::mutex file_mutex;
  std::string file_stamp = "unread";
  int file_version = 0;
  std::string file_error;

  explicit Impl(Options o)
      : options(std::move(o)),
        picture_slots(options.picture_slots),
        stats_slots(options.stats_slots) {}

  void Busy(Response& res, const char* what) {
    res.set_header("Retry-After", "1");
    Fail(
        res, 503,
        fmt::format("busy: {} at once already; ask again (the page does, with its latest settings)",
                    what));
  }

  void PageFile(const Request& req, const QueryParams& params, Response& res) {
    const std::string& path = req.path;
    std::string_view name = path == "/" ? "index.html" : std::string_view(path).substr(1);
    for (const Asset& asset : Assets())
      if (asset.name == name) {
        RejectUnknownParams(params, {});
        res.set_header("Cache-Control", "no-cache");
        res.set_content(std::string(asset.bytes), ContentType(name).c_str());
        return;
      }
    Fail(res, 404,
         fmt::format("{}: not found; this server has its page at / and an API under /api/",
                     Printable(path)));
  }

  /// The scene file as last seen: a number that grows with every change on disk, and the error
  /// of loading the changed file, if it does not load (the page keeps its last good picture and
  /// shows the error). A built-in scene never changes.
  void Version(const QueryParams& params, Response& res) {
    RejectUnknownParams(params, {});
    std::lock_guard lock(file_mutex);
    std::error_code ec;
    std::filesystem::path path(options.scene);
    auto stamp = std::filesystem::last_write_time(path, ec);
    auto size = ec ? 0 : std::filesystem::file_size(path, ec);
    std::string now =
        ec ? std::string() : fmt::format("{} {}", stamp.time_since_epoch().count(), size);
    if (now != file_stamp) {
      if (!file_stamp.empty() || !now.empty()) ++file_version;
      file_stamp = now;
      file_error.clear();
      try {
        LoadScene(options.scene);
      } catch (const UserError& e) {
        file_error = e.what();
      }
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(fmt::format("{{\"version\":{},\"error\":{}}}", file_version,
                                file_error.empty() ? "null" : JsonString(file_error)),
                    kJsonType);
  }

  void SceneInfo(const QueryParams& params, Response& res) {
    RejectUnknownParams(params, kSceneKeys);
    Scene scene = LoadScene(options.scene, ParseViewQuery(params).sets);
    res.set_content(SceneJson(scene, panels_in_file), kJsonType);
  }

  void Picture(const QueryParams& params, Response& res, bool png) {
    RejectUnknownParams(params, kViewKeys);
    ViewQuery q = ParseViewQuery(params);
    Scene scene = LoadViewScene(options.scene, q);
    Slot slot(picture_slots);
    if (!slot) return Busy(res, fmt::format("{} pictures", options.picture_slots).c_str());
    auto t0 = std::chrono::steady_clock::now();
    DrawList list = ViewDrawList(scene, q, options.plain_math ? MathMode::Plain : MathMode::Tex);
    double compose = MillisecondsSince(t0);
    Send(res, list, png);
    res.set_header("Server-Timing", fmt::format("draw;dur={:.1f}, compose;dur={:.1f}",
                                                MillisecondsSince(t0), compose));
  }

  void Stats(const QueryParams& params, Response& res, const char* format) {
    RejectUnknownParams(params, format ? std::span<const std::string_view>(kViewKeys)
                                       : std::span<const std::string_view>(kStatsKeys));
    ViewQuery q = ParseViewQuery(params);
    Scene scene = LoadViewScene(options.scene, q);
    ViewedStage viewed = StageOfView(scene, q);
    Slot slot(stats_slots);
    if (!slot) return Busy(res, fmt::format("{} chi-square tests", options.stats_slots).c_str());
    auto t0 = std::chrono::steady_clock::now();
    std::shared_ptr<const StageStats> result = stats.Get(*viewed.data->warp, viewed.params);
    if (!format) {
      res.set_content(StatsJson(viewed, *result), kJsonType);
    } else {
      Send(res, HistogramDrawList(viewed, *result, q.width, q.height),
           std::string_view(format) == "png");
    }
    res.set_header("Server-Timing", fmt::format("stats;dur={:.1f}", MillisecondsSince(t0)));
  }

  void Command(const QueryParams& params, Response& res) {
    RejectUnknownParams(params, kViewKeys);
    ViewQuery q = ParseViewQuery(params);
    Scene scene = LoadViewScene(options.scene, q);
    res.set_content(CommandJson(options.scene, scene, q), kJsonType);
  }

  bool HostAllowed(const Request& req) const {
    if (!IsLoopback(options.host)) return true;
    // Only the names of loopback: a page elsewhere that rebinds its DNS name to 127.0.0.1 gets 403
    std::string host = req.get_header_value("Host");
    for (const char* name : {"127.0.0.1", "localhost", "[::1]"})
      if (host == fmt::format("{}:{}", name, port) || (port == 80 && host == name)) return true;
    return false;
  }

  void Route(const Request& req, Response& res) {
    Dispatch(req, res);
    // Logged here, before cpp-httplib compresses the body for the browser
    if (options.log && res.status >= 400 && res.status != 503) {
      std::string_view body = res.body;
      fmt::print(stderr, "{} {} {}: {}\n", res.status, Printable(req.method, 16),
                 Printable(req.path, 120), Printable(body.substr(0, body.find('\n'))));
    }
  }

  void Dispatch(const Request& req, Response& res) {
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Content-Security-Policy", kContentSecurityPolicy);
    res.set_header("Referrer-Policy", "no-referrer");
    res.set_header("Cache-Control", "no-store");
    if (ShedThisRequest())
      return Busy(res, fmt::format("{} connections", options.connections).c_str());
    if (!HostAllowed(req))
      return Fail(res, 403, fmt::format("this server answers only at http://127.0.0.1:{}/", port));
    const std::string& path = req.path;
    try {
      if (path.starts_with("/api/")) {
        QueryParams params = ParseQueryString(req.target);
        if (path == "/api/scene") return SceneInfo(params, res);
        if (path == "/api/version") return Version(params, res);
        if (path == "/api/frame.svg") return Picture(params, res, false);
        if (path == "/api/frame.png") return Picture(params, res, true);
        if (path == "/api/stats") return Stats(params, res, nullptr);
        if (path == "/api/histogram.svg") return Stats(params, res, "svg");
        if (path == "/api/histogram.png") return Stats(params, res, "png");
        if (path == "/api/command") return Command(params, res);
        return Fail(res, 404, fmt::format("{}: no such API", Printable(path)));
      }
      return PageFile(req, ParseQueryString(req.target), res);
    } catch (const UserError& e) {
      Fail(res, 400, e.what());
    } catch (const std::exception& e) {
      Fail(res, 500, fmt::format("internal error: {}", e.what()));
    }
  }
};

Server::Server(Options options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& s = *impl_;
  Scene scene = LoadScene(s.options.scene);
  s.panels_in_file = PanelsInFile(s.options.scene, scene);
  int connections = s.options.connections;
  s.server.new_task_queue = [connections] { return new SheddingQueue(connections, connections); };
  // One request per connection: an idle keep-alive connection would hold a worker for nothing,
  // and on loopback a new connection costs a fraction of a millisecond
  s.server.set_keep_alive_max_count(1);
  // SO_REUSEADDR only: cpp-httplib's default SO_REUSEPORT would let a second server share the
  // port silently, each answering a random half of the requests
  s.server.set_socket_options([](auto sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.server.set_read_timeout(5);
  s.server.set_write_timeout(10);
  s.server.set_payload_max_length(1 << 12);
  s.server.set_pre_routing_handler([](const Request& req, Response& res) {
    if (req.method == "GET" || req.method == "HEAD")
      return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("Allow", "GET, HEAD");
    Fail(res, 405, fmt::format("{}: this server only answers GET", Printable(req.method, 16)));
    return httplib::Server::HandlerResponse::Handled;
  });
  s.server.Get(".*", [&s](const Request& req, Response& res) { s.Route(req, res); });
  // Errors cpp-httplib answers itself (a malformed request line, a URI too long) get a message
  s.server.set_error_handler([](const Request&, Response& res) {
    if (res.body.empty()) res.set_content(fmt::format("HTTP {}\n", res.status), kTextType);
  });
}

Server::~Server() {
  Stop();
}

int Server::Bind() {
  Impl& s = *impl_;
  bool bound = false;
  if (s.options.port == 0) {
    s.port = s.server.bind_to_any_port(s.options.host);
    bound = s.port > 0;
  } else {
    s.port = s.options.port;
    bound = s.server.bind_to_port(s.options.host, s.port);
  }
  if (!bound)
    throw UserError(
        fmt::format("cannot listen on {}:{}: the address is not this machine's, or another "
                    "program uses the port (try --port 0 for any free one)",
                    s.options.host, s.options.port));
  return s.port;
}

void Server::Listen() {
  if (!impl_->server.listen_after_bind())
    throw UserError(fmt::format("the server at {} stopped", url()));
}

int Server::Start() {
  int port = Bind();
  auto done = std::make_shared<std::atomic<bool>>(false);
  impl_->thread = std::thread([this, done] {
    impl_->server.listen_after_bind();
    *done = true;
  });
  // stop() before the accept loop runs would be lost, so Start returns only once it runs
  while (!impl_->server.is_running() && !*done)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (*done) throw UserError(fmt::format("the server at {} did not start", url()));
  return port;
}

void Server::Stop() {
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::string Server::url() const {
  const std::string& host = impl_->options.host;
  return fmt::format("http://{}:{}/", host.find(':') != std::string::npos ? "[" + host + "]" : host,
                     impl_->port);
}

}  // namespace warpreel::serve
