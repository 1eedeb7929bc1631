// penumbra-bake: the offline pipeline tool. Exit codes: 0 ok, 1 usage, 2 I/O, 3 invalid input,
// 4 internal; every failure prints one line on stderr.
#include "cli_common.h"

#include <cstdio>
#include <exception>
#include <vector>

int main(int argc, char** argv) {
  using namespace penumbra;
  CLI::App app{"penumbra-bake: bake SH irradiance, PRT transfer and wavelet transport"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "penumbra-bake " PENUMBRA_VERSION);

  std::vector<cli::Command> commands;
  commands.push_back(cli::registerIrradiance(app));
  commands.push_back(cli::registerPrt(app));
  commands.push_back(cli::registerInfo(app));
  commands.push_back(cli::registerRelight(app));
  commands.push_back(cli::registerScene(app));
  commands.push_back(cli::registerWavelet(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra-bake: %s (try --help)\n", e.what());
    return 1;
  }
  try {
    for (cli::Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-bake: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-bake: internal error: %s\n", e.what());
    return 4;
  }
  std::fprintf(stderr, "penumbra-bake: no subcommand (try --help)\n");
  return 1;
}
