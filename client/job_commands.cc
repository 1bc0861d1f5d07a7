// Commands about jobs on the daemon: submit, watch, show, jobs, cancel, result, fetch.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <thread>

#include <google/protobuf/util/time_util.h>
#include <nlohmann/json.hpp>

#include "api/jobspec.h"
#include "api/outputs.h"
#include "api/profiles.h"
#include "client/call.h"
#include "client/cli.h"
#include "client/connection.h"
#include "client/run_outputs.h"
#include "client/summary.h"
#include "client/svg_plot.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::client {
namespace {

namespace v1 = wheelwear::v1;

// The profiles named by files next to the case (not built-ins) travel inline: the daemon cannot
// read the client's files.
void InlineLocalProfiles(const std::filesystem::path& case_dir, v1::JobSpec* spec) {
  const api::ProfileFinder files = LocalProfileFiles(case_dir);
  for (const api::MutableSpecProfile& s : api::SpecProfiles(spec)) {
    v1::ProfileRef* ref = s.ref;
    if (ref->ref_case() != v1::ProfileRef::kName || api::IsBuiltinProfile(ref->name())) continue;
    if (auto p = files(ref->name(), api::KindToProto(s.kind))) {
      *ref->mutable_inline_() = std::move(*p);
    }  // else perhaps stored on the server
  }
}

nlohmann::json JobJson(const v1::Job& j) {
  using google::protobuf::util::TimeUtil;
  nlohmann::json labels = nlohmann::json::object();
  for (const auto& [k, v] : j.labels()) labels[k] = v;
  return {{"job_id", j.job_id()},
          {"state", JobStateName(j.state())},
          {"progress", j.progress()},
          {"error", j.error()},
          {"labels", labels},
          {"created_at", TimeUtil::ToString(j.created_at())},
          {"stored_bytes", j.stored_bytes()}};
}

// A result event's JSON: the wheels of summary.json.
nlohmann::json ResultJson(const v1::Result& r) {
  nlohmann::json wheels = nlohmann::json::object();
  for (const auto& x : r.wheels()) {
    wheels[WheelName(x.wheel())] = {{"profile_changes", x.profile_changes()},
                                    {"volume_m3", x.volume_m3()},
                                    {"wear_rate_m3_per_m", x.wear_rate_m3_per_m()}};
  }
  return {{"status", r.status()},
          {"reason", r.reason()},
          {"simulated_time_s", r.simulated_time_s()},
          {"distance_m", r.distance_m()},
          {"wheels", wheels}};
}

// Profiles a stored job names, from the server (the api/ calls take built-ins first).
api::ProfileFinder ServerProfiles(const Call& call) {
  return [&call](const std::string& name, v1::ProfileKind) -> std::optional<v1::Profile> {
    v1::GetProfileRequest request;
    request.set_name(name);
    v1::Profile stored;
    if (!call.Try(&v1::Wheelwear::Stub::GetProfile, request, &stored).ok()) return std::nullopt;
    return stored;
  };
}

v1::Job GetJob(const Call& call, const std::string& id) {
  v1::GetJobRequest request;
  request.set_job_id(id);
  return call.Unary(&v1::Wheelwear::Stub::GetJob, request);
}

// A stored job's wheels measured as its case gauges them.
std::unique_ptr<api::WheelGauge> JobGauge(const Call& call, const v1::Job& job) {
  std::unique_ptr<api::WheelGauge> gauge;
  if (wheelwear::Status s = api::WheelGauge::Make(job.spec(), ServerProfiles(call), &gauge);
      !s.ok()) {
    throw CommandError{kExitUnreachable, "job " + job.job_id() + ": " + s.message()};
  }
  return gauge;
}

// A wheel's stored profiles, streamed in chunks (any size; GetWearHistory is one message).
v1::WearHistory ReadWearHistory(const Call& call, const v1::GetWearHistoryRequest& request) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 10 * call.timeout);
  auto reader = call.stub->StreamWearHistory(&context, request);
  v1::WearHistory all;
  v1::WearHistory chunk;
  while (reader->Read(&chunk)) {
    all.set_job_id(chunk.job_id());
    all.set_wheel(chunk.wheel());
    for (auto& s : *chunk.mutable_snapshots()) *all.add_snapshots() = std::move(s);
  }
  if (grpc::Status s = reader->Finish(); !s.ok()) call.Fail(s);
  return all;
}

