// Jobs on the real wheelweard (loopback, a real SQLite file): submitted, watched, cancelled and
// read back through the real CLI and through gRPC, across a restart of the daemon.
#include <algorithm>
#include <atomic>
#include <fstream>
#include <future>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "api/jobspec.h"
#include "sim/profile/builtin.h"
#include "tests/integration/process.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::testing {
namespace {

namespace v1 = wheelwear::v1;
using ::testing::HasSubstr;

const std::string kQuickstart = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/quickstart.json";

v1::JobSpec QuickstartSpec() {
  v1::JobSpec spec;
  EXPECT_FALSE(api::ParseCaseJson(Slurp(kQuickstart), &spec).has_value());
  return spec;
}

// An example case on the freight line: a valid case of its route that runs it to its end, the
// 4 km with its four curves; a life case (examples/life/) also with its wheel family's limits,
// the AAR's condemning ones (aar-1in20 and heumann are AAR profiles), and USFD driving.
void ExpectTheFreightLine(const std::string& dir, const char* name, bool life) {
  v1::JobSpec spec;
  ASSERT_FALSE(api::ParseCaseJson(Slurp(dir + "/" + name), &spec).has_value()) << name;
  ASSERT_EQ(api::InlineCaseFiles(dir, &spec), std::nullopt) << name;
  simulation::Case c;
  ASSERT_EQ(api::ToCase(spec, api::BuiltinProfiles(), &c), std::nullopt) << name;
  ASSERT_EQ(c.route.segments.size(), 9u);
  double length = 0;
  int curves = 0;
  for (const auto& g : c.route.segments) {
    length += g.length_m;
    curves += g.radius_m > 0 ? 1 : 0;
  }
  EXPECT_EQ(length, 4000.0);
  EXPECT_EQ(curves, 4);
  EXPECT_NEAR(c.dynamics.simulated_time_s, track::Route(c.route).run_time_s(), 1e-9);
  ASSERT_EQ(c.life.has_value(), life);
  if (life) {
    EXPECT_EQ(c.life->limits.sd_min_m, simulation::AarLimits().sd_min_m);
    EXPECT_EQ(c.life->target_distance_m, 300e6);
    EXPECT_EQ(c.wear.driving, wear::WearLawKind::kUsfd);
  }
}

TEST(ExampleRoutes, EveryCaseConvertsWithItsRoute) {
  for (const char* folder : {"routes", "life"}) {
    const std::string dir = std::string(WHEELWEAR_SOURCE_DIR) + "/examples/" + folder;
    for (const char* name : {"freight-line-aar-1in20.json", "freight-line-heumann.json"}) {
      SCOPED_TRACE(std::string(folder) + "/" + name);
      ExpectTheFreightLine(dir, name, std::string(folder) == "life");
    }
  }
}

class JobsTest : public ::testing::Test {
 protected:
  void SetUp() override { Start(); }

  void Start(const std::vector<std::string>& args = {}) {
    daemon_ = std::make_unique<DaemonProcess>(WHEELWEARD_BINARY, dir_.path() / "data", args);
    ASSERT_TRUE(daemon_->started()) << "wheelweard did not start; see " << daemon_->log_path();
    stub_ = v1::Wheelwear::NewStub(
        grpc::CreateChannel(daemon_->address(), grpc::InsecureChannelCredentials()));
  }

  CommandResult Cli(std::vector<std::string> args) {
    args.insert(args.begin(), {WHEELWEAR_BINARY, "--server", daemon_->address()});
    return RunCommand(args, std::chrono::seconds(300));
  }

  // Submits a spec through gRPC; the job as the daemon answered (no id when refused).
  v1::Job Submit(const v1::JobSpec& spec) {
    v1::SubmitJobRequest request;
    *request.mutable_spec() = spec;
    grpc::ClientContext context;
    v1::Job job;
    const grpc::Status s = stub_->SubmitJob(&context, request, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }

  std::vector<v1::JobEvent> WatchAll(const std::string& job_id, std::uint64_t after_seq = 0) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    request.set_after_seq(after_seq);
    auto reader = stub_->WatchJob(&context, request);
    std::vector<v1::JobEvent> events;
    v1::JobEvent e;
    while (reader->Read(&e)) events.push_back(e);
    EXPECT_TRUE(reader->Finish().ok());
    return events;
  }

  v1::Result ResultOf(const std::string& job_id) {
    grpc::ClientContext context;
    v1::GetResultRequest r;
    r.set_job_id(job_id);
    v1::Result result;
    EXPECT_TRUE(stub_->GetResult(&context, r, &result).ok());
    return result;
  }

  // Waits until the job has made `n` progress reports since it last became RUNNING (the stored
  // events come first), then stops the daemon with `signal`.
  void StopAfterProgress(const std::string& job_id, int n, int signal) {
    grpc::ClientContext context;
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    auto reader = stub_->WatchJob(&context, request);
    v1::JobEvent e;
    int progress = 0;
    while (progress < n && reader->Read(&e)) {
      if (e.has_state() && e.state().state() == v1::JOB_STATE_RUNNING) progress = 0;
      progress += e.has_progress() ? 1 : 0;
    }
    ASSERT_EQ(progress, n) << "the job ended first";
    context.TryCancel();
    daemon_->Stop(signal, std::chrono::seconds(10));
  }

  // The events of a job that was interrupted and resumed, checked whole: seq from 1 without
  // gaps, SUCCEEDED at the end, one result, and each profile's snapshot once (each wheel's new
  // profile, then one per change). Returns the reasons of its resumptions.
  std::vector<std::string> CheckResumedJob(const std::string& job_id) {
    const auto events = WatchAll(job_id);
    EXPECT_FALSE(events.empty());
    if (events.empty()) return {};
    EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
    std::vector<std::string> resumed;
    int results = 0;
    int snapshots = 0;
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(events[i].seq(), i + 1);
      results += events[i].has_result() ? 1 : 0;
      snapshots += events[i].has_snapshot() ? 1 : 0;
      if (events[i].has_state() && events[i].state().reason().find("resumed") == 0) {
        resumed.push_back(events[i].state().reason());
      }
    }
    EXPECT_EQ(results, 1);
    int changes = 0;
    const v1::Result result = ResultOf(job_id);
    for (const auto& w : result.wheels()) changes += static_cast<int>(w.profile_changes());
    EXPECT_EQ(snapshots, changes + 4);
    return resumed;
  }

  TempDir dir_;
  std::unique_ptr<DaemonProcess> daemon_;
  std::unique_ptr<v1::Wheelwear::Stub> stub_;
};

