// wheelwear run CASE.json --out DIR: one case, locally, with the same outputs as the daemon's.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "api/engine.h"
#include "api/outputs.h"
#include "base/cores.h"
#include "client/cli.h"
#include "client/run_outputs.h"
#include "wheelwear/v1/names.h"

namespace wheelwear::client {
namespace {

struct RunOptions {
  std::string case_file;
  std::string out_dir;
  bool no_wear = false;
  int threads = 0;  // a life's; 0: the case's life.threads, else the machine's cores
};

// The one line a finished run prints: its outcome and, per wheel, a life's km to its limit or a
// run's lateral dynamics.
void PrintOutcome(const RunOptions& o, const wheelwear::v1::Result& r, const api::CaseFacts& c) {
  std::printf("%s: %s%s;", o.case_file.c_str(), r.status().c_str(),
              r.reason().empty() ? "" : (" (" + r.reason() + ")").c_str());
  if (r.has_life()) {
    std::printf(" %d steps, %u runs;", r.life().steps_size(), r.life().runs());
    for (const auto& k : r.life().km_to_limit()) {
      if (k.has_p50()) {
        std::printf(" %s %.0f km (%s)", wheelwear::v1::WheelName(k.wheel()), k.p50(),
                    k.governing().c_str());
      } else {
        std::printf(" %s beyond %.0f km", wheelwear::v1::WheelName(k.wheel()),
                    c.life_target_distance_m / 1e3);
      }
    }
    std::printf(";");
  } else {
    std::printf(
        " max lateral front %.2f mm, rear %.2f mm; flange contact front %.1f %%, rear %.1f %% of "
        "the time;",
        r.max_abs_lateral_front_m() * 1e3, r.max_abs_lateral_rear_m() * 1e3,
        r.flange_contact_time_fraction_front() * 100, r.flange_contact_time_fraction_rear() * 100);
  }
  std::printf(" outputs in %s\n", o.out_dir.c_str());
}

// The case runs through the engine the daemon's workers use (api/engine.h), and its outputs are
// written from the same messages a fetched job's are.
void RunCase(const RunOptions& o) {
  wheelwear::v1::JobSpec spec;
  if (auto e = api::ParseCaseJson(ReadFileOrThrow(o.case_file), &spec)) {
    throw CommandError{kExitUsage, o.case_file + ": " + *e};
  }
  if (o.no_wear) spec.set_dynamics_only(true);
  const auto case_dir = std::filesystem::path(o.case_file).parent_path();
  InlineCaseFiles(o.case_file, case_dir, &spec);
  // Locally a life uses every core unless told otherwise; its results do not depend on them.
  if (spec.has_life() && (o.threads > 0 || spec.life().threads() == 0)) {
    spec.mutable_life()->set_threads(
        static_cast<std::uint32_t>(o.threads > 0 ? o.threads : base::UsableCores()));
  }
  const api::ProfileFinder profiles = LocalProfileFiles(case_dir);
  api::CaseFacts facts;
  if (wheelwear::Status s = api::DescribeCase(spec, profiles, &facts); !s.ok()) {
    throw CommandError{kExitUsage, o.case_file + ": " + s.message()};
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw CommandError{kExitUsage, "cannot create " + o.out_dir + ": " + ec.message()};

  const bool tty = isatty(STDERR_FILENO) != 0;
  RunRecord record;
  auto sink = [&](wheelwear::v1::JobEvent e) {
    if (tty && e.has_progress()) {
      const auto& p = e.progress();
      std::fprintf(stderr, "\r%s %3.0f%%  ", ProgressBar(p.fraction()).c_str(), p.fraction() * 100);
      if (facts.life_target_distance_m > 0) {
        std::fprintf(stderr, "%.0f km", p.distance_m() / 1e3);
      } else {
        std::fprintf(stderr, "t = %.2f s", p.simulated_time_s());
      }
      std::fflush(stderr);
    }
    record.Add(std::move(e));
    return true;
  };
  api::JobRunOutcome outcome;
  ThrowUnlessOk(api::RunSpec(spec, profiles, sink, &outcome));
  for (const wheelwear::v1::JobEvent& e : outcome.final_events) record.Add(e);
  if (tty) std::fprintf(stderr, "\n");
  WriteOutputs(record, facts, spec, o.out_dir);
  PrintOutcome(o, record.result, facts);
  if (record.result.status() != "completed") {
    throw CommandError{kExitJobFailed, (facts.life_target_distance_m > 0 ? "life" : "run") +
                                           std::string(" stopped: ") + record.result.reason()};
  }
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand("run", "Run a case locally and write its outputs");
  cmd->add_option("CASE", o->case_file, "case file (JSON, the API's JobSpec; docs/cases.md)")
      ->required();
  cmd->add_option("--out", o->out_dir, "output folder")->required();
  cmd->add_flag("--no-wear", o->no_wear, "dynamics only (the thesis' chapter 3 runs)");
  cmd->add_option("--threads", o->threads,
                  "a life case's threads for its samples and operating cases (default: the "
                  "case's life.threads, else every core; the results are the same whatever)")
      ->check(CLI::Range(1, 1024));
  cmd->footer(
      "Writes history.csv (columns with units), summary.json and lateral.svg; with wear also the\n"
      "consecutive profiles of each wheel (profiles/LF_0000.txt, ...), profiles.svg and\n"
      "consecutive.svg.\n"
      "Exit codes: 0 completed, 1 stopped early (the reason is in summary.json), 2 bad input.\n"
      "Examples:\n  wheelwear run examples/thesis/45mph-aar-empty-T.json --out out/45T\n"
      "  wheelwear run examples/thesis/dynamics-45mph-empty.json --no-wear --out out/45");
  cmd->callback([o]() { RunCase(*o); });
}

}  // namespace wheelwear::client
