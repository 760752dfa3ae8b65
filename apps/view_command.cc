// `nanoteleop view DIR`: serve a finished run directory to the browser view in scrub mode (docs/live.md "Browser
// view"). The URL is the first line on stdout.
#include <chrono>
#include <iostream>
#include <thread>

#include "apps/commands.h"
#include "liveview/run_frames.h"
#include "liveview/view_server.h"

namespace nanoteleop::apps {

void AddViewServerOptions(CLI::App* command, ViewServerCommandOptions& options) {
  command->add_option("--port", options.port,
                      "TCP port of the browser view; 0 picks a free one (default: " + std::to_string(options.port) +
                          ").")
      ->check(CLI::Range(0, 65535));
  command->add_option("--bind", options.bind,
                      "IPv4 address to listen on (default: 127.0.0.1). Any other address, e.g. 0.0.0.0, adds a random "
                      "token to the URL and refuses requests without it.");
}

CLI::App* AddViewCommand(CLI::App& app, ViewCommandOptions& options) {
  CLI::App* command = app.add_subcommand(
      "view",
      "Serve a finished run directory to the browser: the nano scene in 3-D, plots and numbers, with a slider and "
      "play/pause to scrub through the run. Prints the URL to open as the first line; Ctrl-C stops. See "
      "docs/live.md.");
  command->add_option("dir", options.dir, "A run directory written by nanoteleop run.")
      ->required()
      ->check(CLI::ExistingDirectory);
  AddViewServerOptions(command, options.server);
  command->add_option("--duration", options.duration_s,
                      "Stop serving after this many seconds; 0 serves until Ctrl-C (default: 0).")
      ->check(CLI::NonNegativeNumber);
  SetExamples(command, {
                          "nanoteleop run --out runs/view --quiet --no-plot",
                          "nanoteleop view runs/view --port 0 --duration 1"});
  return command;
}

liveview::ViewServerOptions ToViewServerOptions(const ViewServerCommandOptions& options) {
  liveview::ViewServerOptions server;
  server.port = options.port;
  server.bind_address = options.bind;
  return server;
}

void ServeUntilStopped(const liveview::ViewServer& server, double duration_s) {
  std::cout << server.url() << std::endl;  // the first line: what to open
  std::cerr << "nanoteleop view: serving; Ctrl-C stops\n";
  const std::atomic<bool>* stop = StopOnSigint();
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
  while (!stop->load() && (duration_s <= 0.0 || std::chrono::steady_clock::now() < end)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

int RunViewCommand(const ViewCommandOptions& options) {
  liveview::RunFrames run = liveview::ReadRunFrames(options.dir);
  const liveview::ViewServer server(ToViewServerOptions(options.server), std::move(run.recorded),
                                    std::move(run.scene));
  ServeUntilStopped(server, options.duration_s);
  return 0;
}

}  // namespace nanoteleop::apps