// The daemon runs the same simulation as `wheelwear run`: the same case gives the same numbers,
// and `result --json` is the summary.json of the local run.
TEST_F(JobsTest, SubmitWatchAndResultMatchALocalRun) {
  const auto submit = Cli({"submit", kQuickstart, "--label", "fleet=ore", "--watch", "--json"});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  std::istringstream lines(submit.out);
  std::string line;
  std::getline(lines, line);
  const std::string job_id = nlohmann::json::parse(line).at("job_id");
  std::vector<std::string> states;
  std::uint64_t last_seq = 0;
  int snapshots = 0;
  while (std::getline(lines, line)) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_EQ(e.at("seq").get<std::uint64_t>(), last_seq + 1);  // from 1, no gaps
    last_seq = e.at("seq");
    if (e.at("type") == "state") states.push_back(e.at("state"));
    if (e.at("type") == "snapshot") ++snapshots;
  }
  EXPECT_EQ(states, (std::vector<std::string>{"QUEUED", "RUNNING", "SUCCEEDED"}));

  const auto result = Cli({"result", job_id, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto remote = nlohmann::json::parse(result.out);

  TempDir out;
  const auto run = Cli({"run", kQuickstart, "--out", out.path().string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto local = nlohmann::json::parse(Slurp(out.path() / "summary.json"));
  EXPECT_EQ(remote.at("status"), "completed");
  // Same keys as summary.json and, the run being deterministic, the same values.
  EXPECT_EQ(remote, local) << remote.dump(1) << "\n" << local.dump(1);
  int changes = 0;
  for (const char* w : {"LF", "RF", "LR", "RR"}) {
    SCOPED_TRACE(w);
    EXPECT_DOUBLE_EQ(remote["wheels"][w]["volume_m3"].get<double>(),
                     local["wheels"][w]["volume_m3"].get<double>());
    EXPECT_EQ(remote["wheels"][w]["profile_changes"], local["wheels"][w]["profile_changes"]);
    EXPECT_GT(remote["wheels"][w]["profile_changes"].get<int>(), 0);
    changes += remote["wheels"][w]["profile_changes"].get<int>();
  }
  // One snapshot of each new profile, then one per profile change.
  EXPECT_EQ(snapshots, changes + 4);

  const auto show = Cli({"show", job_id, "--json"});
  ASSERT_EQ(show.exit_code, 0) << show.err;
  const auto job = nlohmann::json::parse(show.out);
  EXPECT_EQ(job.at("state"), "SUCCEEDED");
  EXPECT_DOUBLE_EQ(job.at("progress").get<double>(), 1.0);
  EXPECT_EQ(job.at("labels").at("fleet"), "ore");

  // The wear history of one wheel: CSV with its columns, one row per point of every profile.
  const auto svg = out.path() / "lf.svg";
  const auto history = Cli({"history", job_id, "--wheel", "LF", "--plot", svg.string()});
  ASSERT_EQ(history.exit_code, 0) << history.err;
  std::istringstream rows(history.out);
  std::getline(rows, line);
  EXPECT_EQ(line, "sequence,distance_m,simulated_time_s,wear_volume_m3,y_m,z_m");
  std::set<int> sequences;
  while (std::getline(rows, line)) sequences.insert(std::stoi(line.substr(0, line.find(','))));
  EXPECT_EQ(static_cast<int>(sequences.size()),
            remote["wheels"]["LF"]["profile_changes"].get<int>() + 1);
  const auto plot = SvgOutline(svg);  // well-formed XML, with the first and last profiles
  ASSERT_EQ(plot.exit_code, 0) << plot.err;
  EXPECT_THAT(plot.out, HasSubstr("new;"));
  EXPECT_THAT(plot.out, HasSubstr(";final"));
  const auto bad_wheel = Cli({"history", job_id, "--wheel", "XX"});
  EXPECT_EQ(bad_wheel.exit_code, 2);

  const auto listed = Cli({"jobs", "--label", "fleet=ore", "--json"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  ASSERT_EQ(nlohmann::json::parse(listed.out).size(), 1u);
  const auto none = Cli({"jobs", "--label", "fleet=coal", "--json"});
  EXPECT_EQ(nlohmann::json::parse(none.out).size(), 0u);
}

// A life case through the daemon: one snapshot per wheel and step as it runs, and the result
// `wheelwear result --json` shows is the summary.json of the same case run locally.
TEST_F(JobsTest, ALifeCaseRunsAsAJobWithTheResultOfALocalRun) {
  TempDir dir;
  const auto spec = ShortLifeCase();
  const auto case_file = dir.path() / "life.json";
  std::ofstream(case_file) << spec.dump();
  const auto submit = Cli({"submit", case_file.string(), "--watch", "--json"});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  std::istringstream lines(submit.out);
  std::string line;
  std::getline(lines, line);
  const std::string job_id = nlohmann::json::parse(line).at("job_id");
  int snapshots = 0;
  std::string state;
  while (std::getline(lines, line)) {
    const auto e = nlohmann::json::parse(line);
    if (e.at("type") == "snapshot") ++snapshots;
    if (e.at("type") == "state") state = e.at("state");
  }
  EXPECT_EQ(state, "SUCCEEDED");
  const auto result = Cli({"result", job_id, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto remote = nlohmann::json::parse(result.out);
  const auto out = dir.path() / "out";
  const auto run = Cli({"run", case_file.string(), "--out", out.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto local = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(remote, local) << remote.dump(1) << "\n" << local.dump(1);
  ASSERT_TRUE(remote.contains("life"));
  // Fetched, the job's files are the local run's, byte for byte.
  const auto fetched = dir.path() / "fetched";
  const auto fetch = Cli({"fetch", job_id, "--out", fetched.string()});
  ASSERT_EQ(fetch.exit_code, 0) << fetch.err;
  size_t files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(out)) {
    if (!f.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(f.path(), out);
    EXPECT_EQ(Slurp(fetched / rel), Slurp(f.path())) << rel;
    ++files;
  }
  EXPECT_GT(files, 8u);  // summary, life.csv, three plots, the profiles of four wheels
  const auto& steps = remote["life"]["steps"];
  EXPECT_EQ(snapshots, 4 * static_cast<int>(steps.size()));

  // The stored history by mileage: every wheel's profile at every step, measured again by the
  // CLI as the life measured it.
  const auto measures = Cli({"history", job_id, "--measures", "--format", "json"});
  ASSERT_EQ(measures.exit_code, 0) << measures.err;
  const auto rows = nlohmann::json::parse(measures.out);
  ASSERT_EQ(rows.size(), 4 * steps.size());
  for (const auto& row : rows) {
    const auto& step = steps.at(row["sequence"].get<size_t>());
    const auto& wheel = step["wheels"][row["wheel"].get<std::string>()];
    EXPECT_NEAR(row["distance_m"].get<double>(), step["distance_km"].get<double>() * 1e3, 1e-6);
    for (const char* key : {"sh_m", "sd_m", "qr_m", "hollow_m", "vertical_flange_m"}) {
      EXPECT_DOUBLE_EQ(row[key].get<double>(), wheel[key].get<double>()) << key;
    }
  }
  const auto csv = Cli({"history", job_id, "--measures", "--wheel", "RF"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')),
            "wheel,sequence,distance_m,wear_volume_m3,sh_m,sd_m,qr_m,hollow_m,vertical_flange_m");
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), static_cast<long>(steps.size()) + 1);
  EXPECT_EQ(Cli({"history", job_id}).exit_code, 2);  // neither --wheel nor --measures

  // Watched (here replayed), each step shows its mileage and the measure nearest its limit: a
  // 0.02 mm hollow, reached within the life.
  const auto watched = Cli({"watch", job_id});
  ASSERT_EQ(watched.exit_code, 0) << watched.err;
  EXPECT_THAT(watched.out, HasSubstr("step 0 at 0 km: nearest limit"));
  EXPECT_THAT(watched.out, HasSubstr(" hollow 0.00 mm (limit 0.02 mm)"));
  EXPECT_THAT(watched.out, HasSubstr("step 1 at "));
}

// Events are persisted: a watcher that reconnects with the last seq it saw gets exactly the rest,
// and after a restart of the daemon the job, its result and its wear history are all still there.
TEST_F(JobsTest, EventsResumeBySeqAndSurviveARestart) {
  v1::Job job = Submit(QuickstartSpec());
  ASSERT_FALSE(job.job_id().empty());
  const auto all = WatchAll(job.job_id());
  ASSERT_GT(all.size(), 10u);
  ASSERT_TRUE(all.back().has_state());
  EXPECT_EQ(all.back().state().state(), v1::JOB_STATE_SUCCEEDED);
  const auto tail = WatchAll(job.job_id(), all[all.size() / 2].seq());
  ASSERT_EQ(tail.size(), all.size() - all.size() / 2 - 1);
  for (size_t i = 0; i < tail.size(); ++i) {
    EXPECT_EQ(tail[i].SerializeAsString(), all[all.size() / 2 + 1 + i].SerializeAsString());
  }

  v1::Result before;
  {
    grpc::ClientContext context;
    v1::GetResultRequest r;
    r.set_job_id(job.job_id());
    ASSERT_TRUE(stub_->GetResult(&context, r, &before).ok());
  }
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  Start();

  v1::Job after_job;
  {
    grpc::ClientContext context;
    v1::GetJobRequest r;
    r.set_job_id(job.job_id());
    ASSERT_TRUE(stub_->GetJob(&context, r, &after_job).ok());
  }
  EXPECT_EQ(after_job.state(), v1::JOB_STATE_SUCCEEDED);
  v1::Result after;
  {
    grpc::ClientContext context;
    v1::GetResultRequest r;
    r.set_job_id(job.job_id());
    ASSERT_TRUE(stub_->GetResult(&context, r, &after).ok());
  }
  EXPECT_EQ(after.SerializeAsString(), before.SerializeAsString());
  EXPECT_EQ(WatchAll(job.job_id()).size(), all.size());

  // The wear history of one wheel: every snapshot, in order, removed volume growing to the result.
  v1::WearHistory history;
  {
    grpc::ClientContext context;
    v1::GetWearHistoryRequest r;
    r.set_job_id(job.job_id());
    r.set_wheel(v1::WHEEL_LF);
    ASSERT_TRUE(stub_->GetWearHistory(&context, r, &history).ok());
  }
  const auto& lf = after.wheels(0);
  ASSERT_EQ(lf.wheel(), v1::WHEEL_LF);
  ASSERT_EQ(history.snapshots_size(), static_cast<int>(lf.profile_changes()) + 1);
  for (int i = 0; i < history.snapshots_size(); ++i) {
    EXPECT_EQ(history.snapshots(i).sequence(), static_cast<std::uint32_t>(i));
    EXPECT_GT(history.snapshots(i).y_m_size(), 10);
    if (i > 0) {
      EXPECT_GT(history.snapshots(i).wear_volume_m3(), history.snapshots(i - 1).wear_volume_m3());
    }
  }
  EXPECT_LE(history.snapshots().rbegin()->wear_volume_m3(), lf.volume_m3() * (1 + 1e-12));
}

// `fetch` writes exactly the files `wheelwear run` writes for the same case; the time history
// streams in chunks with the columns of history.csv.
TEST_F(JobsTest, FetchWritesTheFilesOfALocalRun) {
  const auto submit = Cli({"submit", kQuickstart, "--watch", "--json"});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  const std::string job_id =
      nlohmann::json::parse(submit.out.substr(0, submit.out.find('\n'))).at("job_id");
  EXPECT_THAT(submit.out, HasSubstr("\"type\":\"history\""));
  TempDir out;
  const auto fetched = Cli({"fetch", job_id, "--out", (out.path() / "fetched").string()});
  ASSERT_EQ(fetched.exit_code, 0) << fetched.err;
  const auto run = Cli({"run", kQuickstart, "--out", (out.path() / "run").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  size_t files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(out.path() / "run")) {
    if (!f.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(f.path(), out.path() / "run");
    EXPECT_EQ(Slurp(out.path() / "fetched" / rel), Slurp(f.path())) << rel;
    ++files;
  }
  // summary, history, three plots, wear_depth.csv and the profiles of four wheels
  EXPECT_GT(files, 10u);
  EXPECT_TRUE(std::filesystem::exists(out.path() / "fetched" / "wear_depth.csv"));
  // The depths came as wear-depth events (the watch saw them) in stretches within the smallest
  // message limit, one wheel after another, each stretch following the one before.
  EXPECT_THAT(submit.out, HasSubstr("\"type\":\"wear_depth\""));
  {
    grpc::ClientContext context;
    v1::GetWearDepthRequest request;
    request.set_job_id(job_id);
    auto reader = stub_->GetWearDepth(&context, request);
    v1::WearDepth d;
    std::map<int, std::uint32_t> elements;
    int last_wheel = 0;
    while (reader->Read(&d)) {
      EXPECT_GE(d.wheel(), last_wheel);
      last_wheel = d.wheel();
      EXPECT_EQ(d.first_element(), elements[d.wheel()]);
      elements[d.wheel()] += static_cast<std::uint32_t>(d.y_m_size());
      // 4096 values (32 KiB) and their tags: half the smallest --max-message-bytes.
      EXPECT_LE(d.ByteSizeLong(), 65536u / 2 + 64);
    }
    ASSERT_TRUE(reader->Finish().ok());
    const std::string depth_csv = Slurp(out.path() / "run" / "wear_depth.csv");
    std::uint32_t rows = 0;
    for (const auto& [wheel, n] : elements) rows += n;
    EXPECT_EQ(elements.size(), 4u);
    EXPECT_EQ(rows + 1,
              static_cast<std::uint32_t>(std::count(depth_csv.begin(), depth_csv.end(), '\n')));
  }

  grpc::ClientContext context;
  v1::GetTimeHistoryRequest request;
  request.set_job_id(job_id);
  auto reader = stub_->GetTimeHistory(&context, request);
  v1::HistoryChunk chunk;
  size_t rows = 0;
  std::vector<std::string> columns;
  while (reader->Read(&chunk)) {
    columns.assign(chunk.columns().begin(), chunk.columns().end());
    rows += static_cast<size_t>(chunk.values_size()) / columns.size();
  }
  ASSERT_TRUE(reader->Finish().ok());
  const std::string csv = Slurp(out.path() / "run" / "history.csv");
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  EXPECT_EQ(rows + 1, static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')));
}

// watch draws a progress bar redrawn in place on a terminal (a pseudo-terminal made by
// script(1)), and prints plain lines without a control character into a pipe.
TEST_F(JobsTest, WatchRedrawsABarOnATerminalAndPrintsPlainLinesElsewhere) {
  const auto submit = Cli({"submit", kQuickstart, "--watch"});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  const std::string job_id = submit.out.substr(0, submit.out.find('\n'));
  const auto piped = Cli({"watch", job_id});
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_THAT(piped.out, HasSubstr("100.0%"));
  for (char ch : piped.out) {
    EXPECT_TRUE(ch == '\n' || (static_cast<unsigned char>(ch) >= 0x20 && ch != 0x7f))
        << "control character " << static_cast<int>(ch);
  }
  const std::string command =
      std::string(WHEELWEAR_BINARY) + " --server " + daemon_->address() + " watch " + job_id;
  const auto tty = RunCommand({"/usr/bin/script", "-q", "-e", "-c", command, "/dev/null"},
                              std::chrono::seconds(60));
  ASSERT_EQ(tty.exit_code, 0) << tty.err;
  EXPECT_THAT(tty.out, HasSubstr("\r[##############################] 100.0%"));
  EXPECT_THAT(tty.out, HasSubstr("SUCCEEDED"));
}

// omit_profile_points: the same events, snapshots without their points.
TEST_F(JobsTest, WatchCanOmitProfilePoints) {
  v1::Job job = Submit(QuickstartSpec());
  ASSERT_FALSE(job.job_id().empty());
  const auto full = WatchAll(job.job_id());
  grpc::ClientContext context;
  v1::WatchJobRequest watch;
  watch.set_job_id(job.job_id());
  watch.set_omit_profile_points(true);
  auto reader = stub_->WatchJob(&context, watch);
  std::vector<v1::JobEvent> light;
  for (v1::JobEvent e; reader->Read(&e);) light.push_back(e);
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(light.size(), full.size());
  int snapshots = 0;
  for (size_t i = 0; i < full.size(); ++i) {
    EXPECT_EQ(light[i].seq(), full[i].seq());
    if (!full[i].has_snapshot()) continue;
    ++snapshots;
    EXPECT_GT(full[i].snapshot().y_m_size(), 10);
    EXPECT_EQ(light[i].snapshot().y_m_size(), 0);
    EXPECT_EQ(light[i].snapshot().sequence(), full[i].snapshot().sequence());
    EXPECT_EQ(light[i].snapshot().wear_volume_m3(), full[i].snapshot().wear_volume_m3());
  }
  EXPECT_GT(snapshots, 4);
}

// Bad input is refused before anything is stored, naming the field and the reason.
TEST_F(JobsTest, RejectsABadSpecNamingTheFieldAndStoresNothing) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = QuickstartSpec();
  request.mutable_spec()->set_friction_coefficient(-0.2);
  v1::Job job;
  grpc::ClientContext context;
  const grpc::Status s = stub_->SubmitJob(&context, request, &job);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(s.error_message(), HasSubstr("spec.friction_coefficient"));

  TempDir tmp;
  const auto bad = tmp.path() / "bad.json";
  auto spec = nlohmann::json::parse(Slurp(kQuickstart));
  spec["wheel_profile"]["name"] = "no-such-profile";
  std::ofstream(bad) << spec.dump();
  const auto r = Cli({"submit", bad.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("wheel_profile"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  const auto listed = Cli({"jobs", "--json"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_EQ(nlohmann::json::parse(listed.out).size(), 0u);
}

// Retrying a submission with the same request id gives back the job it made.
TEST_F(JobsTest, SubmissionIsIdempotentByRequestId) {
  v1::SubmitJobRequest request;
  *request.mutable_spec() = QuickstartSpec();
  request.mutable_spec()->set_dynamics_only(true);
  request.set_client_request_id("retry-me");
  v1::Job first;
  v1::Job second;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->SubmitJob(&context, request, &first).ok());
  }
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->SubmitJob(&context, request, &second).ok());
  }
  EXPECT_EQ(first.job_id(), second.job_id());
  {
    grpc::ClientContext context;
    v1::ListJobsResponse listed;
    ASSERT_TRUE(stub_->ListJobs(&context, {}, &listed).ok());
    EXPECT_EQ(listed.jobs_size(), 1);
  }
  // The same id with another spec is another submission: refused, naming the id and the job.
  request.mutable_spec()->set_speed_m_per_s(request.spec().speed_m_per_s() + 1);
  grpc::ClientContext context;
  v1::Job third;
  const grpc::Status s = stub_->SubmitJob(&context, request, &third);
  EXPECT_EQ(s.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  EXPECT_THAT(s.error_message(),
              HasSubstr("client_request_id: \"retry-me\" already made job " + first.job_id()));
}

// Input that used to slip through or be reported wrongly (issue 22, item 8), each refused with
// the field and the value that was wrong.
TEST_F(JobsTest, RefusesOutOfRangeEnumsHostileSizesAndNamesTheRightValue) {
  const auto refused = [&](const v1::SubmitJobRequest& request) {
    grpc::ClientContext context;
    v1::Job job;
    return stub_->SubmitJob(&context, request, &job);
  };
  v1::SubmitJobRequest request;
  *request.mutable_spec() = QuickstartSpec();

  v1::SubmitJobRequest load = request;
  load.mutable_spec()->set_load(static_cast<v1::VehicleLoad>(7));
  EXPECT_THAT(refused(load).error_message(), HasSubstr("spec.load: is not a known load"));
  v1::SubmitJobRequest grid = request;
  grid.mutable_spec()->set_fastsim_grid_nx(100000);
  EXPECT_THAT(refused(grid).error_message(),
              HasSubstr("spec.fastsim_grid_nx: must be at most 100 (got 100000)"));
  v1::SubmitJobRequest creep = request;
  creep.mutable_spec()->set_creep_force_model(static_cast<v1::CreepForceModel>(5));
  EXPECT_THAT(refused(creep).error_message(),
              HasSubstr("spec.creep_force_model: must be CREEP_FORCE_MODEL_FASTSIM or "
                        "CREEP_FORCE_MODEL_FASTSIM_EXACT (got 5)"));
  v1::SubmitJobRequest wavelength = request;
  wavelength.mutable_spec()->mutable_track()->set_max_wavelength_m(1e12);
  EXPECT_THAT(refused(wavelength).error_message(),
              HasSubstr("spec.track.max_wavelength_m: must be above"));
  EXPECT_THAT(refused(wavelength).error_message(), HasSubstr("(got 1e+12)"));
  v1::SubmitJobRequest huge = request;
  huge.mutable_spec()->set_speed_m_per_s(1e300);
  EXPECT_THAT(refused(huge).error_message(), HasSubstr("(got 1e+300)"));

  v1::SubmitJobRequest labels = request;
  (*labels.mutable_labels())["note"] = std::string(2000, 'x');
  EXPECT_THAT(refused(labels).error_message(), HasSubstr("labels[note]: a value must be at most"));
  v1::SubmitJobRequest many = request;
  for (int i = 0; i < 65; ++i) (*many.mutable_labels())["k" + std::to_string(i)] = "v";
  EXPECT_THAT(refused(many).error_message(), HasSubstr("labels: 65 labels, more than 64"));

  v1::UploadProfileRequest upload;
  upload.mutable_profile()->set_kind(v1::PROFILE_KIND_WHEEL);
  for (int i = 0; i < 40; ++i) {
    upload.mutable_profile()->add_y_m(-0.06 + 0.003 * i);
    upload.mutable_profile()->add_z_m(0.0);
  }
  upload.mutable_profile()->set_name("two\nlines");
  grpc::ClientContext upload_context;
  v1::Profile stored;
  const grpc::Status named = stub_->UploadProfile(&upload_context, upload, &stored);
  EXPECT_EQ(named.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(named.error_message(), HasSubstr("profile.name: must be at most 128 bytes"));

  grpc::ClientContext page_context;
  v1::ListJobsRequest page;
  page.set_page_token("garbage");
  v1::ListJobsResponse listed;
  const grpc::Status token = stub_->ListJobs(&page_context, page, &listed);
  EXPECT_EQ(token.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(token.error_message(), HasSubstr("page_token: not one a listing gave"));

  const auto sweep_file = dir_.path() / "sweep.json";
  std::ofstream(sweep_file)
      << nlohmann::json{{"base", nlohmann::json::parse(Slurp(kQuickstart))},
                        {"parameters",
                         {{{"path", "speed_m_per_s"},
                           {"range", {{"start", 1}, {"stop", 1e300}, {"step", 1e-300}}}}}}}
             .dump();
  const auto sweep = Cli({"sweep", sweep_file.string()});
  EXPECT_EQ(sweep.exit_code, 2);
  EXPECT_THAT(sweep.err, HasSubstr("range: inf values")) << sweep.err;
}

// Listings leave out inline profile points (GetJob has them) and end a page before it grows
// past half a message, so that large jobs never make `wheelwear jobs` fail.
TEST_F(JobsTest, ListingsStaySmallWithLargeInlineProfiles) {
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  Start({"--max-message-bytes", "65536", "--workers", "1"});
  v1::JobSpec spec = QuickstartSpec();
  spec.set_dynamics_only(true);
  spec.set_simulated_time_s(0.5);
  // The built-in AAR wheel resampled to 1500 points: 24 kB inline.
  const auto aar = profile::BuiltinProfile("aar-1in20");
  ASSERT_TRUE(aar.has_value());
  v1::Profile* wheel = spec.mutable_wheel_profile()->mutable_inline_();
  wheel->set_name("fine-wheel");
  wheel->set_kind(v1::PROFILE_KIND_WHEEL);
  for (int i = 0; i < 1500; ++i) {
    const double y = aar->y_m.front() + (aar->y_m.back() - aar->y_m.front()) * i / 1499.0;
    const size_t k = static_cast<size_t>(std::min<std::ptrdiff_t>(
        std::upper_bound(aar->y_m.begin(), aar->y_m.end(), y) - aar->y_m.begin(),
        static_cast<std::ptrdiff_t>(aar->y_m.size()) - 1));
    const double t = (y - aar->y_m[k - 1]) / (aar->y_m[k] - aar->y_m[k - 1]);
    wheel->add_y_m(y);
    wheel->add_z_m(aar->z_m[k - 1] + t * (aar->z_m[k] - aar->z_m[k - 1]));
  }
  std::vector<std::string> ids;
  for (int i = 0; i < 4; ++i) {
    v1::SubmitJobRequest request;
    *request.mutable_spec() = spec;
    // And 10 kB of labels each: four jobs are more than half a 64 KiB message.
    for (int k = 0; k < 10; ++k)
      (*request.mutable_labels())["note" + std::to_string(k)] =
          std::string(1000, static_cast<char>('a' + k));
    grpc::ClientContext context;
    v1::Job job;
    const grpc::Status s = stub_->SubmitJob(&context, request, &job);
    ASSERT_TRUE(s.ok()) << s.error_message();
    ids.push_back(job.job_id());
  }
  std::vector<std::string> listed_ids;
  v1::ListJobsRequest page;
  int pages = 0;
  do {
    grpc::ClientContext context;
    v1::ListJobsResponse listed;
    ASSERT_TRUE(stub_->ListJobs(&context, page, &listed).ok());
    ++pages;
    EXPECT_LE(listed.ByteSizeLong(), 65536u / 2);
    for (const auto& j : listed.jobs()) {
      listed_ids.push_back(j.job_id());
      EXPECT_EQ(j.spec().wheel_profile().inline_().name(), "fine-wheel");
      EXPECT_EQ(j.spec().wheel_profile().inline_().y_m_size(), 0);
      EXPECT_EQ(j.labels().size(), 10u);
    }
    page.set_page_token(listed.next_page_token());
  } while (!page.page_token().empty() && pages < 10);
  EXPECT_EQ(listed_ids, ids);
  EXPECT_GT(pages, 1);
  grpc::ClientContext get_context;
  v1::GetJobRequest get;
  get.set_job_id(ids[0]);
  v1::Job whole;
  ASSERT_TRUE(stub_->GetJob(&get_context, get, &whole).ok());
  EXPECT_EQ(whole.spec().wheel_profile().inline_().y_m_size(), 1500);
  const auto cli = Cli({"jobs", "--json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(nlohmann::json::parse(cli.out).size(), 4u);
}

// A long job is cancelled promptly; its watcher ends with CANCELLED and the CLI exits 1.
TEST_F(JobsTest, CancelStopsARunningJob) {
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(600);
  v1::Job job = Submit(spec);
  ASSERT_FALSE(job.job_id().empty());
  const auto cancel = Cli({"cancel", job.job_id()});
  ASSERT_EQ(cancel.exit_code, 0) << cancel.err;
  const auto watch = Cli({"watch", job.job_id()});
  EXPECT_EQ(watch.exit_code, 1);
  EXPECT_THAT(watch.out, HasSubstr("CANCELLED"));
  grpc::ClientContext context;
  v1::GetJobRequest r;
  r.set_job_id(job.job_id());
  v1::Job after;
  ASSERT_TRUE(stub_->GetJob(&context, r, &after).ok());
  EXPECT_EQ(after.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_LT(after.progress(), 0.5);
}

// 20 clients submitting and 50 watching at once: every job ends, every watcher sees each of its
// job's events once and in order, and nobody waits on anybody else's stream.
TEST_F(JobsTest, ManySubmittersAndWatchersAtOnce) {
  constexpr int kJobs = 20;
  constexpr int kWatchers = 50;
  std::vector<std::string> ids(kJobs);
  std::vector<std::thread> submitters;
  for (int i = 0; i < kJobs; ++i) {
    submitters.emplace_back([&, i] {
      v1::SubmitJobRequest request;
      *request.mutable_spec() = QuickstartSpec();
      request.mutable_spec()->set_dynamics_only(true);
      request.mutable_spec()->set_simulated_time_s(1.0);
      request.mutable_spec()->mutable_track()->set_seed(static_cast<std::uint64_t>(i + 1));
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
      v1::Job job;
      if (stub_->SubmitJob(&context, request, &job).ok())
        ids[static_cast<size_t>(i)] = job.job_id();
    });
  }
  for (auto& t : submitters) t.join();
  for (const auto& id : ids) ASSERT_FALSE(id.empty());

  std::vector<std::vector<v1::JobEvent>> seen(kWatchers);
  std::vector<std::thread> watchers;
  for (int w = 0; w < kWatchers; ++w) {
    watchers.emplace_back(
        [&, w] { seen[static_cast<size_t>(w)] = WatchAll(ids[static_cast<size_t>(w % kJobs)]); });
  }
  for (auto& t : watchers) t.join();
  for (int w = 0; w < kWatchers; ++w) {
    SCOPED_TRACE(w);
    const auto& events = seen[static_cast<size_t>(w)];
    ASSERT_FALSE(events.empty());
    for (size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].seq(), i + 1);
    ASSERT_TRUE(events.back().has_state());
    EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
  }
  // A dynamics-only run has no wear depth: refused, saying why.
  grpc::ClientContext context;
  v1::GetWearDepthRequest request;
  request.set_job_id(ids[0]);
  auto reader = stub_->GetWearDepth(&context, request);
  v1::WearDepth d;
  EXPECT_FALSE(reader->Read(&d));
  const grpc::Status s = reader->Finish();
  EXPECT_EQ(s.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(s.error_message(), HasSubstr("has no wear depth (it is SUCCEEDED; "));
}

// Profiles uploaded to the daemon are validated, listed, used by name in a job, and cannot be
// deleted while a job that names them has not ended; ended jobs can be deleted with their data.
TEST_F(JobsTest, StoredProfilesAndDeletion) {
  v1::Profile builtin;
  {
    grpc::ClientContext context;
    v1::GetProfileRequest r;
    r.set_name("aar-1in20");
    ASSERT_TRUE(stub_->GetProfile(&context, r, &builtin).ok());
  }
  v1::UploadProfileRequest upload;
  *upload.mutable_profile() = builtin;
  upload.mutable_profile()->set_name("fleet-wheel-7");
  upload.mutable_profile()->set_source("measured, depot A");
  v1::Profile stored;
  {
    grpc::ClientContext context;
    ASSERT_TRUE(stub_->UploadProfile(&context, upload, &stored).ok());
  }
  EXPECT_EQ(stored.y_m_size(), builtin.y_m_size());
  EXPECT_FALSE(stored.content_hash().empty());
  {
    grpc::ClientContext context;
    EXPECT_EQ(stub_->UploadProfile(&context, upload, &stored).error_code(),
              grpc::StatusCode::ALREADY_EXISTS);
  }
  {
    v1::UploadProfileRequest bad = upload;
    bad.mutable_profile()->set_name("broken");
    bad.mutable_profile()->set_y_m(3, bad.profile().y_m(2));  // not strictly increasing
    grpc::ClientContext context;
    const grpc::Status s = stub_->UploadProfile(&context, bad, &stored);
    EXPECT_EQ(s.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(s.error_message(), HasSubstr("profile"));
  }
  {
    grpc::ClientContext context;
    v1::ListProfilesResponse listed;
    ASSERT_TRUE(stub_->ListProfiles(&context, {}, &listed).ok());
    ASSERT_EQ(listed.profiles_size(), 1);
    EXPECT_EQ(listed.profiles(0).name(), "fleet-wheel-7");
  }

  // A long job with the stored profile on one wheel: the profile is in use until the job ends.
  v1::JobSpec spec = QuickstartSpec();
  spec.mutable_wheel_profiles()->mutable_lr()->set_name("fleet-wheel-7");
  spec.set_simulated_time_s(600);
  v1::Job job = Submit(spec);
  ASSERT_FALSE(job.job_id().empty());
  auto delete_profile = [&] {
    grpc::ClientContext context;
    v1::DeleteProfileRequest r;
    r.set_name("fleet-wheel-7");
    v1::DeleteProfileResponse response;
    return stub_->DeleteProfile(&context, r, &response);
  };
  auto delete_job = [&] {
    grpc::ClientContext context;
    v1::DeleteJobRequest r;
    r.set_job_id(job.job_id());
    v1::DeleteJobResponse response;
    return stub_->DeleteJob(&context, r, &response);
  };
  EXPECT_EQ(delete_profile().error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_EQ(delete_job().error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  {
    grpc::ClientContext context;
    v1::CancelJobRequest r;
    r.set_job_id(job.job_id());
    ASSERT_TRUE(stub_->CancelJob(&context, r, &job).ok());
  }
  const auto events = WatchAll(job.job_id());
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_CANCELLED);
  EXPECT_TRUE(delete_profile().ok());
  EXPECT_TRUE(delete_job().ok());
  grpc::ClientContext context;
  v1::GetJobRequest r;
  r.set_job_id(job.job_id());
  EXPECT_EQ(stub_->GetJob(&context, r, &job).error_code(), grpc::StatusCode::NOT_FOUND);
}

// kill -9 in the middle of a job: the database stays readable, the job that was running is
// resumed (replayed, skipping what was stored) and ends with exactly the result of an
// uninterrupted run, with every event once; the job queued behind it still runs.
// A life job goes on from its last checkpoint (taken after a step) after kill -9, and from the
// step where SIGTERM stopped it: its events have no gap and no repeat, one snapshot per wheel
// and step, and its result is an uninterrupted run's to the bit.
TEST_F(JobsTest, ALifeJobGoesOnFromItsCheckpointToTheResultOfAnUninterruptedRun) {
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  const std::vector<std::string> args = {"--workers", "1", "--checkpoint-interval-s", "0"};
  Start(args);
  auto spec_json = ShortLifeCase();
  spec_json["life"]["target_distance_km"] = 30000;
  spec_json["life"]["wear_step_m"] = 5e-6;
  spec_json["life"]["limits"] = {{"hollow_max_m", 1e-3}};  // not reached: the target ends it
  v1::JobSpec spec;
  ASSERT_FALSE(api::ParseCaseJson(spec_json.dump(), &spec).has_value());
  const std::string job = Submit(spec).job_id();
  StopAfterProgress(job, 3, SIGKILL);
  Start(args);
  StopAfterProgress(job, 2, SIGTERM);
  Start(args);
  const auto events = WatchAll(job);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
  int snapshots = 0;
  int results = 0;
  std::vector<std::string> resumed;
  double last_progress_m = -1;
  double progress_at_sigterm_m = -1;
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].seq(), i + 1);
    snapshots += events[i].has_snapshot() ? 1 : 0;
    results += events[i].has_result() ? 1 : 0;
    if (events[i].has_progress()) last_progress_m = events[i].progress().distance_m();
    if (events[i].has_state() && events[i].state().reason().find("resumed") == 0) {
      resumed.push_back(events[i].state().reason());
      if (resumed.size() == 2) progress_at_sigterm_m = last_progress_m;
    }
  }
  EXPECT_EQ(results, 1);
  ASSERT_EQ(resumed.size(), 2u);
  for (const auto& reason : resumed) {
    EXPECT_THAT(reason, HasSubstr("going on from its checkpoint at ")) << reason;
    EXPECT_THAT(reason, HasSubstr(" km")) << reason;
  }
  // SIGTERM stopped it after a step, with a checkpoint there.
  char at[64];
  std::snprintf(at, sizeof at, "at %.0f km", progress_at_sigterm_m / 1e3);
  EXPECT_THAT(resumed[1], HasSubstr(at));
  const v1::Result result = ResultOf(job);
  ASSERT_GT(result.life().steps_size(), 6);
  EXPECT_EQ(snapshots, 4 * result.life().steps_size());
  const std::string again = Submit(spec).job_id();
  EXPECT_EQ(WatchAll(again).back().state().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(ResultOf(again).SerializeAsString(), result.SerializeAsString());
}

TEST_F(JobsTest, SurvivesKillNineMidJobWithTheResultOfAnUninterruptedRun) {
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  Start({"--workers", "1"});
  auto submit = [&](double simulated_time_s) {
    v1::JobSpec spec = QuickstartSpec();
    spec.set_simulated_time_s(simulated_time_s);
    return Submit(spec).job_id();
  };
  const std::string long_job = submit(8);
  const std::string queued_job = submit(1);
  // Killed at its third progress report: it is running and has stored snapshots, and no
  // checkpoint yet (the first comes after 10 s).
  StopAfterProgress(long_job, 3, SIGKILL);
  Start({"--workers", "1"});
  const auto resumed = CheckResumedJob(long_job);
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_THAT(resumed[0], HasSubstr("replaying the run from its start"));

  // The same case run without interruption gives the same result, to the bit.
  const std::string again = submit(8);
  EXPECT_EQ(WatchAll(again).back().state().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(ResultOf(again).SerializeAsString(), ResultOf(long_job).SerializeAsString());
  const auto queued_events = WatchAll(queued_job);
  ASSERT_FALSE(queued_events.empty());
  EXPECT_EQ(queued_events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
}

// With a checkpoint at every progress report, a job killed with -9 goes on from its last
// checkpoint instead of its start, and one stopped by SIGTERM goes on from where it stopped; it
// ends with exactly the result and the time history of an uninterrupted run, every event once.
// The threads of a process, from /proc.
int ThreadsOf(pid_t pid) {
  int n = 0;
  for ([[maybe_unused]] const auto& entry :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    ++n;
  }
  return n;
}

// WatchJob is a reactor per watcher on gRPC's callback API: 100 watchers of a running job add
// no thread each to the daemon, and every one of them gets every event, in order, to the end.
TEST_F(JobsTest, WatchersTakeNoThreadEach) {
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(6);
  const std::string job = Submit(spec).job_id();
  const int before = ThreadsOf(daemon_->pid());
  constexpr int kWatchers = 100;
  std::atomic<int> streaming{0};
  std::atomic<int> complete{0};
  std::vector<std::thread> watchers;
  for (int i = 0; i < kWatchers; ++i) {
    watchers.emplace_back([&] {
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
      v1::WatchJobRequest request;
      request.set_job_id(job);
      request.set_omit_profile_points(true);
      auto reader = stub_->WatchJob(&context, request);
      v1::JobEvent e;
      std::uint64_t expected = 1;
      bool in_order = true;
      bool counted = false;
      while (reader->Read(&e)) {
        in_order = in_order && e.seq() == expected;
        expected = e.seq() + 1;
        if (!counted) {
          counted = true;
          ++streaming;
        }
      }
      if (reader->Finish().ok() && in_order && e.has_state() &&
          e.state().state() == v1::JOB_STATE_SUCCEEDED) {
        ++complete;
      }
    });
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (streaming.load() < kWatchers && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const int during = ThreadsOf(daemon_->pid());
  for (auto& t : watchers) t.join();
  EXPECT_EQ(streaming.load(), kWatchers);
  EXPECT_EQ(complete.load(), kWatchers);
  // gRPC's own pool may grow by a few; a thread per watcher would add 100.
  EXPECT_LT(during - before, 20) << before << " threads before, " << during << " with watchers";
}

// A wear history larger than one message: GetWearHistory says so in words (RESOURCE_EXHAUSTED
// naming StreamWearHistory), StreamWearHistory brings it in chunks each within the limit, and
// the CLI's history and fetch read it whole.
TEST_F(JobsTest, AWearHistoryLargerThanOneMessageIsStreamedInChunks) {
  constexpr int kLimit = 65536;  // the daemon's smallest --max-message-bytes
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  Start({"--max-message-bytes", std::to_string(kLimit)});
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(4);
  const std::string job = Submit(spec).job_id();
  ASSERT_EQ(WatchAll(job).back().state().state(), v1::JOB_STATE_SUCCEEDED);

  v1::GetWearHistoryRequest request;
  request.set_job_id(job);
  request.set_wheel(v1::WHEEL_LF);
  {
    grpc::ClientContext context;
    v1::WearHistory whole;
    const grpc::Status s = stub_->GetWearHistory(&context, request, &whole);
    ASSERT_EQ(s.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
    EXPECT_THAT(s.error_message(), HasSubstr("read it with StreamWearHistory"));
  }
  grpc::ClientContext context;
  auto reader = stub_->StreamWearHistory(&context, request);
  v1::WearHistory chunk;
  int chunks = 0;
  std::vector<std::uint32_t> sequences;
  while (reader->Read(&chunk)) {
    ++chunks;
    EXPECT_EQ(chunk.job_id(), job);
    EXPECT_EQ(chunk.wheel(), v1::WHEEL_LF);
    EXPECT_LE(chunk.ByteSizeLong(), static_cast<size_t>(kLimit));
    for (const auto& snap : chunk.snapshots()) sequences.push_back(snap.sequence());
  }
  ASSERT_TRUE(reader->Finish().ok());
  EXPECT_GT(chunks, 1);
  for (size_t i = 0; i < sequences.size(); ++i) EXPECT_EQ(sequences[i], i);

  const auto history = Cli({"history", job, "--wheel", "LF", "--format", "json"});
  ASSERT_EQ(history.exit_code, 0) << history.err;
  EXPECT_EQ(nlohmann::json::parse(history.out).size(), sequences.size());
  const auto fetched = Cli({"fetch", job, "--out", (dir_.path() / "fetched").string()});
  ASSERT_EQ(fetched.exit_code, 0) << fetched.err;
  EXPECT_TRUE(std::filesystem::exists(dir_.path() / "fetched" / "profiles.svg"));
}

// The logical size of the daemon's database (pages in use or free, WAL included), in bytes.
std::uint64_t DatabaseBytes(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  std::uint64_t bytes = 0;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db,
                           "SELECT page_count * page_size FROM pragma_page_count, "
                           "pragma_page_size",
                           -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      bytes = static_cast<std::uint64_t>(sqlite3_column_int64(st, 0));
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return bytes;
}

// A full disk, made by a database quota (--max-database-bytes: SQLITE_FULL, as a full disk
// gives). Job A fills it; job B, the same case, cannot be stored whole. Returns B's id once the
// daemon reports the fault, with A's result; the daemon runs with `args` besides the quota.
class FullDiskTest : public JobsTest {
 protected:
  std::string FillTheDisk(const std::vector<std::string>& args) {
    v1::JobSpec spec = QuickstartSpec();
    spec.set_simulated_time_s(3);
    spec_ = spec;
    const auto file = dir_.path() / "data" / "wheelwear.db";
    const std::uint64_t empty = DatabaseBytes(file);
    job_a_ = Submit(spec).job_id();
    EXPECT_EQ(WatchAll(job_a_).back().state().state(), v1::JOB_STATE_SUCCEEDED);
    result_a_ = ResultOf(job_a_);
    // Generous: closing checkpoints the WAL job A wrote, slow when other tests load the disk.
    EXPECT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(30)), 0) << Slurp(daemon_->log_path());
    const std::uint64_t full = DatabaseBytes(file);
    EXPECT_GT(full, empty + 100000) << "a job should take more than 100 kB";
    std::vector<std::string> with_quota = args;
    with_quota.insert(with_quota.end(),
                      {"--max-database-bytes", std::to_string(full + (full - empty) / 2)});
    Start(with_quota);
    const std::string b = Submit(spec).job_id();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      const auto status = Cli({"status", "--json"});
      if (status.exit_code == 0 &&
          !nlohmann::json::parse(status.out).at("storage_fault").get<std::string>().empty()) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return b;
  }
  // Deletes job A with `wheelwear delete`.
  void FreeSpace() {
    const auto deleted = Cli({"delete", job_a_});
    ASSERT_EQ(deleted.exit_code, 0) << deleted.err;
    EXPECT_EQ(deleted.out, job_a_ + " deleted\n");
  }
  void ExpectEveryEventOnce(const std::vector<v1::JobEvent>& events) {
    for (size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].seq(), i + 1);
  }
  v1::JobSpec spec_;
  std::string job_a_;
  v1::Result result_a_;
};

// Nothing acknowledged is dropped: the run waits behind its held events, status and health say
// why, and once space is freed the job ends with every event once and the result of the same
// case run without the fault.
TEST_F(FullDiskTest, HoldsTheEventsUntilSpaceIsFreed) {
  const std::string b = FillTheDisk({"--workers", "1"});
  const auto status = Cli({"status", "--json"});
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const auto s = nlohmann::json::parse(status.out);
  EXPECT_THAT(s.at("storage_fault").get<std::string>(), HasSubstr("full"));
  const auto text = Cli({"status"});
  EXPECT_THAT(text.out, HasSubstr("STORAGE FULL for "));
  const auto health = Cli({"health"});
  EXPECT_EQ(health.exit_code, 3);
  EXPECT_EQ(health.out, "NOT_SERVING\n");
  // Still running, paused behind its writes, however long the fault lasts.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  grpc::ClientContext get;
  v1::GetJobRequest request;
  request.set_job_id(b);
  v1::Job job;
  ASSERT_TRUE(stub_->GetJob(&get, request, &job).ok());
  EXPECT_EQ(job.state(), v1::JOB_STATE_RUNNING);
  EXPECT_THAT(Slurp(daemon_->log_path()), HasSubstr("storage full: "));
  // New jobs are refused meanwhile, saying how to free space; nothing is stored of them.
  grpc::ClientContext submit;
  v1::SubmitJobRequest refused;
  *refused.mutable_spec() = spec_;
  v1::Job none;
  const grpc::Status no = stub_->SubmitJob(&submit, refused, &none);
  EXPECT_EQ(no.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(no.error_message(), HasSubstr("storage full, no new jobs until space is freed"));
  EXPECT_THAT(no.error_message(), HasSubstr("wheelwear delete"));
  const auto cli_refused = Cli({"submit", kQuickstart});
  EXPECT_EQ(cli_refused.exit_code, 3);
  EXPECT_THAT(cli_refused.err, HasSubstr("is at a limit: storage full"));
  const std::uint64_t full_bytes = s.at("database_bytes").get<std::uint64_t>();
  EXPECT_GT(full_bytes, 0u);

  FreeSpace();
  const auto events = WatchAll(b);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
  ExpectEveryEventOnce(events);
  EXPECT_EQ(ResultOf(b).SerializeAsString(), result_a_.SerializeAsString());
  const auto after = nlohmann::json::parse(Cli({"status", "--json"}).out);
  EXPECT_EQ(after.at("storage_fault"), "");
  EXPECT_EQ(after.at("writer").at("dropped"), 0);
  // Deleting A freed its pages for B, and more: B (the same case) takes what A took.
  EXPECT_LT(after.at("database_bytes").get<std::uint64_t>(), full_bytes);
  EXPECT_EQ(Cli({"health"}).out, "SERVING\n");
}

// A fault that outlasts --storage-full-timeout-s fails the job with the reason (stored once
// there is room for it); its run stops instead of waiting for ever.
TEST_F(FullDiskTest, FailsTheJobWithTheReasonAfterTheTimeout) {
  const std::string b = FillTheDisk({"--workers", "1", "--storage-full-timeout-s", "1"});
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_THAT(Slurp(daemon_->log_path()), HasSubstr("failing it: storage full for more than 1 s"));
  FreeSpace();
  const auto events = WatchAll(b);
  ASSERT_FALSE(events.empty());
  ASSERT_TRUE(events.back().has_state());
  EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_FAILED);
  EXPECT_THAT(events.back().state().reason(), HasSubstr("storage full for more than 1 s"));
  ExpectEveryEventOnce(events);
  EXPECT_EQ(Cli({"health"}).out, "SERVING\n");
}

// A job that stores more than --max-job-bytes fails with the reason, at most one event past its
// quota; the daemon and other jobs go on.
TEST_F(JobsTest, AJobPastItsStorageQuotaFailsWithTheReason) {
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  // The quickstart case stores about 0.3 MB in 4 s (its tread wear's snapshots, its history).
  constexpr std::uint64_t kQuota = 300000;
  Start({"--workers", "1", "--max-job-bytes", std::to_string(kQuota)});
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(10);
  const std::string id = Submit(spec).job_id();
  const auto events = WatchAll(id);
  ASSERT_FALSE(events.empty());
  ASSERT_TRUE(events.back().has_state());
  EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_FAILED);
  EXPECT_THAT(events.back().state().reason(), HasSubstr("storage quota reached"));
  EXPECT_THAT(events.back().state().reason(), HasSubstr("--max-job-bytes 300000"));
  for (size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].seq(), i + 1);
  const auto shown = nlohmann::json::parse(Cli({"show", id, "--json"}).out);
  const auto stored = shown.at("stored_bytes").get<std::uint64_t>();
  EXPECT_GT(stored, kQuota);
  // One event at most past it: the largest a run stores is a history chunk (4096 values, about
  // 17 kB packed) or a key snapshot (about 16 kB).
  EXPECT_LT(stored, kQuota + 40000) << "more than one event past the quota";
  EXPECT_EQ(nlohmann::json::parse(Cli({"status", "--json"}).out).at("limits").at("max_job_bytes"),
            kQuota);
  // A job within the quota runs to its end.
  spec.set_simulated_time_s(0.5);
  const std::string small = Submit(spec).job_id();
  EXPECT_EQ(WatchAll(small).back().state().state(), v1::JOB_STATE_SUCCEEDED);
}

// `wheelwear watch` outlives a restart of the daemon: the stream drops, the CLI retries with a
// growing pause for up to --timeout, resumes from the last seq it saw and prints every event
// once, in order, to the end.
TEST_F(JobsTest, TheCliWatchSurvivesARestartOfTheDaemon) {
  const int port = daemon_->port();
  const std::vector<std::string> args = {
      "--listen", "127.0.0.1:" + std::to_string(port), "--workers",
      "1",        "--checkpoint-interval-s",           "0"};
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  Start(args);
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(8);
  const std::string job = Submit(spec).job_id();
  auto watch = std::async(std::launch::async, [&] {
    return RunCommand({WHEELWEAR_BINARY, "--server", "127.0.0.1:" + std::to_string(port),
                       "--timeout", "30", "watch", job, "--json"},
                      std::chrono::seconds(300));
  });
  StopAfterProgress(job, 3, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the watcher retries meanwhile
  Start(args);
  ASSERT_EQ(daemon_->port(), port);
  const CommandResult r = watch.get();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::uint64_t expected = 1;
  std::string last_state;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j.at("seq").get<std::uint64_t>(), expected) << line;
    expected = j.at("seq").get<std::uint64_t>() + 1;
    if (j.at("type") == "state") last_state = j.at("state");
  }
  EXPECT_EQ(last_state, "SUCCEEDED");
  EXPECT_EQ(expected - 1, WatchAll(job).size());
}

TEST_F(JobsTest, GoesOnFromItsCheckpointAfterKillNineAndAfterSigterm) {
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0);
  const std::vector<std::string> args = {"--workers", "1", "--checkpoint-interval-s", "0"};
  Start(args);
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(8);
  const std::string job = Submit(spec).job_id();
  StopAfterProgress(job, 3, SIGKILL);
  Start(args);
  StopAfterProgress(job, 3, SIGTERM);
  Start(args);
  const auto resumed = CheckResumedJob(job);
  ASSERT_EQ(resumed.size(), 2u);
  for (const auto& reason : resumed) EXPECT_THAT(reason, HasSubstr("from its checkpoint at t = "));
  // SIGTERM stopped the run at a progress report with a checkpoint: it went on from there.
  double last_progress_s = -1;
  for (const auto& e : WatchAll(job)) {
    if (e.has_progress()) last_progress_s = e.progress().simulated_time_s();
    if (e.has_state() && e.state().reason() == resumed[1]) break;
  }
  char at[64];
  std::snprintf(at, sizeof at, "at t = %.3f s", last_progress_s);
  EXPECT_THAT(resumed[1], HasSubstr(at));

  auto history_of = [&](const std::string& id) {
    grpc::ClientContext context;
    v1::GetTimeHistoryRequest r;
    r.set_job_id(id);
    auto reader = stub_->GetTimeHistory(&context, r);
    std::string all;
    v1::HistoryChunk chunk;
    while (reader->Read(&chunk)) all += chunk.SerializeAsString();
    EXPECT_TRUE(reader->Finish().ok());
    return all;
  };
  const std::string again = Submit(spec).job_id();
  EXPECT_EQ(WatchAll(again).back().state().state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(ResultOf(again).SerializeAsString(), ResultOf(job).SerializeAsString());
  const std::string history = history_of(job);
  EXPECT_FALSE(history.empty());
  EXPECT_EQ(history_of(again), history);
}

// Another connection holding the database's write lock (as a backup tool might, or a disk that
// does not answer) holds back only the writes: reads answer at once from the daemon's read
// connection, the job's events wait in the writer (not lost), and once the lock is released the
// job ends with every event in order.
TEST_F(JobsTest, ALockedDatabaseHoldsBackOnlyTheWrites) {
  const std::string done = Submit(QuickstartSpec()).job_id();
  ASSERT_EQ(WatchAll(done).back().state().state(), v1::JOB_STATE_SUCCEEDED);
  v1::JobSpec spec = QuickstartSpec();
  spec.set_simulated_time_s(6);
  const std::string job = Submit(spec).job_id();
  {
    grpc::ClientContext context;
    v1::WatchJobRequest request;
    request.set_job_id(job);
    auto reader = stub_->WatchJob(&context, request);
    v1::JobEvent e;
    int progress = 0;
    while (progress < 2 && reader->Read(&e)) progress += e.has_progress() ? 1 : 0;
    ASSERT_EQ(progress, 2);
    context.TryCancel();
  }
  sqlite3* lock = nullptr;
  ASSERT_EQ(sqlite3_open((dir_.path() / "data" / "wheelwear.db").c_str(), &lock), SQLITE_OK);
  sqlite3_busy_timeout(lock, 5000);
  ASSERT_EQ(sqlite3_exec(lock, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  const auto locked_at = std::chrono::steady_clock::now();
  auto timed = [](auto call) {
    const auto start = std::chrono::steady_clock::now();
    const grpc::Status s = call();
    EXPECT_TRUE(s.ok()) << s.error_message();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double slowest_s = 0;
  for (int i = 0; i < 5; ++i) {
    slowest_s = std::max(slowest_s, timed([&] {
                           grpc::ClientContext context;
                           v1::GetJobRequest r;
                           r.set_job_id(job);
                           v1::Job j;
                           return stub_->GetJob(&context, r, &j);
                         }));
    slowest_s = std::max(slowest_s, timed([&] {
                           grpc::ClientContext context;
                           v1::GetResultRequest r;
                           r.set_job_id(done);
                           v1::Result result;
                           return stub_->GetResult(&context, r, &result);
                         }));
    slowest_s = std::max(slowest_s, timed([&] {
                           grpc::ClientContext context;
                           v1::GetWearHistoryRequest r;
                           r.set_job_id(done);
                           r.set_wheel(v1::WHEEL_LF);
                           v1::WearHistory history;
                           return stub_->GetWearHistory(&context, r, &history);
                         }));
    slowest_s = std::max(slowest_s, timed([&] {
                           grpc::ClientContext context;
                           v1::ListJobsRequest r;
                           v1::ListJobsResponse jobs;
                           return stub_->ListJobs(&context, r, &jobs);
                         }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  const double held_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - locked_at).count();
  ASSERT_EQ(sqlite3_exec(lock, "ROLLBACK", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(lock);
  EXPECT_GT(held_s, 1.5);
  EXPECT_LT(slowest_s, 0.5);                  // none waited for the lock
  const auto resumed = CheckResumedJob(job);  // seq without gaps, every snapshot, one result
  EXPECT_TRUE(resumed.empty());
}

// With room for one event in the writer's queue, the runs outpace it: progress may be coalesced,
// but every snapshot, history chunk and result is stored, in order, and the result is the same
// as with the default queue.
TEST_F(JobsTest, AWriterQueueOfOneEventLosesNothingButProgress) {
  const v1::JobSpec spec = QuickstartSpec();
  auto finished_result = [&](const std::string& id, std::vector<v1::JobEvent>* events) {
    *events = WatchAll(id);
    return ResultOf(id);
  };
  std::vector<v1::JobEvent> reference_events;
  const v1::Result reference = finished_result(Submit(spec).job_id(), &reference_events);
  ASSERT_EQ(daemon_->Stop(SIGTERM, std::chrono::seconds(10)), 0) << Slurp(daemon_->log_path());
  Start({"--workers", "2", "--writer-max-queued-events", "1"});
  // Two at once, so that their events compete for the one place.
  const std::string a = Submit(spec).job_id();
  const std::string b = Submit(spec).job_id();
  for (const std::string& id : {a, b}) {
    SCOPED_TRACE(id);
    std::vector<v1::JobEvent> events;
    const v1::Result result = finished_result(id, &events);
    EXPECT_EQ(result.SerializeAsString(), reference.SerializeAsString());
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().state().state(), v1::JOB_STATE_SUCCEEDED);
    std::uint64_t last_index = 0;
    std::vector<std::string> kept;  // everything but progress, as in the reference
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(events[i].seq(), i + 1);
      if (events[i].run_index() > 0) {
        EXPECT_GT(events[i].run_index(), last_index);
        last_index = events[i].run_index();
      }
      if (!events[i].has_progress()) kept.push_back(events[i].has_state() ? "state" : "other");
    }
    std::vector<std::string> expected;
    size_t progress_events = 0;
    for (const auto& e : reference_events) {
      if (!e.has_progress()) expected.push_back(e.has_state() ? "state" : "other");
      progress_events += e.has_progress() ? 1u : 0u;
    }
    EXPECT_EQ(kept, expected);
    EXPECT_EQ(last_index, reference_events[reference_events.size() - 3].run_index());
    EXPECT_LE(events.size(), reference_events.size());
    EXPECT_GE(events.size(), reference_events.size() - progress_events);
  }
  grpc::ClientContext context;
  v1::ServerStatus status;
  ASSERT_TRUE(stub_->GetStatus(&context, v1::GetStatusRequest{}, &status).ok());
  EXPECT_LE(status.writer().max_queued(), 1u);
  EXPECT_EQ(status.writer().queued(), 0u);
  // All but the two jobs' QUEUED and RUNNING went through the writer.
  EXPECT_EQ(status.writer().committed(), WatchAll(a).size() + WatchAll(b).size() - 4);
  EXPECT_GE(status.writer().batches(), 1u);
}

// The CLI's profile commands against the daemon: upload a file, list it, use it in a case, delete.
TEST_F(JobsTest, CliProfilesUploadListDelete) {
  TempDir tmp;
  const auto file = tmp.path() / "wheel.txt";
  {
    const auto shown = Cli({"profiles", "show", "aar-1in20", "--format", "txt"});
    ASSERT_EQ(shown.exit_code, 0) << shown.err;
    std::ofstream(file) << shown.out;
  }
  const auto up =
      Cli({"profiles", "upload", file.string(), "--name", "depot-a", "--kind", "wheel"});
  ASSERT_EQ(up.exit_code, 0) << up.err;
  EXPECT_THAT(up.out, HasSubstr("depot-a"));
  const auto again =
      Cli({"profiles", "upload", file.string(), "--name", "depot-a", "--kind", "wheel"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--overwrite"));
  const auto listed = Cli({"profiles", "list", "--json"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const auto all = nlohmann::json::parse(listed.out);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].at("name"), "depot-a");
  EXPECT_EQ(all[0].at("kind"), "wheel");

  auto spec = nlohmann::json::parse(Slurp(kQuickstart));
  spec["wheel_profile"]["name"] = "depot-a";
  spec["dynamics_only"] = true;
  spec["simulated_time_s"] = 0.5;
  const auto case_file = tmp.path() / "case.json";
  std::ofstream(case_file) << spec.dump();
  const auto run = Cli({"submit", case_file.string(), "--watch"});
  EXPECT_EQ(run.exit_code, 0) << run.err;

  EXPECT_EQ(Cli({"profiles", "delete", "depot-a"}).exit_code, 0);
  EXPECT_EQ(Cli({"profiles", "delete", "depot-a"}).exit_code, 2);  // gone: NOT_FOUND
  EXPECT_EQ(nlohmann::json::parse(Cli({"profiles", "list", "--json"}).out).size(), 0u);
}

// A case whose front right wheel has its own profile, a file beside the case, and its own
// radius: submitted, the file travels inline, and the job's result is the local run's; the
// summary names every wheel's profile and radius, and the measures of that wheel's history are
// taken against its own new profile (its hollow starts at 0).
TEST_F(JobsTest, AWheelsOwnProfileFileTravelsInlineAndGivesTheLocalRun) {
  TempDir tmp;
  {
    const auto shown = Cli({"profiles", "show", "heumann", "--format", "txt"});
    ASSERT_EQ(shown.exit_code, 0) << shown.err;
    std::ofstream(tmp.path() / "rf-measured.txt") << shown.out;
  }
  auto spec = nlohmann::json::parse(Slurp(kQuickstart));
  spec["simulated_time_s"] = 1.0;
  spec["wheel_profiles"] = {{"rf", {{"name", "rf-measured.txt"}}}};
  spec["wheel_radii_m"] = {{"rf", 0.4185}};
  const auto case_file = tmp.path() / "case.json";
  std::ofstream(case_file) << spec.dump();

  const auto submit = Cli({"submit", case_file.string(), "--watch", "--json"});
  ASSERT_EQ(submit.exit_code, 0) << submit.err;
  const std::string job_id =
      nlohmann::json::parse(submit.out.substr(0, submit.out.find('\n'))).at("job_id");
  const auto result = Cli({"result", job_id, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto remote = nlohmann::json::parse(result.out);
  TempDir out;
  const auto run = Cli({"run", case_file.string(), "--out", out.path().string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto local = nlohmann::json::parse(Slurp(out.path() / "summary.json"));
  EXPECT_EQ(remote, local) << remote.dump(1) << "\n" << local.dump(1);
  const auto& k = local.at("case");
  EXPECT_EQ(k.at("wheel_profiles").at("RF"), "rf-measured.txt");
  EXPECT_EQ(k.at("wheel_profiles").at("LF"), "aar-1in20");
  EXPECT_EQ(k.at("wheel_radii_m").at("RF"), 0.4185);
  EXPECT_EQ(k.at("rail_profiles").at("right"), "rail-132re");

  const auto measures = Cli({"history", job_id, "--wheel", "RF", "--measures", "--format", "json"});
  ASSERT_EQ(measures.exit_code, 0) << measures.err;
  const auto rows = nlohmann::json::parse(measures.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].at("sequence"), 0);
  EXPECT_NEAR(rows[0].at("hollow_m").get<double>(), 0.0, 1e-12);

  // A case naming a wheel's profile that is nowhere: refused, naming the field.
  spec["wheel_profiles"] = {{"lr", {{"name", "no-such-wheel"}}}};
  std::ofstream(case_file) << spec.dump();
  const auto bad = Cli({"submit", case_file.string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("wheel_profiles.lr.name: no profile named 'no-such-wheel'"));
}

}  // namespace
}  // namespace wheelwear::testing