// A wear run's depth along each wheel's profile, each message checked to follow the ones before
// it. A run stored by an older daemon has none: then wear_depth.csv is left out, with a note.
void ReadWearDepth(const Call& call, const std::string& job_id,
                   std::vector<v1::WearDepth>* depths) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + 10 * call.timeout);
  v1::GetWearDepthRequest request;
  request.set_job_id(job_id);
  auto reader = call.stub->GetWearDepth(&context, request);
  v1::WearDepth d;
  std::optional<std::string> error;
  while (!error && reader->Read(&d)) error = api::AddWearDepth(d, depths);
  if (error) {
    context.TryCancel();
    throw CommandError{kExitUnreachable, "job " + job_id + ": its wear depth: " + *error};
  }
  const grpc::Status s = reader->Finish();
  if (s.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
    std::fprintf(stderr, "note: %s; wear_depth.csv is not written\n", s.error_message().c_str());
    return;
  }
  if (!s.ok()) call.Fail(s);
}

// What `wheelwear run` would hold at the end of the job's run, read back from the daemon: its
// result, its time history and, for wear runs and lives, every profile of every wheel (a life's
// one per step) and a run's wear depth.
RunRecord StoredRecord(const Call& call, const v1::Job& job, const v1::Result& result) {
  RunRecord r;
  r.result = result;
  if (!result.has_life()) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + 10 * call.timeout);
    v1::GetTimeHistoryRequest request;
    request.set_job_id(job.job_id());
    auto reader = call.stub->GetTimeHistory(&context, request);
    v1::HistoryChunk chunk;
    while (reader->Read(&chunk)) r.AddHistory(chunk);
    if (grpc::Status s = reader->Finish(); !s.ok()) call.Fail(s);
    if (result.wheels_size() > 0) ReadWearDepth(call, job.job_id(), &r.wear_depth);
  }
  std::vector<v1::Wheel> wheels;
  if (result.has_life()) {
    wheels = {v1::WHEEL_LF, v1::WHEEL_RF, v1::WHEEL_LR, v1::WHEEL_RR};
  } else {
    for (const auto& w : result.wheels()) wheels.push_back(w.wheel());
  }
  for (const v1::Wheel w : wheels) {
    v1::GetWearHistoryRequest h;
    h.set_job_id(job.job_id());
    h.set_wheel(w);
    v1::WearHistory history = ReadWearHistory(call, h);
    for (auto& snap : *history.mutable_snapshots()) r.snapshots.push_back(std::move(snap));
  }
  return r;
}

// A stored job's case as it ran, its defaults resolved (summary.json and the plots need it).
api::CaseFacts JobFacts(const Call& call, const v1::Job& job) {
  api::CaseFacts facts;
  if (wheelwear::Status s = api::DescribeCase(job.spec(), ServerProfiles(call), &facts); !s.ok()) {
    throw CommandError{kExitUnreachable, "job " + job.job_id() + ": " + s.message()};
  }
  return facts;
}

void PrintResult(const v1::Result& r) {
  std::printf("%s after %.2f s (%.1f m)%s%s\n", r.status().c_str(), r.simulated_time_s(),
              r.distance_m(), r.reason().empty() ? "" : ": ", r.reason().c_str());
  if (r.wheels_size() == 0) return;
  std::printf("wheel  changes  volume_mm3  wear_rate_mm3_per_m  relative_wear_rate\n");
  for (const auto& x : r.wheels()) {
    std::printf("%-5s  %7u  %10.3f  %19.5f  %18.4g\n", WheelName(x.wheel()), x.profile_changes(),
                x.volume_m3() * 1e9, x.wear_rate_m3_per_m() * 1e9, x.relative_wear_rate());
  }
}

int ExitCodeOf(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED ? kExitOk : kExitJobFailed;
}

// Streams a job's events until it ends; reconnects after a dropped stream from the last seq seen.
// Returns the final state.
// A life job's steps as `watch` shows them: each wheel's profile measured as it comes, and once
// the four of a step are in, the measure nearest its limit.
class LifeSteps {
 public:
  explicit LifeSteps(std::unique_ptr<api::WheelGauge> gauge) : gauge_(std::move(gauge)) {}

