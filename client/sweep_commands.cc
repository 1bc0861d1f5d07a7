// Sweeps on the daemon: `sweep SWEEP.json` submits one, `sweep-status SWEEP` reports it with the
// combined result table (docs/cli.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include "api/jobspec.h"
#include "client/call.h"
#include "client/cli.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;

constexpr v1::Wheel kWheels[] = {v1::WHEEL_LF, v1::WHEEL_RF, v1::WHEEL_LR, v1::WHEEL_RR};

// The sweep file: the JSON form of SubmitSweepRequest, whose "base" is a case as in a case file;
// or "base_file", a case file's path relative to the sweep file.
v1::SubmitSweepRequest ReadSweepFile(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(ReadFileOrThrow(path), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw CommandError{kExitUsage, path + ": not a JSON object"};
  }
  if (j.contains("base_file")) {
    if (j.contains("base")) throw CommandError{kExitUsage, path + ": give base or base_file"};
    if (!j["base_file"].is_string()) {
      throw CommandError{kExitUsage, path + ": base_file: must be a path"};
    }
    const auto file = std::filesystem::path(path).parent_path() / j["base_file"].get<std::string>();
    j["base"] = nlohmann::json::parse(ReadFileOrThrow(file.string()), nullptr, false);
    if (j["base"].is_discarded()) {
      throw CommandError{kExitUsage, file.string() + ": not valid JSON"};
    }
    j.erase("base_file");
  }
  if (!j.contains("base")) throw CommandError{kExitUsage, path + ": base: is missing"};
  const std::string base = j["base"].dump();
  j.erase("base");
  // The rest first (parsing a message replaces it), then the base as a case file is read.
  v1::SubmitSweepRequest request;
  const auto status = google::protobuf::util::JsonStringToMessage(j.dump(), &request);
  if (!status.ok()) {
    throw CommandError{kExitUsage, path + ": " + std::string(status.message())};
  }
  if (auto error = api::ParseCaseJson(base, request.mutable_base())) {
    throw CommandError{kExitUsage, path + ": base." + *error};
  }
  InlineCaseFiles(path, std::filesystem::path(path).parent_path(), request.mutable_base());
  return request;
}

bool Ended(v1::JobState s) {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED ||
         s == v1::JOB_STATE_CANCELLED || s == v1::JOB_STATE_STOPPED;
}

// The combined result table: one row per combination, relative wear rate and profile changes
// per wheel.
std::string ResultCsv(const v1::Sweep& sweep) {
  std::string out = "job_id";
  for (const auto& p : sweep.parameter_paths()) out += "," + p;
  out += ",state";
  for (v1::Wheel w : kWheels) {
    out += std::string(",relative_wear_rate_") + WheelName(w) + ",profile_changes_" + WheelName(w);
  }
  out += "\n";
  for (const auto& j : sweep.jobs()) {
    out += j.job_id();
    for (const auto& p : sweep.parameter_paths()) {
      const auto it = j.values().find(p);
      out += "," + (it == j.values().end() ? std::string() : it->second);
    }
    out += std::string(",") + JobStateName(j.state());
    for (v1::Wheel w : kWheels) {
      const v1::WheelResult* found = nullptr;
      for (const auto& r : j.wheels()) {
        if (r.wheel() == w) found = &r;
      }
      if (found == nullptr) {
        out += ",,";
      } else {
        char cell[64];
        std::snprintf(cell, sizeof cell, ",%.6g,%u", found->relative_wear_rate(),
                      found->profile_changes());
        out += cell;
      }
    }
    out += "\n";
  }
  return out;
}

nlohmann::json SweepJson(const v1::Sweep& sweep) {
  nlohmann::json counts = nlohmann::json::object();
  for (const auto& [k, v] : sweep.state_counts()) counts[k] = v;
  nlohmann::json jobs = nlohmann::json::array();
  for (const auto& j : sweep.jobs()) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : j.values()) values[k] = v;
    nlohmann::json wheels = nlohmann::json::object();
    for (const auto& r : j.wheels()) {
      wheels[WheelName(r.wheel())] = {{"relative_wear_rate", r.relative_wear_rate()},
                                      {"profile_changes", r.profile_changes()}};
    }
    jobs.push_back({{"job_id", j.job_id()},
                    {"values", values},
                    {"state", JobStateName(j.state())},
                    {"progress", j.progress()},
                    {"error", j.error()},
                    {"wheels", wheels}});
  }
  return {{"sweep_id", sweep.sweep_id()},
          {"job_ids", sweep.job_ids()},
          {"state_counts", counts},
          {"progress", sweep.progress()},
          {"jobs", jobs}};
}

void PrintSweep(const v1::Sweep& sweep) {
  std::printf("sweep %s: %d jobs, %.0f%% done;", sweep.sweep_id().c_str(), sweep.jobs_size(),
              100.0 * sweep.progress());
  for (const auto& [k, v] : sweep.state_counts()) std::printf(" %s %u", k.c_str(), v);
  std::printf("\n\n");
  std::fputs(ResultCsv(sweep).c_str(), stdout);
}

v1::Sweep GetSweep(const Call& call, const std::string& id) {
  v1::GetSweepRequest request;
  request.set_sweep_id(id);
  return call.Unary(&v1::Wheelwear::Stub::GetSweep, request);
}

