// penumbra-bake: the offline pipeline tool. Exit codes: 0 ok, 1 usage, 2 I/O, 3 invalid input,
// 4 internal; every failure prints one line on stderr.
#include "cli_common.h"

#include <penumbra/bake/input_file.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <vector>

namespace {

// One line and exit class 4 for an exception that escapes a worker thread or a noexcept frame
// (std::terminate would print two lines and abort).
[[noreturn]] void onTerminate() {
  const char* what = "unknown exception";
  std::string text;
  if (std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      what = "out of memory";
    } catch (const std::exception& x) {
      text = x.what();
      what = text.c_str();
    } catch (...) {
    }
  } else {
    what = "std::terminate called";
  }
  std::fprintf(stderr, "penumbra-bake: internal error: %s\n", what);
  std::_Exit(4);
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace penumbra;
  std::set_terminate(onTerminate);
  CLI::App app{"penumbra-bake: bake SH irradiance, PRT transfer and wavelet transport"};
  app.require_subcommand(1);
  app.set_version_flag("--version", cli::versionText());
  app.fallthrough();  // --confine may follow the subcommand
  std::string confine;
  app.add_option("--confine", confine,
                 "read only files inside the directory tree DIR (symbolic links and '..' "
                 "resolved): meshes, maps, scene files, glTF buffers and images, packs")
      ->type_name("DIR");

  std::vector<cli::Command> commands;
  commands.push_back(cli::registerIrradiance(app));
  commands.push_back(cli::registerPrt(app));
  commands.push_back(cli::registerInfo(app));
  commands.push_back(cli::registerRelight(app));
  commands.push_back(cli::registerScene(app));
  commands.push_back(cli::registerMerge(app));
  commands.push_back(cli::registerWavelet(app));
  commands.push_back(cli::registerExportGltf(app));
  commands.push_back(cli::registerInverseLighting(app));
  commands.push_back(cli::registerReshade(app));
  commands.push_back(cli::registerReflectanceField(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra-bake: %s (try --help)\n", oneLine(e.what()).c_str());
    return 1;
  }
  if (core::Status s = bake::setInputRoot(confine); !s) return cli::reportFailure(s);
  try {
    for (cli::Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "penumbra-bake: out of memory\n");
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra-bake: internal error: %s\n", oneLine(e.what()).c_str());
    return 4;
  } catch (...) {
    std::fprintf(stderr, "penumbra-bake: internal error: unknown exception\n");
    return 4;
  }
  std::fprintf(stderr, "penumbra-bake: no subcommand (try --help)\n");
  return 1;
}