  // The line to print after this snapshot, or "".
  std::string Add(const v1::ProfileSnapshot& s) {
    const int w = static_cast<int>(s.wheel()) - 1;
    if (w < 0 || w > 3) return "";
    v1::WheelMeasures m;
    margins_[w].reset();
    if (gauge_->Measure(s, &m)) margins_[w] = gauge_->NearestLimit(m);
    if (w != 3) return "";
    int nearest = -1;
    for (int k = 0; k < 4; ++k) {
      if (margins_[k] && (nearest < 0 || margins_[k]->margin_m < margins_[nearest]->margin_m)) {
        nearest = k;
      }
    }
    char line[200];
    if (nearest < 0) {
      std::snprintf(line, sizeof line, "step %u at %.0f km", s.sequence(), s.distance_m() / 1e3);
    } else {
      const api::WheelGauge::Margin& n = *margins_[nearest];
      std::snprintf(line, sizeof line,
                    "step %u at %.0f km: nearest limit %s %s %.2f mm (limit %.2f mm)", s.sequence(),
                    s.distance_m() / 1e3, WheelName(static_cast<v1::Wheel>(nearest + 1)),
                    n.measure.c_str(), n.value_m * 1e3, n.limit_m * 1e3);
    }
    return line;
  }

 private:
  std::unique_ptr<api::WheelGauge> gauge_;
  std::optional<api::WheelGauge::Margin> margins_[4];
};

v1::JobState Watch(const GlobalOptions& global, const std::string& job_id, bool json) {
  Call call = Connect(global);
  std::optional<LifeSteps> life;
  if (!json) {
    const v1::Job job = GetJob(call, job_id);
    if (job.spec().has_life()) life.emplace(JobGauge(call, job));
  }
  std::uint64_t after = 0;
  v1::JobState final_state = v1::JOB_STATE_UNSPECIFIED;
  int snapshots = 0;
  // On a terminal the progress is one line redrawn in place; elsewhere (a pipe, a file) plain
  // lines without control characters.
  const bool tty = isatty(STDOUT_FILENO) != 0;
  bool bar_shown = false;
  auto end_bar = [&] {
    if (bar_shown) std::printf("\n");
    bar_shown = false;
  };
  // A dropped stream (a restart of the daemon, a network cut) is resumed from the last seq seen,
  // retrying with a growing pause for up to --timeout after the drop.
  auto give_up_at = std::chrono::steady_clock::now() + call.timeout;
  std::chrono::milliseconds pause(100);
  for (;;) {
    grpc::ClientContext context;
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    request.set_after_seq(after);
    // The CLI shows snapshots, not their points; a life job's it measures.
    request.set_omit_profile_points(!life.has_value());
    auto reader = call.stub->WatchJob(&context, request);
    v1::JobEvent e;
    while (reader->Read(&e)) {
      after = e.seq();
      pause = std::chrono::milliseconds(100);
      if (json) {
        nlohmann::json j = {{"seq", e.seq()}};
        if (e.has_progress()) {
          const auto& p = e.progress();
          j["type"] = "progress";
          j["simulated_time_s"] = p.simulated_time_s();
          j["distance_m"] = p.distance_m();
          j["fraction"] = p.fraction();
          j["eta_s"] = p.eta_s();
          j["profile_changes"] = {{"LF", p.profile_changes().lf()},
                                  {"RF", p.profile_changes().rf()},
                                  {"LR", p.profile_changes().lr()},
                                  {"RR", p.profile_changes().rr()}};
        } else if (e.has_snapshot()) {
          j["type"] = "snapshot";
          j["wheel"] = WheelName(e.snapshot().wheel());
          j["sequence"] = e.snapshot().sequence();
          j["distance_m"] = e.snapshot().distance_m();
          j["wear_volume_m3"] = e.snapshot().wear_volume_m3();
        } else if (e.has_state()) {
          j["type"] = "state";
          j["state"] = JobStateName(e.state().state());
          j["reason"] = e.state().reason();
        } else if (e.has_history()) {
          j["type"] = "history";
          j["columns"] = e.history().columns_size();
          j["rows"] = e.history().columns_size() > 0
                          ? e.history().values_size() / e.history().columns_size()
                          : 0;
        } else if (e.has_wear_depth()) {
          j["type"] = "wear_depth";
          j["wheel"] = WheelName(e.wear_depth().wheel());
          j["first_element"] = e.wear_depth().first_element();
          j["elements"] = e.wear_depth().y_m_size();
        } else if (e.has_result()) {
          j["type"] = "result";
          j["result"] = ResultJson(e.result());
        }
        std::cout << j.dump() << std::endl;
      } else if (e.has_progress()) {
        const auto& p = e.progress();
        char line[200];
        if (life) {
          std::snprintf(line, sizeof line, "%5.1f%%  %.0f km  step %u  eta %.0f s",
                        100.0 * p.fraction(), p.distance_m() / 1e3, p.profile_changes().lf(),
                        p.eta_s());
        } else {
          std::snprintf(line, sizeof line,
                        "%5.1f%%  t %.2f s  %.0f m  changes LF %u RF %u LR %u RR %u  eta %.0f s",
                        100.0 * p.fraction(), p.simulated_time_s(), p.distance_m(),
                        p.profile_changes().lf(), p.profile_changes().rf(),
                        p.profile_changes().lr(), p.profile_changes().rr(), p.eta_s());
        }
        if (tty) {
          std::printf("\r%s %s\x1b[K", ProgressBar(p.fraction()).c_str(), line);
          bar_shown = true;
        } else {
          std::printf("%s\n", line);
        }
        std::fflush(stdout);
      } else if (e.has_snapshot()) {
        ++snapshots;
        if (life) {
          if (const std::string line = life->Add(e.snapshot()); !line.empty()) {
            end_bar();
            std::printf("%s\n", line.c_str());
            std::fflush(stdout);
          }
        }
      } else if (e.has_state()) {
        end_bar();
        std::printf("%s%s%s\n", JobStateName(e.state().state()),
                    e.state().reason().empty() ? "" : ": ", e.state().reason().c_str());
        std::fflush(stdout);
      } else if (e.has_result()) {
        end_bar();
        std::printf("%d profile snapshots stored\n", snapshots);
        PrintResult(e.result());
      }
      if (e.has_state()) final_state = e.state().state();
    }
    const grpc::Status status = reader->Finish();
    end_bar();
    if (status.ok()) return final_state;
    // A daemon that stops ends its streams with UNAVAILABLE, or CANCELLED when the stop cuts
    // the call short (the CLI never cancels a watch itself): both are drops to resume from.
    if (status.error_code() != grpc::StatusCode::UNAVAILABLE &&
        status.error_code() != grpc::StatusCode::CANCELLED) {
      call.Fail(status);
    }
    const auto now = std::chrono::steady_clock::now();
    if (pause == std::chrono::milliseconds(100)) give_up_at = now + call.timeout;  // a new drop
    if (now >= give_up_at) {
      throw CommandError{kExitUnreachable, "server " + call.address +
                                               " went away while watching and did not come back "
                                               "within --timeout: " +
                                               status.error_message()};
    }
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(pause, give_up_at - now));
    pause = std::min(pause * 2, std::chrono::milliseconds(2000));
  }
}

