// wheelweard --executor slurm on a real one-node Slurm (deploy/slurm/local-cluster.sh, brought up
// by the CTest fixture slurm.cluster_up): sweeps run as job arrays and give the local executor's
// results; scancel, a killed worker and a restart of the daemon are noticed and lose nothing.
#include <signal.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace wheelwear::testing {
namespace {

using ::testing::HasSubstr;
using json = nlohmann::json;

const std::filesystem::path kSource = WHEELWEAR_SOURCE_DIR;
const std::filesystem::path kCluster = kSource / "deploy/slurm/local-cluster.sh";

class SlurmTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string unavailable =
        Slurp(std::filesystem::path(WHEELWEAR_SLURM_TEST_STATE) / "unavailable");
    if (!unavailable.empty()) GTEST_SKIP() << unavailable;
    const auto env = RunCommand({kCluster.string(), "env"});
    ASSERT_EQ(env.exit_code, 0) << env.err;
    const std::string prefix = "export SLURM_CONF=";
    ASSERT_EQ(env.out.rfind(prefix, 0), 0u) << env.out;
    // The daemons started below inherit it, and so do the Slurm commands they run.
    setenv("SLURM_CONF", env.out.substr(prefix.size(), env.out.find('\n') - prefix.size()).c_str(),
           1);
    const auto status = RunCommand({kCluster.string(), "status"});
    ASSERT_EQ(status.exit_code, 0)
        << "the fixture's Slurm cluster is not up: " << status.out << status.err;
  }

  std::unique_ptr<DaemonProcess> Daemon(const std::string& name, std::vector<std::string> args) {
    auto d = std::make_unique<DaemonProcess>(WHEELWEARD_BINARY, dir_.path() / name, args);
    EXPECT_TRUE(d->started()) << "wheelweard did not start; see " << d->log_path();
    return d;
  }
  std::unique_ptr<DaemonProcess> SlurmDaemon(const std::string& name,
                                             std::vector<std::string> args = {}) {
    args.insert(args.begin(), {"--executor", "slurm", "--slurm-time-limit", "10:00"});
    return Daemon(name, args);
  }

  // A minute for the daemon to answer, not the CLI's 10 s: under a sanitizer on a loaded
  // 2-core machine a call once went unanswered for longer. (The "connection attempt timed out
  // before receiving SETTINGS frame" seen here was the CLI's own 100 ms limit on the handshake,
  // fixed since: DaemonTest.ASlowDaemonIsWaitedForWithinTheTimeout.)
  static CommandResult Cli(const DaemonProcess& d, std::vector<std::string> args) {
    args.insert(args.begin(), {WHEELWEAR_BINARY, "--server", d.address(), "--timeout", "60"});
    return RunCommand(args, std::chrono::seconds(400));
  }

  static json Show(const DaemonProcess& d, const std::string& job) {
    const auto r = Cli(d, {"show", job, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }

  // Polls until the job is in `state`; its last view either way.
  static json WaitForState(const DaemonProcess& d, const std::string& job, const std::string& state,
                           std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    json j;
    do {
      j = Show(d, job);
      if (j.value("state", "") == state) return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    } while (std::chrono::steady_clock::now() < deadline);
    return j;
  }

  // The Slurm id the daemon logged for a job ("job J handed to Slurm as 12_3").
  static std::string SlurmIdOf(const DaemonProcess& d, const std::string& job) {
    const std::string log = Slurp(d.log_path());
    const std::string key = "job " + job + " handed to Slurm as ";
    const size_t at = log.rfind(key);
    if (at == std::string::npos) return "";
    const size_t start = at + key.size();
    return log.substr(start, log.find('\n', start) - start);
  }

  // Waits (up to two minutes) for the job's progress to pass `fraction`, then kills its worker
  // with SIGKILL; returns the Slurm job that ran it.
  static std::string KillWorkerPastProgress(const DaemonProcess& d, const std::string& job,
                                            double fraction) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (Show(d, job).value("progress", 0.0) < fraction &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const std::string sid = SlurmIdOf(d, job);
    const auto pids = RunCommand({"pgrep", "-f", "worker --server .* --job " + job});
    EXPECT_EQ(pids.exit_code, 0) << "no worker process for " << job;
    for (std::istringstream in(pids.out); in;) {
      int pid = 0;
      if (in >> pid) kill(pid, SIGKILL);
    }
    return sid;
  }

  std::string WriteFile(const std::string& name, const json& content) {
    const auto path = dir_.path() / name;
    std::ofstream(path) << content.dump(2);
    return path.string();
  }

  std::string Submit(const DaemonProcess& d, double simulated_time_s) {
    const auto r =
        Cli(d, {"submit", WriteFile("long.json", QuickstartCase(simulated_time_s)), "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out).at("job_id").get<std::string>() : "";
  }

  // Submits a sweep file and waits for every job to end; the sweep's final JSON.
  static json RunSweep(const DaemonProcess& d, const std::string& file, json* submitted) {
    const auto r = Cli(d, {"sweep", file, "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    if (r.exit_code != 0) return json::object();
    *submitted = json::parse(r.out);
    const auto s =
        Cli(d, {"sweep-status", submitted->at("sweep_id").get<std::string>(), "--wait", "--json"});
    EXPECT_EQ(s.exit_code, 0) << s.err;
    return s.exit_code == 0 ? json::parse(s.out) : json::object();
  }

  // The events `watch --json` prints for a job.
  static std::vector<json> Events(const DaemonProcess& d, const std::string& job) {
    const auto r = Cli(d, {"watch", job, "--json"});
    std::vector<json> events;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) events.push_back(json::parse(line));
    return events;
  }

  TempDir dir_;
};

// Eight short cases (2 speeds x 2 wheels x 2 track seeds) run through one job array and give
// exactly the results of the local executor for each combination.
TEST_F(SlurmTest, SweepRunsAsOneJobArrayWithTheLocalExecutorsResults) {
  json sweep = {{"base", QuickstartCase(1.0)},
                {"parameters",
                 {{{"path", "speed_m_per_s"}, {"values", {20.1168, 26.8224}}},
                  {{"path", "wheel_profile.name"}, {"values", {"aar-1in20", "heumann"}}},
                  {{"path", "track.seed"}, {"values", {1, 2}}}}}};
  const std::string file = WriteFile("sweep.json", sweep);

  auto slurm = SlurmDaemon("slurm");
  json submitted;
  const json on_slurm = RunSweep(*slurm, file, &submitted);
  ASSERT_EQ(submitted.at("job_ids").size(), 8u);
  ASSERT_EQ(on_slurm.at("jobs").size(), 8u);
  EXPECT_EQ(on_slurm.at("state_counts").at("SUCCEEDED"), 8) << on_slurm.dump();

  // One sbatch: the same array id for every job, tasks 0 to 7.
  std::set<std::string> arrays;
  std::set<std::string> tasks;
  for (const auto& id : submitted.at("job_ids")) {
    const std::string sid = SlurmIdOf(*slurm, id);
    ASSERT_NE(sid.find('_'), std::string::npos) << sid;
    arrays.insert(sid.substr(0, sid.find('_')));
    tasks.insert(sid.substr(sid.find('_') + 1));
  }
  EXPECT_EQ(arrays.size(), 1u);
  EXPECT_EQ(tasks, (std::set<std::string>{"0", "1", "2", "3", "4", "5", "6", "7"}));

  // jobs --sweep lists exactly the sweep's jobs with their states.
  const auto listed = Cli(*slurm, {"jobs", "--sweep", submitted.at("sweep_id"), "--json"});
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  const json jobs = json::parse(listed.out);
  ASSERT_EQ(jobs.size(), 8u);
  for (const auto& j : jobs) {
    EXPECT_EQ(j.at("state"), "SUCCEEDED");
    EXPECT_EQ(j.at("labels").at("sweep"), submitted.at("sweep_id"));
  }

  auto local = Daemon("local", {"--workers", "2"});
  json submitted_local;
  const json on_local = RunSweep(*local, file, &submitted_local);
  ASSERT_EQ(on_local.at("jobs").size(), 8u);
  std::map<std::string, std::string> local_result;  // by parameter values
  std::map<std::string, std::string> local_job;
  for (const auto& j : on_local.at("jobs")) {
    local_result[j.at("values").dump()] = Cli(*local, {"result", j.at("job_id"), "--json"}).out;
    local_job[j.at("values").dump()] = j.at("job_id");
  }
  for (const auto& j : on_slurm.at("jobs")) {
    const std::string key = j.at("values").dump();
    ASSERT_EQ(local_result.count(key), 1u) << key;
    const auto r = Cli(*slurm, {"result", j.at("job_id"), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, local_result[key]) << "combination " << key;
  }

  // The same stream whichever executor ran the job: the same events in the same order.
  const std::string first_key = on_slurm.at("jobs").at(0).at("values").dump();
  const auto slurm_events = Events(*slurm, on_slurm.at("jobs").at(0).at("job_id"));
  const auto local_events = Events(*local, local_job[first_key]);
  ASSERT_EQ(slurm_events.size(), local_events.size());
  for (size_t i = 0; i < slurm_events.size(); ++i) {
    EXPECT_EQ(slurm_events[i].at("seq"), i + 1);
    EXPECT_EQ(slurm_events[i].at("type"), local_events[i].at("type")) << "event " << i;
  }
  EXPECT_EQ(slurm_events.back().at("state"), "SUCCEEDED");
}

// scancel of a running job ends it CANCELLED, with the reason; CancelJob cancels in Slurm.
TEST_F(SlurmTest, ScancelEndsTheJobCancelledAndCancelJobScancels) {
  auto d = SlurmDaemon("data");
  const std::string job = Submit(*d, 600);
  ASSERT_EQ(WaitForState(*d, job, "RUNNING", std::chrono::seconds(60)).value("state", ""),
            "RUNNING");
  const std::string sid = SlurmIdOf(*d, job);
  ASSERT_FALSE(sid.empty());
  ASSERT_EQ(RunCommand({"scancel", sid}).exit_code, 0);
  const json cancelled = WaitForState(*d, job, "CANCELLED", std::chrono::seconds(30));
  EXPECT_EQ(cancelled.value("state", ""), "CANCELLED");
  EXPECT_THAT(cancelled.value("error", ""), HasSubstr("cancelled in Slurm (job " + sid + ")"));

  const std::string second = Submit(*d, 600);
  ASSERT_EQ(WaitForState(*d, second, "RUNNING", std::chrono::seconds(60)).value("state", ""),
            "RUNNING");
  const std::string second_sid = SlurmIdOf(*d, second);
  const auto cancel = Cli(*d, {"cancel", second});
  EXPECT_EQ(cancel.exit_code, 0) << cancel.err;
  EXPECT_EQ(Show(*d, second).value("state", ""), "CANCELLED");
  // Slurm lets the job go: it leaves the queue.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::string queued;
  do {
    queued = RunCommand({"squeue", "-h", "-t", "PENDING,RUNNING", "-j", second_sid}).out;
    if (queued.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } while (std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(queued, "") << "Slurm still runs " << second_sid;
}

// A daemon with TLS and API tokens: the workers talk TLS (trusting --slurm-worker-tls-ca) with
// their job's own token, and the job runs as usual.
TEST_F(SlurmTest, WorkersReachADaemonWithTlsAndTokens) {
  std::string error;
  ASSERT_TRUE(MakeTestPki(dir_.path(), &error)) << error;
  const auto pki = [&](const char* name) { return (dir_.path() / name).string(); };
  const std::string tokens = (dir_.path() / "tokens").string();
  std::ofstream(tokens) << "api-token\n";
  auto d =
      SlurmDaemon("data", {"--tls-cert", pki("server.pem"), "--tls-key", pki("server.key"),
                           "--slurm-worker-tls-ca", pki("ca.pem"), "--auth-token-file", tokens});
  const auto r = Cli(*d, {"--tls-ca", pki("ca.pem"), "--token-file", tokens, "submit",
                          WriteFile("case.json", QuickstartCase(1.0)), "--watch"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_THAT(r.out, HasSubstr("SUCCEEDED"));
}

// Settings reach sbatch: a partition the cluster does not have fails the job with sbatch's
// message, and nothing is left queued.
TEST_F(SlurmTest, ASubmissionSlurmRefusesFailsTheJobWithSbatchsMessage) {
  auto d = SlurmDaemon("data", {"--slurm-partition", "no-such-partition"});
  const std::string job = Submit(*d, 1);
  const json failed = WaitForState(*d, job, "FAILED", std::chrono::seconds(30));
  EXPECT_EQ(failed.value("state", ""), "FAILED");
  EXPECT_THAT(failed.value("error", ""), HasSubstr("sbatch failed"));
  EXPECT_THAT(failed.value("error", ""), HasSubstr("partition"));
}

// A worker killed with SIGKILL: Slurm reports its job failed, and the daemon fails the job with
// that reason instead of leaving it RUNNING forever.
TEST_F(SlurmTest, AWorkerKilledWithSigkillFailsItsJobWithTheReason) {
  auto d = SlurmDaemon("data");
  const std::string job = Submit(*d, 600);
  ASSERT_EQ(WaitForState(*d, job, "RUNNING", std::chrono::seconds(60)).value("state", ""),
            "RUNNING");
  const auto pids = RunCommand({"pgrep", "-f", "worker --server .* --job " + job});
  ASSERT_EQ(pids.exit_code, 0) << "no worker process for " << job;
  for (std::istringstream in(pids.out); in;) {
    int pid = 0;
    if (in >> pid) kill(pid, SIGKILL);
  }
  const json failed = WaitForState(*d, job, "FAILED", std::chrono::seconds(60));
  EXPECT_EQ(failed.value("state", ""), "FAILED");
  EXPECT_THAT(failed.value("error", ""), HasSubstr("the worker stopped before the job ended"));
  EXPECT_THAT(failed.value("error", ""), HasSubstr(SlurmIdOf(*d, job)));
}

// With --slurm-max-attempts 2 a worker killed mid-run is run again: the new worker goes on from
// the last checkpoint the first one reported (one at every progress report here), skipping what
// was stored, and the job ends with every event once and exactly the result of an uninterrupted
// run (`wheelwear run` of the same case).
TEST_F(SlurmTest, AKilledWorkerIsRunAgainAndItsJobEndsAsIfUninterrupted) {
  auto d = SlurmDaemon("data", {"--slurm-max-attempts", "2", "--checkpoint-interval-s", "0"});
  const std::string case_file = WriteFile("case.json", QuickstartCase(6.0));
  const auto submitted = Cli(*d, {"submit", case_file, "--json"});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const std::string job = json::parse(submitted.out).at("job_id");
  const std::string first_sid = KillWorkerPastProgress(*d, job, 0.2);
  const json done = WaitForState(*d, job, "SUCCEEDED", std::chrono::seconds(120));
  ASSERT_EQ(done.value("state", ""), "SUCCEEDED") << done.dump();
  const std::string second_sid = SlurmIdOf(*d, job);
  EXPECT_NE(second_sid, first_sid);  // a second Slurm job ran it
  const std::string second_log =
      Slurp(dir_.path() / "data" / "slurm" / ("worker-" + second_sid + ".log"));
  EXPECT_THAT(second_log, HasSubstr("going on from its checkpoint at t = ")) << second_log;

  const auto events = Events(*d, job);
  int results = 0, snapshots = 0, again = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].at("seq"), i + 1);
    results += events[i].at("type") == "result" ? 1 : 0;
    snapshots += events[i].at("type") == "snapshot" ? 1 : 0;
    if (events[i].at("type") == "state" &&
        events[i].at("reason").get<std::string>().find("attempt 2 of 2") != std::string::npos) {
      ++again;
    }
  }
  EXPECT_EQ(again, 1);
  EXPECT_EQ(results, 1);
  const auto result = Cli(*d, {"result", job, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json r = json::parse(result.out);
  int changes = 0;
  for (const auto& [wheel, w] : r.at("wheels").items())
    changes += w.at("profile_changes").get<int>();
  EXPECT_EQ(snapshots, changes + 4);
  const auto local =
      RunCommand({WHEELWEAR_BINARY, "run", case_file, "--out", (dir_.path() / "local").string()},
                 std::chrono::seconds(120));
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_EQ(json::parse(Slurp(dir_.path() / "local" / "summary.json")), r);
}

// A life job on Slurm, its worker killed mid-life: the next attempt goes on from the last
// checkpoint the first worker sent (after a wear step; one at every step here), and the job ends
// with one snapshot per wheel and step and exactly the result of `wheelwear run` of the case.
TEST_F(SlurmTest, ALifeJobsKilledWorkerGoesOnFromItsCheckpointToTheLocalResult) {
  auto d = SlurmDaemon("data", {"--slurm-max-attempts", "2", "--checkpoint-interval-s", "0"});
  json life = ShortLifeCase();
  life["life"]["target_distance_km"] = 30000;
  life["life"]["wear_step_m"] = 5e-6;
  life["life"]["limits"] = {{"hollow_max_m", 1e-3}};  // not reached: the target ends it
  const std::string case_file = WriteFile("life.json", life);
  const auto submitted = Cli(*d, {"submit", case_file, "--json"});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const std::string job = json::parse(submitted.out).at("job_id");
  const std::string first_sid = KillWorkerPastProgress(*d, job, 0.2);
  const json done = WaitForState(*d, job, "SUCCEEDED", std::chrono::seconds(300));
  ASSERT_EQ(done.value("state", ""), "SUCCEEDED") << done.dump();
  const std::string second_sid = SlurmIdOf(*d, job);
  EXPECT_NE(second_sid, first_sid);
  const std::string second_log =
      Slurp(dir_.path() / "data" / "slurm" / ("worker-" + second_sid + ".log"));
  EXPECT_THAT(second_log, HasSubstr("going on from its checkpoint at ")) << second_log;
  EXPECT_THAT(second_log, HasSubstr(" km")) << second_log;

  const auto events = Events(*d, job);
  int results = 0, snapshots = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].at("seq"), i + 1);
    results += events[i].at("type") == "result" ? 1 : 0;
    snapshots += events[i].at("type") == "snapshot" ? 1 : 0;
  }
  EXPECT_EQ(results, 1);
  const auto result = Cli(*d, {"result", job, "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json r = json::parse(result.out);
  ASSERT_TRUE(r.contains("life"));
  EXPECT_EQ(snapshots, 4 * static_cast<int>(r["life"]["steps"].size()));
  const auto local =
      RunCommand({WHEELWEAR_BINARY, "run", case_file, "--out", (dir_.path() / "local").string()},
                 std::chrono::seconds(300));
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_EQ(json::parse(Slurp(dir_.path() / "local" / "summary.json")), r);
}

// The daemon stops in the middle of a sweep and starts again on the same address: the workers
// wait for it, and every job ends with every event exactly once.
TEST_F(SlurmTest, ADaemonRestartMidSweepLosesNoJobAndNoEvent) {
  int port = 0;
  {
    auto probe = SlurmDaemon("data");
    port = probe->port();
    probe->Stop();
  }
  const std::vector<std::string> listen = {"--listen", "127.0.0.1:" + std::to_string(port)};
  json sweep = {{"base", QuickstartCase(4.0)},
                {"parameters",
                 {{{"path", "speed_m_per_s"}, {"values", {20.1168, 26.8224}}},
                  {{"path", "track.seed"}, {"values", {1, 2, 3}}}}}};
  auto d = SlurmDaemon("data", listen);
  const auto r = Cli(*d, {"sweep", WriteFile("sweep.json", sweep), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json submitted = json::parse(r.out);
  const std::string sweep_id = submitted.at("sweep_id");
  ASSERT_EQ(submitted.at("job_ids").size(), 6u);
  // Stop once a job runs.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline &&
         Show(*d, submitted.at("job_ids").at(0)).value("state", "") == "QUEUED") {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(d->Stop(SIGTERM), 0);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  d = SlurmDaemon("data", listen);
  ASSERT_EQ(d->port(), port);

  const auto done = Cli(*d, {"sweep-status", sweep_id, "--wait", "--json"});
  ASSERT_EQ(done.exit_code, 0) << done.err;
  const json view = json::parse(done.out);
  ASSERT_EQ(view.at("jobs").size(), 6u);
  for (const auto& j : view.at("jobs")) {
    const std::string id = j.at("job_id");
    // Every job ran to its end: completed, or stopped by flange climb (a result either way).
    const std::string state = j.at("state");
    ASSERT_TRUE(state == "SUCCEEDED" || state == "STOPPED") << id << ": " << j.at("error");
    const auto events = Events(*d, id);
    ASSERT_FALSE(events.empty());
    int results = 0;
    std::map<std::string, std::set<int>> snapshots;  // by wheel, the sequences seen
    int snapshot_events = 0;
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(events[i].at("seq"), i + 1) << id;  // from 1, no gaps, none twice
      if (events[i].at("type") == "result") ++results;
      if (events[i].at("type") == "snapshot") {
        ++snapshot_events;
        snapshots[events[i].at("wheel")].insert(events[i].at("sequence").get<int>());
      }
    }
    EXPECT_EQ(results, 1) << id;
    EXPECT_EQ(events.back().at("state"), state) << id;
    // Every profile change was reported once: sequences 0..changes per wheel.
    const json result = json::parse(Cli(*d, {"result", id, "--json"}).out);
    int expected = 0;
    for (const auto& [wheel, w] : result.at("wheels").items()) {
      const int changes = w.at("profile_changes");
      expected += changes + 1;
      EXPECT_EQ(snapshots[wheel].size(), static_cast<size_t>(changes + 1)) << id << " " << wheel;
    }
    EXPECT_EQ(snapshot_events, expected) << id;
  }
}

}  // namespace
}  // namespace wheelwear::testing
