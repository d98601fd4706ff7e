#pragma once
// The HTTP server of `warpreel serve`: its own page and a read-only API over one scene. A class
// of its own so tests can start it on a free port in-process and stop it again.
#include <memory>
#include <string>

namespace warpreel::serve {

struct Options {
  std::string scene = "cosine_hemisphere";  ///< as the command line gives it
  std::string host = "127.0.0.1";
  int port = 8000;        ///< 0 picks a free port
  bool log = true;        ///< one line on stderr per refused request
  int connections = 8;    ///< connections served at once; as many more wait, the rest get 503
  int picture_slots = 3;  ///< pictures drawn at once; more get 503 rather than a queue
  int stats_slots = 2;    ///< chi-square tests run at once, likewise
  bool plain_math = false;  ///< --math plain: labels' TeX drawn as text, no TeX run
};

class Server {
 public:
  /// Loads the scene once, so a bad scene fails here with its UserError, before any binding.
  explicit Server(Options options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// Binds host:port and returns the port (the chosen one for port 0); throws UserError.
  int Bind();
  /// Serves on the calling thread until Stop().
  void Listen();
  /// Bind() and Listen() on a thread of its own; returns once requests are being accepted.
  int Start();
  /// Stops serving and joins the thread of Start().
  void Stop();
  /// http://host:port/
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace warpreel::serve
