// The wheelwear command line: shared options, exit codes, and the registration of each group of
// commands. Every command prints errors as one line on stderr, "wheelwear: <what was wrong>".
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "api/jobspec.h"
#include "base/status.h"

namespace wheelwear::client {

// Exit codes (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitJobFailed = 1,    // the job failed or was cancelled
  kExitUsage = 2,        // bad usage or input
  kExitUnreachable = 3,  // server unreachable or refused the call
  kExitInternal = 70,    // a bug: an exception no command turned into one of the above
};

struct GlobalOptions {
  std::optional<std::string> server;  // --server, else $WHEELWEAR_SERVER, else the default
  double timeout_s = 10.0;
  // --token-file (else $WHEELWEAR_TOKEN_FILE): a bearer token sent with every call.
  std::string token_file;
  // --tls-ca (else $WHEELWEAR_TLS_CA): talk TLS, trusting this CA; with --tls-cert and --tls-key,
  // present a client certificate.
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
};

// Raised by a command to end with a code and one line on stderr.
struct CommandError {
  int exit_code;
  std::string message;
};

// The one mapping of an in-process call's status (api/) to the CLI's exit codes: the user's
// input (invalid, not answerable, not found, already there) exits 2 with the status' message,
// anything else 70. Returns if `status` is OK, else throws CommandError.
void ThrowUnlessOk(const wheelwear::Status& status);

// The whole file, or CommandError{kExitUsage, "cannot read PATH"}.
std::string ReadFileOrThrow(const std::string& path);

// Profile files of any format beside a local case (names relative to the case file's folder).
api::ProfileFinder LocalProfileFiles(const std::filesystem::path& case_dir);

// A case's route file (route.file, relative to the case file's folder) read into the spec;
// a bad one throws CommandError (exit 2) naming `case_file`.
void InlineCaseFiles(const std::string& case_file, const std::filesystem::path& case_dir,
                     wheelwear::v1::JobSpec* spec);

// The options by which `geometry` and `wheelset-contact` name a wheelset's profiles and its
// track: the profiles (both sides, or each side's own), the track set-up and its overrides.
struct WheelsetOptions {
  std::string wheel = "aar-1in20";
  std::string rail = "rail-132re";
  std::string left_wheel, right_wheel, left_rail, right_rail;
  std::string setup = "thesis";  // or "en"
  std::optional<double> cant_rad, gauge_m, gauge_depth_m, flange_back_m, radius_m;
  // Each side's profile argument: its own, or the one for both sides.
  const std::string& Wheel(bool left) const;
  const std::string& Rail(bool left) const;
  // The track as the API takes it: the set-up with the overrides given.
  wheelwear::v1::TrackGeometry Track() const;
  // The four profiles as a request carries them (left and right wheel, left and right rail):
  // built-ins by name, files inline, other names as stored names (api::ProfileRefOf).
  // In process (`local`), a name that is neither a built-in nor a file is refused here. Errors
  // name the request's field (left_wheel, ...): see InOptionWords.
  void SetProfiles(bool local, wheelwear::v1::ProfileRef* left_wheel,
                   wheelwear::v1::ProfileRef* right_wheel, wheelwear::v1::ProfileRef* left_rail,
                   wheelwear::v1::ProfileRef* right_rail) const;
  // A request's error in the command's words: a leading field path that one of these options
  // sets ("left_wheel.name: ...", "track.rail_gauge_m: ...") named as the option.
  std::string InOptionWords(const std::string& message) const;
  // Runs a command of these options, its errors in their words (InOptionWords).
  void RunInOptionWords(const std::function<void()>& command) const;
};
void AddWheelsetOptions(CLI::App* command, WheelsetOptions* o);

// "[#########                     ]": a progress bar of `width` cells for a fraction in [0, 1].
std::string ProgressBar(double fraction, int width = 30);

void RegisterServerCommands(CLI::App& app, const GlobalOptions& global);
void RegisterContactCommand(CLI::App& app, const GlobalOptions& global);
void RegisterWheelsetContactCommand(CLI::App& app, const GlobalOptions& global);
void RegisterGeometryCommands(CLI::App& app, const GlobalOptions& global);
void RegisterRunCommand(CLI::App& app);
void RegisterJobCommands(CLI::App& app, const GlobalOptions& global);
void RegisterSweepCommands(CLI::App& app, const GlobalOptions& global);

}  // namespace wheelwear::client
