// The view's HTTP server (view_server.hpp), on cpp-httplib.
#include "view/view_server.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "view/frame_encoder.hpp"
#include "view/web_assets.hpp"
// After every header that includes Eigen: <httplib.h> includes <resolv.h>, whose macro `_res`
// would rename a parameter of Eigen's templates.
#include <httplib.h>

namespace saccade::view {

namespace {

/// cpp-httplib's pool with every task run at the view's lowered priority.
class LowPriorityPool final : public httplib::TaskQueue {
 public:
  explicit LowPriorityPool(size_t threads) : pool_(threads) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([fn = std::move(fn)] {
      lower_thread_priority();
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Connections a page and a few scripts keep open at once (each event stream holds one thread).
constexpr size_t kServerThreads = 16;

}  // namespace

struct ViewServer::Impl {
  ViewContent& content;
  std::string host;
  int port = 0;
  std::string chart_js;
  httplib::Server server;
  std::thread thread;
  std::atomic<bool> stopping{false};
  std::atomic<bool> listen_returned{false};  // the listening thread is past listen_after_bind()
  std::atomic<int> streams{0};

  explicit Impl(ViewContent& c) : content(c) {}

  void routes() {
    for (const WebAsset& a : web_assets()) {
      server.Get(std::string(a.path), [&a](const httplib::Request&, httplib::Response& res) {
        res.set_content(a.content.data(), a.content.size(), std::string(a.content_type));
      });
    }
    server.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/index.html"); });
    server.Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "max-age=3600");
      res.set_content(chart_js, "text/javascript; charset=utf-8");
    });
    server.Get("/status", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      res.set_content(content.status().dump(), "application/json");
    });
    server.Get(R"(/image/([A-Za-z0-9_\-]+)\.jpg)", [this](const httplib::Request& req, httplib::Response& res) {
      std::optional<double> t;
      if (req.has_param("t")) {
        try {
          t = std::stod(req.get_param_value("t"));
        } catch (const std::exception&) {
          res.status = 400;
          res.set_content("t must be a number of seconds\n", "text/plain");
          return;
        }
      }
      const auto jpeg = content.jpeg(req.matches[1].str(), t);
      res.set_header("Cache-Control", "no-store");
      if (!jpeg) {
        res.status = 404;
        res.set_content(fmt::format("no image of camera '{}' (yet)\n", req.matches[1].str()), "text/plain");
        return;
      }
      res.set_content(*jpeg, "image/jpeg");
    });
    server.Get("/recording.json", [this](const httplib::Request&, httplib::Response& res) {
      const auto r = content.recording();
      if (!r) {
        res.status = 404;
        res.set_content("a live view has no recording\n", "text/plain");
        return;
      }
      res.set_content(*r, "application/json");
    });
    server.Get(R"(/files/([A-Za-z0-9_.\-]+))", [this](const httplib::Request& req, httplib::Response& res) {
      const auto f = content.file(req.matches[1].str());
      if (!f) {
        res.status = 404;
        res.set_content("no such file\n", "text/plain");
        return;
      }
      res.set_content(f->first, f->second);
    });
    server.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-store");
      auto cursor = std::make_shared<std::uint64_t>(0);
      streams.fetch_add(1);
      res.set_chunked_content_provider(
          "text/event-stream",
          [this, cursor](size_t, httplib::DataSink& sink) {
            if (stopping.load()) return false;
            bool ended = false;
            const auto event = content.next_event(*cursor, std::chrono::milliseconds(100), ended);
            if (event) {
              const std::string text = "data: " + *event + "\n\n";
              if (!sink.write(text.data(), text.size())) return false;  // the client went away
            } else if (!sink.is_writable()) {
              return false;
            }
            if (ended && !event) sink.done();
            return true;
          },
          [this](bool) { streams.fetch_sub(1); });
    });
  }
};

ViewServer::ViewServer(const LiveViewOptions& options, ViewContent& content) : impl_(std::make_unique<Impl>(content)) {
  impl_->chart_js = read_file(SACCADE_CHARTJS_FILE);
  if (impl_->chart_js.empty()) {
    throw std::runtime_error(fmt::format("view: cannot read Chart.js at {} (Debian's libjs-chart.js)", SACCADE_CHARTJS_FILE));
  }
  impl_->host = options.host;
  impl_->server.new_task_queue = [] { return new LowPriorityPool(kServerThreads); };
  impl_->server.set_keep_alive_timeout(2);
  impl_->routes();
  const std::string host = options.host == "localhost" ? "127.0.0.1" : options.host;
  if (options.port == 0) {
    impl_->port = impl_->server.bind_to_any_port(host);
    if (impl_->port < 0) throw std::runtime_error(fmt::format("view: cannot listen on {}", host));
  } else {
    if (!impl_->server.bind_to_port(host, options.port)) {
      throw std::runtime_error(fmt::format("view: cannot listen on {} (in use?)", options.address()));
    }
    impl_->port = options.port;
  }
  impl_->thread = std::thread([this] {
    lower_thread_priority();
    impl_->server.listen_after_bind();
    impl_->listen_returned.store(true);
  });
}

ViewServer::~ViewServer() { stop(); }

void ViewServer::stop() {
  impl_->stopping.store(true);
  // httplib's stop() acts only on a server that is already listening: stopped before the
  // listening thread got into listen_after_bind(), the server would listen for ever and the join
  // below would hang. That happened under ASan, to a test that stopped the view at once, and it
  // would to a run failing right after its view started. So wait until it listens (or gave up).
  while (!impl_->server.is_running() && !impl_->listen_returned.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const {
  const std::string& h = impl_->host;
  return h.find(':') != std::string::npos ? fmt::format("http://[{}]:{}/", h, impl_->port)
                                          : fmt::format("http://{}:{}/", h, impl_->port);
}

int ViewServer::open_streams() const { return impl_->streams.load(); }

}  // namespace saccade::view
