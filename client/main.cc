// wheelwear: the command line of the wheelwear service.
#include <exception>
#include <iostream>

#include "client/cli.h"
#include "wheelwear/version.h"

namespace {

int Main(int argc, char** argv) {
  using namespace wheelwear::client;
  GlobalOptions global;
  CLI::App app{"wheelwear: submit wheel wear cases to wheelweard, watch them and fetch results",
               "wheelwear"};
  app.set_version_flag("--version", std::string("wheelwear ") + wheelwear::kVersion);
  app.add_option("--server", global.server,
                 "daemon address host:port (default: $WHEELWEAR_SERVER, else 127.0.0.1:" +
                     std::to_string(wheelwear::kDefaultPort) + ")");
  app.add_option("--timeout", global.timeout_s, "seconds to wait for the daemon")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--token-file", global.token_file,
                 "file holding the bearer token the daemon wants (default: $WHEELWEAR_TOKEN_FILE)");
  app.add_option("--tls-ca", global.tls_ca,
                 "talk TLS to the daemon, trusting this CA certificate (PEM; default: "
                 "$WHEELWEAR_TLS_CA)");
  app.add_option("--tls-cert", global.tls_cert,
                 "with --tls-ca: client certificate (PEM), for a daemon that wants one");
  app.add_option("--tls-key", global.tls_key, "with --tls-cert: its private key (PEM)");
  app.require_subcommand(1);
  // Global options after the subcommand work too (`wheelwear health --server HOST:PORT`): the
  // subcommands made below pass what they do not know up to here.
  app.fallthrough();
  app.footer(
      "Exit codes: 0 ok, 1 the job failed or was cancelled, 2 bad usage or input,\n"
      "3 the server: unreachable, too slow, refused or failed. See docs/cli.md.\n"
      "Example:\n  wheelwear health");
  RegisterServerCommands(app, global);
  RegisterContactCommand(app, global);
  RegisterWheelsetContactCommand(app, global);
  RegisterGeometryCommands(app, global);
  RegisterRunCommand(app);
  RegisterJobCommands(app, global);
  RegisterSweepCommands(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "wheelwear: " << e.what() << "\n";
    return kExitUsage;
  } catch (const CommandError& e) {
    std::cerr << "wheelwear: " << e.message << "\n";
    return e.exit_code;
  }
  return kExitOk;
}

}  // namespace

// What the commands do not turn into an exit code themselves (out of memory, a library's
// exception) ends the CLI with one line rather than std::terminate's abort.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wheelwear: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "wheelwear: internal error\n";
  }
  return wheelwear::client::kExitInternal;
}