struct SubmitOptions {
  std::string case_file;
  std::vector<std::string> labels;
  std::string request_id;
  bool watch = false;
  bool json = false;
};

struct JobOptions {
  std::string job_id;
  bool json = false;
};

struct FetchOptions {
  std::string job_id;
  std::string out_dir;
};

struct HistoryOptions {
  std::string job_id;
  std::string wheel;
  std::string format = "csv";
  std::string plot;
  bool measures = false;
};

// `history JOB --measures`: every stored profile of the wheels measured as the case gauges them
// (Sh, Sd, qR, the hollow against the wheel's new profile, the vertical flange), by distance run: a
// life job's mileage.
void PrintMeasures(const Call& call, const HistoryOptions& o) {
  const v1::Job job = GetJob(call, o.job_id);
  const std::unique_ptr<api::WheelGauge> gauge = JobGauge(call, job);
  const std::span<const char* const> keys = api::MeasureKeys();
  nlohmann::json all = nlohmann::json::array();
  if (o.format == "csv") {
    std::printf("wheel,sequence,distance_m,wear_volume_m3");
    for (const char* key : keys) std::printf(",%s", key);
    std::printf("\n");
  }
  for (const char* name : {"LF", "RF", "LR", "RR"}) {
    if (!o.wheel.empty() && o.wheel != name) continue;
    v1::GetWearHistoryRequest request;
    request.set_job_id(o.job_id);
    v1::Wheel wheel = v1::WHEEL_UNSPECIFIED;
    v1::Wheel_Parse(std::string("WHEEL_") + name, &wheel);
    request.set_wheel(wheel);
    const v1::WearHistory history = ReadWearHistory(call, request);
    for (const auto& x : history.snapshots()) {
      v1::WheelMeasures m;
      const bool ok = gauge->Measure(x, &m);
      const std::vector<double> values = ok ? api::MeasureValues(m) : std::vector<double>();
      if (o.format == "json") {
        nlohmann::json row = {{"wheel", name},
                              {"sequence", x.sequence()},
                              {"distance_m", x.distance_m()},
                              {"wear_volume_m3", x.wear_volume_m3()}};
        for (size_t k = 0; k < values.size(); ++k) row[keys[k]] = values[k];
        all.push_back(row);
      } else {
        std::printf("%s,%u,%.9g,%.9g", name, x.sequence(), x.distance_m(), x.wear_volume_m3());
        for (size_t k = 0; k < keys.size(); ++k) {
          if (ok) {
            std::printf(",%.9g", values[k]);
          } else {
            std::printf(",");
          }
        }
        std::printf("\n");
      }
    }
  }
  if (o.format == "json") std::cout << all.dump() << "\n";
}

