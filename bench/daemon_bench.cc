// SubmitJob latency on loopback with watchers attached (issue 8: p99 under 10 ms with 50
// watchers). An in-process daemon on a free port and a temporary data dir; one long job runs and
// streams to the watchers while the submissions are timed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <benchmark/benchmark.h>
#include <google/protobuf/util/time_util.h>
#include <grpcpp/grpcpp.h>

#include "api/jobspec.h"
#include "bench/daemon_fixtures.h"
#include "server/daemon.h"
#include "sim/simulation/simulation.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace {

namespace v1 = wheelwear::v1;

using wheelwear::bench::LoopbackDaemon;
using wheelwear::bench::Median;
using wheelwear::bench::QuickSpec;
using wheelwear::bench::SecondsBetween;
using wheelwear::bench::TempData;
using wheelwear::bench::WaitForEnd;
using wheelwear::bench::WatchToEnd;

void BM_SubmitJobWithWatchers(benchmark::State& state) {
  const int watchers = static_cast<int>(state.range(0));
  const auto dir = TempData("submit");
  const wheelwear::server::DaemonConfig config = LoopbackDaemon(dir, 1);
  wheelwear::server::Daemon daemon;
  auto stub = wheelwear::bench::StartDaemon(state, config, &daemon);
  if (stub == nullptr) return;
  v1::Job running;
  {
    v1::SubmitJobRequest request;
    *request.mutable_spec() = QuickSpec(600);
    grpc::ClientContext context;
    stub->SubmitJob(&context, request, &running);
  }
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::thread> threads;
  for (int w = 0; w < watchers; ++w) {
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    threads.emplace_back([&, w] {
      v1::WatchJobRequest request;
      request.set_job_id(running.job_id());
      auto reader = stub->WatchJob(contexts[static_cast<size_t>(w)].get(), request);
      v1::JobEvent e;
      while (reader->Read(&e)) {
      }
      reader->Finish();
    });
  }
  std::vector<double> ms;
  for (auto _ : state) {
    v1::SubmitJobRequest request;
    *request.mutable_spec() = QuickSpec(0.1);
    request.mutable_spec()->set_dynamics_only(true);
    grpc::ClientContext context;
    v1::Job job;
    const auto start = std::chrono::steady_clock::now();
    const grpc::Status s = stub->SubmitJob(&context, request, &job);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    if (!s.ok()) state.SkipWithError(s.error_message().c_str());
  }
  for (auto& c : contexts) c->TryCancel();
  for (auto& t : threads) t.join();
  daemon.Shutdown();
  std::filesystem::remove_all(dir);
  std::sort(ms.begin(), ms.end());
  if (!ms.empty()) {
    state.counters["p50_ms"] = ms[ms.size() / 2];
    state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  }
}
BENCHMARK(BM_SubmitJobWithWatchers)->Arg(0)->Arg(50)->Iterations(300)->UseRealTime();

// Streaming's cost to a job (issue 8: under 5%): the run time of one 4 s case (RUNNING to its
// end, from the job's own timestamps) with 0 to 50 watchers streaming it from the start, in
// this process (so their own work shares the machine's cores), with every snapshot's points
// (second argument 0) or without them (1, as `wheelwear watch` asks).
void BM_JobRunTimeWithWatchers(benchmark::State& state) {
  const int watchers = static_cast<int>(state.range(0));
  const bool light = state.range(1) != 0;
  std::vector<double> seconds;
  std::filesystem::path dir;
  for (auto _ : state) {
    dir = TempData("run");
    const wheelwear::server::DaemonConfig config = LoopbackDaemon(dir, 1);
    wheelwear::server::Daemon daemon;
    auto stub = wheelwear::bench::StartDaemon(state, config, &daemon);
    if (stub == nullptr) return;
    v1::SubmitJobRequest request;
    *request.mutable_spec() = QuickSpec(4);
    request.mutable_spec()->mutable_wear()->set_scale_factor(0.03);
    v1::Job job;
    {
      grpc::ClientContext context;
      stub->SubmitJob(&context, request, &job);
    }
    std::vector<std::thread> threads;
    threads.reserve(static_cast<size_t>(watchers));
    for (int w = 0; w < watchers; ++w) {
      threads.emplace_back([&] { WatchToEnd(stub.get(), job.job_id(), light); });
    }
    for (auto& t : threads) t.join();  // each ends with the job
    WaitForEnd(stub.get(), std::chrono::milliseconds(20), &job);
    seconds.push_back(SecondsBetween(job.started_at(), job.finished_at()));
    daemon.Shutdown();
  }
  std::filesystem::remove_all(dir);
  state.counters["run_s_median"] = Median(seconds);
}
BENCHMARK(BM_JobRunTimeWithWatchers)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({10, 0})
    ->Args({50, 0})
    ->Args({10, 1})
    ->Args({50, 1})
    ->Args({200, 1})
    ->Iterations(5)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// The daemon's own cost per job (issue 23: at most 10 % of a 2 s case): one case run in this