// Polls until every job has ended; returns the last view.
v1::Sweep WaitForSweep(const Call& call, const std::string& id, bool quiet) {
  std::string last_line;
  while (true) {
    v1::Sweep sweep = GetSweep(call, id);
    bool all_ended = true;
    for (const auto& j : sweep.jobs()) all_ended = all_ended && Ended(j.state());
    char line[64];
    std::snprintf(line, sizeof line, "%5.1f%% ", 100.0 * sweep.progress());
    std::string text = line;
    for (const char* state : {"QUEUED", "RUNNING", "SUCCEEDED", "STOPPED", "FAILED", "CANCELLED"}) {
      const auto it = sweep.state_counts().find(state);
      if (it != sweep.state_counts().end()) {
        text += " " + it->first + " " + std::to_string(it->second);
      }
    }
    if (!quiet && text != last_line) {  // a line when something changed
      std::printf("%s\n", text.c_str());
      std::fflush(stdout);
    }
    last_line = text;
    if (all_ended) return sweep;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}

int ExitCodeOf(const v1::Sweep& sweep) {
  for (const auto& j : sweep.jobs()) {
    if (j.state() != v1::JOB_STATE_SUCCEEDED) return kExitJobFailed;
  }
  return kExitOk;
}

struct SweepOptions {
  std::string file;
  std::vector<std::string> labels;
  std::string request_id;
  bool wait = false;
  bool json = false;
  std::string csv;
};

void WriteCsv(const std::string& path, const v1::Sweep& sweep) {
  std::ofstream out(path);
  out << ResultCsv(sweep);
  if (!out) throw CommandError{kExitUsage, "--csv: cannot write " + path};
}

}  // namespace

void RegisterSweepCommands(CLI::App& app, const GlobalOptions& global) {
  auto so = std::make_shared<SweepOptions>();
  auto* sweep = app.add_subcommand(
      "sweep", "Submit a parameter sweep: one job per combination of the parameters' values");
  sweep->add_option("file", so->file, "sweep file (JSON, docs/cases.md)")->required();
  sweep->add_option("--label", so->labels, "key=value on every job, repeatable");
  sweep->add_option("--request-id", so->request_id,
                    "retrying with the same id returns the sweep it created");
  sweep->add_flag("--wait", so->wait, "then wait until every job has ended and print the table");
  sweep->add_option("--csv", so->csv, "with --wait: write the result table to this CSV file");
  sweep->add_flag("--json", so->json, "print {\"sweep_id\": ..., \"job_ids\": [...]}");
  sweep->footer(
      "Example:\n  wheelwear sweep examples/sweeps/thesis-speeds.json --wait --csv table.csv\n"
      "Exit codes: 0 submitted (with --wait: every job succeeded), 1 a job did not succeed,\n"
      "2 bad sweep file (the line names the field), 3 server unreachable.");
  sweep->callback([&global, so]() {
    v1::SubmitSweepRequest request = ReadSweepFile(so->file);
    AddLabels(so->labels, request.mutable_labels());
    if (!so->request_id.empty()) request.set_client_request_id(so->request_id);
    Call call = Connect(global);
    v1::Sweep created;
    if (grpc::Status s = call.Try(&v1::Wheelwear::Stub::SubmitSweep, request, &created); !s.ok()) {
      if (s.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
        throw CommandError{kExitUsage, so->file + ": " + s.error_message()};
      }
      call.Fail(s);
    }
    if (so->json) {
      std::cout
          << nlohmann::json{{"sweep_id", created.sweep_id()}, {"job_ids", created.job_ids()}}.dump()
          << std::endl;
    } else {
      std::printf("%s (%d jobs)\n", created.sweep_id().c_str(), created.job_ids_size());
      std::fflush(stdout);
    }
    if (so->wait) {
      const v1::Sweep done = WaitForSweep(call, created.sweep_id(), so->json);
      if (!so->json) PrintSweep(done);
      if (!so->csv.empty()) WriteCsv(so->csv, done);
      if (const int code = ExitCodeOf(done); code != kExitOk) {
        throw CommandError{code, "sweep " + created.sweep_id() + ": not every job succeeded"};
      }
    }
  });

  auto st = std::make_shared<SweepOptions>();
  auto* status = app.add_subcommand(
      "sweep-status", "A sweep's jobs: counts per state, progress and the combined result table");
  status->add_option("sweep", st->file, "sweep id")->required();
  status->add_flag("--json", st->json, "one JSON object (sweep_id, job_ids, state_counts, jobs)");
  status->add_option("--csv", st->csv, "write the result table to this CSV file");
  status->add_flag("--wait", st->wait, "wait until every job has ended");
  status->footer("Example:\n  wheelwear sweep-status s-0123456789ab --csv table.csv");
  status->callback([&global, st]() {
    Call call = Connect(global);
    const v1::Sweep view = st->wait ? WaitForSweep(call, st->file, true) : GetSweep(call, st->file);
    if (st->json) {
      std::cout << SweepJson(view).dump() << "\n";
    } else {
      PrintSweep(view);
    }
    if (!st->csv.empty()) WriteCsv(st->csv, view);
  });
}

}  // namespace wheelwear::client
