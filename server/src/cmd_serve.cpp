// `handeye serve [--config FILE] [--port-file FILE] [--list-routes]`: the REST/JSON daemon.
#include <pthread.h>
#include <signal.h>

#include <boost/asio/thread_pool.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "command.hpp"
#include "daemon.hpp"
#include "http_server.hpp"
#include "log.hpp"

namespace handeye::cli {
namespace {

using namespace handeye::server;

constexpr const char* kUsage =
    "usage: handeye serve [--config FILE] [--port-file FILE] [--list-routes]\n"
    "  --config FILE     daemon configuration (default config/handeye.json; see config/README.md)\n"
    "  --port-file FILE  write the bound port there once listening (useful with port 0)\n"
    "  --list-routes     print the route table (METHOD PATH per line) and exit\n"
    "environment: HANDEYE_LISTEN=host:port, HANDEYE_DATA_DIR=dir, HANDEYE_TOKEN=token\n";

void write_port_file(const std::string& path, unsigned short port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << port << "\n";
    if (!out) throw std::runtime_error("cannot write --port-file " + path);
  }
  std::filesystem::rename(tmp, path);
}

// Runs one start-up step; a failure is printed and becomes the exit code: 2 for a bad
// configuration (it names the field), 1 for anything else (the address taken, the store).
template <class Step>
std::optional<int> start_step(Step step) {
  try {
    step();
    return std::nullopt;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "handeye serve: invalid configuration: %s\n", e.what());
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handeye serve: %s\n", e.what());
    return kExitFailure;
  }
}

int serve(const std::vector<std::string>& args) {
  std::string config_path = "config/handeye.json";
  std::string port_file;
  bool list_routes = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(kUsage, stdout);
      return kExitOk;
    } else if (args[i] == "--config" && i + 1 < args.size()) {
      config_path = args[++i];
    } else if (args[i] == "--port-file" && i + 1 < args.size()) {
      port_file = args[++i];
    } else if (args[i] == "--list-routes") {
      list_routes = true;
    } else {
      std::fprintf(stderr, "handeye serve: unknown or incomplete argument '%s'\n%s",
                   args[i].c_str(), kUsage);
      return kExitInvalidInput;
    }
  }

  DaemonConfig config;
  if (auto code = start_step([&] {
        config = load_config_file(config_path);
        apply_environment(config);
      }))
    return *code;
  if (list_routes)
    config.data_dir =
        (std::filesystem::temp_directory_path() / ("handeye-routes-" + std::to_string(::getpid())))
            .string();
  setup_logging(config.log_format, list_routes ? "off" : config.log_level);

  // Signals are taken by sigwait below, never by a random thread.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<Daemon> daemon;
  if (auto code = start_step([&] { daemon = std::make_unique<Daemon>(config); })) return *code;
  daemon->add_routes();
  if (list_routes) {
    for (const Route& r : daemon->router.routes())
      std::printf("%s %s\n", r.method.c_str(), r.pattern.c_str());
    daemon.reset();
    std::error_code ignored;
    std::filesystem::remove_all(config.data_dir, ignored);
    return kExitOk;
  }

  boost::asio::thread_pool workers(static_cast<std::size_t>(config.device_workers));
  Store& store = *daemon->store;
  HttpServer server(
      daemon->config, daemon->router, workers, [&store](const Request& request, int status) {
        try {
          store.audit(request.client, request.request_id, request.method, request.path, status);
        } catch (const std::exception& e) {
          log_event(spdlog::level::err, "audit entry not stored", {{"error", e.what()}});
        }
      });
  if (auto code = start_step([&] { server.listen(); })) return *code;
  server.start();
  daemon->ready = true;
  log_event(spdlog::level::info, "listening",
            {{"address", config.host},
             {"port", server.port()},
             {"data_dir", config.data_dir},
             {"simulated", daemon->simulated()},
             {"auth", !config.token.empty()}});
  if (!port_file.empty()) {
    try {
      write_port_file(port_file, server.port());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "handeye serve: %s\n", e.what());
      return kExitFailure;
    }
  }

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  log_event(spdlog::level::info, "shutting down",
            {{"signal", signal_number == SIGINT ? "SIGINT" : "SIGTERM"}});
  server.stop_accepting();
  daemon->shutdown();  // jobs cancelled and joined, robot stopped, store checkpointed
  workers.join();
  server.stop();
  daemon.reset();
  log_event(spdlog::level::info, "stopped");
  return kExitOk;
}

const CommandRegistrar registrar({"serve", "run the REST/JSON daemon (handeye serve --help)",
                                  serve});

}  // namespace
}  // namespace handeye::cli