struct UploadOptions {
  std::string file;
  std::string name;
  std::string kind;
  bool overwrite = false;
};

struct ListOptions {
  std::string state;
  std::string sweep;
  std::vector<std::string> labels;
  bool json = false;
};

}  // namespace

void RegisterJobCommands(CLI::App& app, const GlobalOptions& global) {
  auto so = std::make_shared<SubmitOptions>();
  auto* submit = app.add_subcommand("submit", "Submit a case file as a job to the daemon");
  submit->add_option("case", so->case_file, "case file (JSON, docs/cases.md)")->required();
  submit->add_option("--label", so->labels, "key=value, repeatable");
  submit->add_option("--request-id", so->request_id,
                     "retrying with the same id returns the job it created");
  submit->add_flag("--watch", so->watch, "then watch it until it ends");
  submit->add_flag("--json", so->json, "print {\"job_id\": ...} (and JSON events with --watch)");
  submit->footer(
      "Example:\n  wheelwear submit examples/quickstart.json --label fleet=ore --watch\n"
      "Exit codes: 0 submitted (with --watch: succeeded), 1 the job did not succeed,\n"
      "2 bad case (the line names the field), 3 server unreachable.");
  submit->callback([&global, so]() {
    v1::SubmitJobRequest request;
    if (auto error = api::ParseCaseJson(ReadFileOrThrow(so->case_file), request.mutable_spec())) {
      throw CommandError{kExitUsage, so->case_file + ": " + *error};
    }
    const auto dir = std::filesystem::path(so->case_file).parent_path();
    InlineCaseFiles(so->case_file, dir, request.mutable_spec());
    InlineLocalProfiles(dir, request.mutable_spec());
    AddLabels(so->labels, request.mutable_labels());
    request.set_client_request_id(so->request_id);
    Call call = Connect(global);
    v1::Job job;
    if (grpc::Status s = call.Try(&v1::Wheelwear::Stub::SubmitJob, request, &job); !s.ok()) {
      if (s.error_code() == grpc::StatusCode::INVALID_ARGUMENT) {
        throw CommandError{kExitUsage, so->case_file + ": " + s.error_message()};
      }
      call.Fail(s);
    }
    if (so->json) {
      std::cout << nlohmann::json{{"job_id", job.job_id()}}.dump() << std::endl;
    } else {
      std::cout << job.job_id() << std::endl;
    }
    if (so->watch) {
      const int code = ExitCodeOf(Watch(global, job.job_id(), so->json));
      if (code != kExitOk) throw CommandError{code, "job " + job.job_id() + " did not succeed"};
    }
  });

  auto wo = std::make_shared<JobOptions>();
  auto* watch = app.add_subcommand("watch", "Stream a job's progress until it ends");
  watch->add_option("job", wo->job_id, "job id")->required();
  watch->add_flag("--json", wo->json, "one JSON object per event (seq, type, ...)");
  watch->footer("Example:\n  wheelwear watch j-0123456789ab\nExit codes: 0 succeeded, 1 not.");
  watch->callback([&global, wo]() {
    const v1::JobState state = Watch(global, wo->job_id, wo->json);
    if (ExitCodeOf(state) != kExitOk) {
      throw CommandError{kExitJobFailed, "job " + wo->job_id + " is " + JobStateName(state)};
    }
  });

  auto ho = std::make_shared<JobOptions>();
  auto* show = app.add_subcommand("show", "A job's state and progress");
  show->add_option("job", ho->job_id, "job id")->required();
  show->add_flag("--json", ho->json, "one JSON object");
  show->footer("Example:\n  wheelwear show j-0123456789ab --json");
  show->callback([&global, ho]() {
    v1::GetJobRequest request;
    request.set_job_id(ho->job_id);
    const v1::Job job = Connect(global).Unary(&v1::Wheelwear::Stub::GetJob, request);
    if (ho->json) {
      std::cout << JobJson(job).dump() << "\n";
    } else {
      std::printf("%s  %s  %.0f%%  %.2f MB stored%s%s\n", job.job_id().c_str(),
                  JobStateName(job.state()), 100.0 * job.progress(),
                  1e-6 * static_cast<double>(job.stored_bytes()), job.error().empty() ? "" : "  ",
                  job.error().c_str());
    }
  });

  auto ro = std::make_shared<JobOptions>();
  auto* result = app.add_subcommand("result", "A finished job's wear results");
  result->add_option("job", ro->job_id, "job id")->required();
  result->add_flag("--json", ro->json, "one JSON object (the keys of summary.json)");
  result->footer("Example:\n  wheelwear result j-0123456789ab --json");
  result->callback([&global, ro]() {
    const Call call = Connect(global);
    v1::GetResultRequest request;
    request.set_job_id(ro->job_id);
    const v1::Result r = call.Unary(&v1::Wheelwear::Stub::GetResult, request);
    if (ro->json) {
      const v1::Job job = GetJob(call, ro->job_id);
      std::cout << SummaryJson(r, JobFacts(call, job), job.spec()).dump(2) << "\n";
    } else {
      PrintResult(r);
    }
  });

  auto fo = std::make_shared<FetchOptions>();
  auto* fetch = app.add_subcommand(
      "fetch", "Write an ended job's outputs to a folder, as `wheelwear run` writes them");
  fetch->add_option("job", fo->job_id, "job id")->required();
  fetch->add_option("--out", fo->out_dir, "output folder")->required();
  fetch->footer(
      "Writes summary.json (the result), history.csv (the time history), lateral.svg and, for\n"
      "wear runs, every stored profile (profiles/LF_0000.txt, ...), profiles.svg and\n"
      "consecutive.svg: the files of `wheelwear run` for the same case (a life job's: "
      "summary.json,\n"
      "life.csv, measures.svg and every step's profiles).\n"
      "Example:\n  wheelwear fetch j-0123456789ab --out out/j-0123456789ab");
  fetch->callback([&global, fo]() {
    const Call call = Connect(global);
    const v1::Job job = GetJob(call, fo->job_id);
    v1::GetResultRequest request;
    request.set_job_id(fo->job_id);
    const v1::Result stored = call.Unary(&v1::Wheelwear::Stub::GetResult, request);
    const RunRecord r = StoredRecord(call, job, stored);
    WriteOutputs(r, JobFacts(call, job), job.spec(), fo->out_dir);
    if (stored.has_life()) {
      std::printf("%s: %s; %d life steps; outputs in %s\n", fo->job_id.c_str(),
                  JobStateName(job.state()), stored.life().steps_size(), fo->out_dir.c_str());
      return;
    }
    const size_t columns = std::max<size_t>(1, r.history_columns.size());
    std::printf("%s: %s; %zu history rows, %zu profiles; outputs in %s\n", fo->job_id.c_str(),
                JobStateName(job.state()), r.history_values.size() / columns, r.snapshots.size(),
                fo->out_dir.c_str());
  });

  auto co = std::make_shared<JobOptions>();
  auto* cancel = app.add_subcommand("cancel", "Cancel a queued or running job");
  cancel->add_option("job", co->job_id, "job id")->required();
  cancel->footer("Example:\n  wheelwear cancel j-0123456789ab");
  cancel->callback([&global, co]() {
    v1::CancelJobRequest request;
    request.set_job_id(co->job_id);
    const v1::Job job = Connect(global).Unary(&v1::Wheelwear::Stub::CancelJob, request);
    std::cout << job.job_id() << " " << JobStateName(job.state()) << "\n";
  });

  auto dop = std::make_shared<JobOptions>();
  auto* delete_job = app.add_subcommand(
      "delete", "Delete an ended job with its events, profiles and result, freeing their space");
  delete_job->add_option("job", dop->job_id, "job id")->required();
  delete_job->footer(
      "Example:\n  wheelwear delete j-0123456789ab\nExit codes: 0 deleted, 2 no such job or "
      "one still queued or running (cancel it first), 3 server unreachable.");
  delete_job->callback([&global, dop]() {
    v1::DeleteJobRequest request;
    request.set_job_id(dop->job_id);
    Connect(global).Unary(&v1::Wheelwear::Stub::DeleteJob, request);
    std::cout << dop->job_id << " deleted\n";
  });

  auto yo = std::make_shared<HistoryOptions>();
  auto* history =
      app.add_subcommand("history", "The stored consecutive profiles of one wheel of a job");
  history->add_option("job", yo->job_id, "job id")->required();
  history->add_option("--wheel", yo->wheel, "LF, RF, LR or RR (with --measures: all by default)")
      ->check(CLI::IsMember({"LF", "RF", "LR", "RR"}));
  history->add_flag(
      "--measures", yo->measures,
      "each stored profile's measures (sh_m, sd_m, qr_m, hollow_m, vertical_flange_m) by "
      "distance");
  history->add_option("--format", yo->format, "csv: one row per profile point; json")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  history->add_option("--plot", yo->plot, "also draw the profiles (SVG), new to worn");
  history->footer(
      "Example:\n  wheelwear history j-0123456789ab --wheel LF --plot lf.svg > lf.csv\n"
      "  wheelwear history j-0123456789ab --measures > measures.csv\n"
      "CSV columns: sequence,distance_m,simulated_time_s,wear_volume_m3,y_m,z_m; with --measures\n"
      "wheel,sequence,distance_m,wear_volume_m3,sh_m,sd_m,qr_m,hollow_m,vertical_flange_m");
  history->callback([&global, yo]() {
    if (yo->measures) {
      PrintMeasures(Connect(global), *yo);
      return;
    }
    if (yo->wheel.empty()) throw CommandError{kExitUsage, "--wheel: required (or --measures)"};
    v1::GetWearHistoryRequest request;
    request.set_job_id(yo->job_id);
    v1::Wheel wheel = v1::WHEEL_UNSPECIFIED;
    v1::Wheel_Parse("WHEEL_" + yo->wheel, &wheel);
    request.set_wheel(wheel);
    const v1::WearHistory h = ReadWearHistory(Connect(global), request);
    if (yo->format == "json") {
      nlohmann::json all = nlohmann::json::array();
      for (const auto& x : h.snapshots()) {
        all.push_back({{"sequence", x.sequence()},
                       {"distance_m", x.distance_m()},
                       {"simulated_time_s", x.simulated_time_s()},
                       {"wear_volume_m3", x.wear_volume_m3()},
                       {"y_m", x.y_m()},
                       {"z_m", x.z_m()}});
      }
      std::cout << all.dump() << "\n";
    } else {
      std::printf("sequence,distance_m,simulated_time_s,wear_volume_m3,y_m,z_m\n");
      for (const auto& x : h.snapshots()) {
        for (int i = 0; i < x.y_m_size(); ++i) {
          std::printf("%u,%.6g,%.6g,%.9g,%.9g,%.9g\n", x.sequence(), x.distance_m(),
                      x.simulated_time_s(), x.wear_volume_m3(), x.y_m(i), x.z_m(i));
        }
      }
    }
    if (!yo->plot.empty() && h.snapshots_size() > 0) {
      Panel panel{yo->wheel + " wheel profiles of job " + yo->job_id,
                  "lateral y (mm)",
                  "vertical z (mm)",
                  {},
                  {},
                  false,
                  std::to_string(h.snapshots_size()) + " stored profiles; up to 12 drawn"};
      const int n = h.snapshots_size();
      const int lines = std::min(n, 12);
      for (int k = 0; k < lines; ++k) {
        const auto& x = h.snapshots(lines > 1 ? k * (n - 1) / (lines - 1) : 0);
        Series line{k == 0 ? "new" : (k + 1 == lines ? "final" : ""),
                    HeatColor(0.2 + 0.8 * k / std::max(1, lines - 1)),
                    {},
                    {},
                    false};
        for (int i = 0; i < x.y_m_size(); ++i) {
          line.x.push_back(x.y_m(i) * 1e3);
          line.y.push_back(x.z_m(i) * 1e3);
        }
        panel.series.push_back(line);
      }
      Figure figure{"Wear history", {panel}};
      std::string error;
      if (!WriteSvg(figure, yo->plot, &error)) throw CommandError{kExitUsage, error};
    }
  });

  auto lo = std::make_shared<ListOptions>();
  auto* jobs = app.add_subcommand("jobs", "List jobs in the order they were submitted");
  jobs->add_option("--state", lo->state, "QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED, STOPPED");
  jobs->add_option("--label", lo->labels, "key=value; all must match");
  jobs->add_option("--sweep", lo->sweep, "only the jobs of this sweep");
  jobs->add_flag("--json", lo->json, "one JSON array");
  jobs->footer(
      "Example:\n  wheelwear jobs --state RUNNING --label fleet=ore\n"
      "  wheelwear jobs --sweep s-0123456789ab --json");
  jobs->callback([&global, lo]() {
    v1::ListJobsRequest request;
    if (!lo->state.empty()) {
      v1::JobState state;
      if (!v1::JobState_Parse("JOB_STATE_" + lo->state, &state)) {
        throw CommandError{kExitUsage, "--state: unknown state \"" + lo->state + "\""};
      }
      request.set_state(state);
    }
    AddLabels(lo->labels, request.mutable_labels());
    request.set_sweep_id(lo->sweep);
    Call call = Connect(global);
    nlohmann::json all = nlohmann::json::array();
    while (true) {
      const auto response = call.Unary(&v1::Wheelwear::Stub::ListJobs, request);
      for (const auto& j : response.jobs()) {
        if (lo->json) {
          all.push_back(JobJson(j));
        } else {
          std::printf("%s  %-9s  %3.0f%%\n", j.job_id().c_str(), JobStateName(j.state()),
                      100.0 * j.progress());
        }
      }
      if (response.next_page_token().empty()) break;
      request.set_page_token(response.next_page_token());
    }
    if (lo->json) std::cout << all.dump() << "\n";
  });

  // Stored profiles, next to the local `profiles builtin|show` (registered before these).
  CLI::App* profiles = app.get_subcommand("profiles");
  auto uo = std::make_shared<UploadOptions>();
  auto* upload = profiles->add_subcommand("upload", "Store a profile file on the daemon");
  upload
      ->add_option("file", uo->file,
                   "profile file: text, SIMPACK .prw/.prr or MiniProf .whl/.ban (found from "
                   "its content; docs/cases.md)")
      ->required();
  upload->add_option("--name", uo->name, "name to refer to it by in cases")->required();
  upload->add_option("--kind", uo->kind, "wheel or rail")
      ->required()
      ->check(CLI::IsMember({"wheel", "rail"}));
  upload->add_flag("--overwrite", uo->overwrite, "replace a stored profile of that name");
  upload->footer(
      "Example:\n  wheelwear profiles upload worn-7.txt --name fleet-wheel-7 --kind wheel");
  upload->callback([&global, uo]() {
    const auto kind = uo->kind == "rail" ? v1::PROFILE_KIND_RAIL : v1::PROFILE_KIND_WHEEL;
    v1::UploadProfileRequest request;
    ThrowUnlessOk(api::ReadProfileFile(uo->file, kind, uo->name, request.mutable_profile()));
    request.set_overwrite(uo->overwrite);
    Call call = Connect(global);
    v1::Profile stored;
    if (grpc::Status s = call.Try(&v1::Wheelwear::Stub::UploadProfile, request, &stored); !s.ok()) {
      if (s.error_code() == grpc::StatusCode::ALREADY_EXISTS) {
        throw CommandError{kExitUsage, s.error_message() + " (--overwrite replaces it)"};
      }
      call.Fail(s);
    }
    std::printf("%s  %s  %d points  %s\n", stored.name().c_str(), uo->kind.c_str(),
                stored.y_m_size(), stored.content_hash().c_str());
  });

  auto list_json = std::make_shared<bool>(false);
  auto* list = profiles->add_subcommand("list", "The profiles stored on the daemon");
  list->add_flag("--json", *list_json, "one JSON array");
  list->footer("Example:\n  wheelwear profiles list");
  list->callback([&global, list_json]() {
    Call call = Connect(global);
    v1::ListProfilesRequest request;
    nlohmann::json all = nlohmann::json::array();
    while (true) {
      const auto response = call.Unary(&v1::Wheelwear::Stub::ListProfiles, request);
      for (const auto& p : response.profiles()) {
        const char* kind = p.kind() == v1::PROFILE_KIND_RAIL ? "rail" : "wheel";
        if (*list_json) {
          all.push_back({{"name", p.name()},
                         {"kind", kind},
                         {"source", p.source()},
                         {"content_hash", p.content_hash()}});
        } else {
          std::printf("%s  %s  %s\n", p.name().c_str(), kind, p.content_hash().c_str());
        }
      }
      if (response.next_page_token().empty()) break;
      request.set_page_token(response.next_page_token());
    }
    if (*list_json) std::cout << all.dump() << "\n";
  });

  auto delete_name = std::make_shared<std::string>();
  auto* remove = profiles->add_subcommand("delete", "Delete a profile stored on the daemon");
  remove->add_option("name", *delete_name, "profile name")->required();
  remove->footer("Example:\n  wheelwear profiles delete fleet-wheel-7");
  remove->callback([&global, delete_name]() {
    v1::DeleteProfileRequest request;
    request.set_name(*delete_name);
    Connect(global).Unary(&v1::Wheelwear::Stub::DeleteProfile, request);
  });
}

}  // namespace wheelwear::client
