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

#include <nlohmann/json.hpp>

#include "api/jobspec.h"
#include "base/cores.h"
#include "client/cli.h"
#include "client/run_outputs.h"
#include "sim/profile/builtin.h"

namespace wheelwear::client {
namespace {

struct RunOptions {
  std::string case_file;
  std::string out_dir;
  bool no_wear = false;
  int threads = 0;  // a life's; 0: the case's life.threads, else the machine's cores
};

// A life case: its steps as they come, then its outputs.
void RunLifeCase(const RunOptions& o, const simulation::Case& c, const wheelwear::v1::JobSpec& spec,
                 bool tty) {
  const simulation::LifeResult life =
      simulation::RunLife(c, *c.life, [&](int sample, const simulation::LifeStep& s, double f) {
        if (tty) {
          std::fprintf(stderr, "\r%s %3.0f%%  sample %d, %.0f km", ProgressBar(f).c_str(), f * 100,
                       sample, s.distance_m / 1e3);
          std::fflush(stderr);
        }
        return true;
      });
  if (tty) std::fprintf(stderr, "\n");
  WriteLifeOutputs(life, api::ToResult(life), c, spec, o.out_dir);
  std::printf("%s: %s%s; %zu steps, %d runs;", o.case_file.c_str(),
              simulation::OutcomeName(life.outcome),
              life.reason.empty() ? "" : (" (" + life.reason + ")").c_str(),
              life.samples[0].steps.size(), life.samples[0].runs);
  for (int w = 0; w < 4; ++w) {
    const auto& p = life.km_to_limit[w];
    if (p.p50_m) {
      std::printf(" %s %.0f km (%s)", vehicle::WheelName(w), *p.p50_m / 1e3, p.governing.c_str());
    } else {
      std::printf(" %s beyond %.0f km", vehicle::WheelName(w), c.life->target_distance_m / 1e3);
    }
  }
  std::printf("; outputs in %s\n", o.out_dir.c_str());
  if (!life.completed()) throw CommandError{kExitJobFailed, "life stopped: " + life.reason};
}

void RunCase(const RunOptions& o) {
  wheelwear::v1::JobSpec spec;
  if (auto e = api::ParseCaseJson(ReadFileOrThrow(o.case_file), &spec)) {
    throw CommandError{kExitUsage, o.case_file + ": " + *e};
  }
  if (o.no_wear) spec.set_dynamics_only(true);
  simulation::Case c;
  const auto case_dir = std::filesystem::path(o.case_file).parent_path();
  InlineCaseFiles(o.case_file, case_dir, &spec);
  if (auto e = api::ToCase(spec, LocalProfiles(case_dir), &c)) {
    throw CommandError{kExitUsage, o.case_file + ": " + *e};
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw CommandError{kExitUsage, "cannot create " + o.out_dir + ": " + ec.message()};

  const bool tty = isatty(STDERR_FILENO) != 0;
  if (c.life) {
    // Locally a life uses every core unless told otherwise; its results do not depend on them.
    if (o.threads > 0) {
      c.life->threads = o.threads;
    } else if (spec.life().threads() == 0) {
      c.life->threads = base::UsableCores();
    }
    RunLifeCase(o, c, spec, tty);
    return;
  }
  auto progress = [tty](double t, double fraction) {
    if (tty) {
      std::fprintf(stderr, "\r%s %3.0f%%  t = %.2f s", ProgressBar(fraction).c_str(),
                   fraction * 100, t);
      std::fflush(stderr);
    }
    return true;
  };
  const simulation::CaseResult r = simulation::RunCase(c, progress);
  if (tty) std::fprintf(stderr, "\n");
  WriteRunOutputs(r, api::ToResult(r, !c.dynamics_only), c, spec, o.out_dir);
  std::printf(
      "%s: %s%s; max lateral front %.2f mm, rear %.2f mm; flange contact front %.1f %%, rear "
      "%.1f %% of the time; outputs in %s\n",
      o.case_file.c_str(), simulation::OutcomeName(r.outcome),
      r.reason.empty() ? "" : (" (" + r.reason + ")").c_str(),
      r.summary.max_abs_lateral_front_m * 1e3, r.summary.max_abs_lateral_rear_m * 1e3,
      r.summary.flange_contact_time_fraction_front * 100,
      r.summary.flange_contact_time_fraction_rear * 100, o.out_dir.c_str());
  if (!r.completed()) throw CommandError{kExitJobFailed, "run stopped: " + r.reason};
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