// process as `wheelwear run` runs it (api::ToCase, simulation::RunCase), against the same
// case submitted to an in-process daemon on loopback, from SubmitJob until the client has seen
// the job's last event and its SUCCEEDED state (queueing, the worker, events, storing the
// history and the snapshots in SQLite). The thesis' 45 mph AAR empty T preset run for 50 s
// instead of 10: about 2 s. The fastest of the iterations (and the medians), alternating the two.
void BM_DaemonOverheadPerJob(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  v1::JobSpec spec;
  {
    std::ifstream in(std::string(WHEELWEAR_SOURCE_DIR) + "/examples/thesis/45mph-aar-empty-T.json");
    std::stringstream text;
    text << in.rdbuf();
    if (wheelwear::api::ParseCaseJson(text.str(), &spec)) {
      state.SkipWithError("case file");
      return;
    }
  }
  spec.set_simulated_time_s(50);
  const auto dir = TempData("overhead");
  const wheelwear::server::DaemonConfig config = LoopbackDaemon(dir, 1);
  wheelwear::server::Daemon daemon;
  auto stub = wheelwear::bench::StartDaemon(state, config, &daemon);
  if (stub == nullptr) return;
  std::vector<double> local, remote, queued;
  for (auto _ : state) {
    {
      const auto t0 = Clock::now();
      wheelwear::simulation::Case c;
      if (wheelwear::api::ToCase(spec, wheelwear::api::BuiltinProfiles(), &c)) {
        state.SkipWithError("case");
        return;
      }
      const wheelwear::simulation::CaseResult r = wheelwear::simulation::RunCase(c);
      benchmark::DoNotOptimize(r.wheels[0].volume_m3);
      local.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    const auto t0 = Clock::now();
    v1::SubmitJobRequest request;
    *request.mutable_spec() = spec;
    v1::Job job;
    {
      grpc::ClientContext context;
      if (!stub->SubmitJob(&context, request, &job).ok()) {
        state.SkipWithError("SubmitJob");
        return;
      }
    }
    WatchToEnd(stub.get(), job.job_id(), true);
    WaitForEnd(stub.get(), std::chrono::milliseconds(1), &job);
    remote.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (job.state() != v1::JOB_STATE_SUCCEEDED) {
      state.SkipWithError(
          ("the job did not succeed: " + v1::JobState_Name(job.state()) + " " + job.error())
              .c_str());
      return;
    }
    queued.push_back(SecondsBetween(job.created_at(), job.started_at()));
  }
  daemon.Shutdown();
  std::filesystem::remove_all(dir);
  // The fastest of each: this VM's drift and neighbours only ever add time, and a median of
  // five alternating runs was seen to come out negative when the machine slowed mid-run.
  const double l = *std::min_element(local.begin(), local.end());
  const double r = *std::min_element(remote.begin(), remote.end());
  state.counters["in_process_s"] = l;
  state.counters["daemon_s"] = r;
  state.counters["overhead_s"] = r - l;
  state.counters["overhead_pct"] = 100 * (r - l) / l;
  state.counters["in_process_median_s"] = Median(local);
  state.counters["daemon_median_s"] = Median(remote);
  state.counters["submit_to_running_s"] = Median(queued);
}
BENCHMARK(BM_DaemonOverheadPerJob)->Iterations(5)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
