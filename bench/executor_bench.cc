// The Slurm executor against the local one (issue 10). Needs a Slurm cluster with SLURM_CONF set
// (e.g. `deploy/slurm/local-cluster.sh up && eval "$(deploy/slurm/local-cluster.sh env)"`);
// without one the Slurm benchmarks report an error and the local ones still run.
//   BM_SweepOf20/local, /slurm: a sweep of 20 short cases (0.5 s simulated each), from
//     SubmitSweep to each job's first RUNNING (mean, max) and to the last job's end.
//   BM_IngestFromWorkers: events per second the daemon takes in from 20 workers reporting
//     concurrently over gRPC (batches of 10 progress events, as ReportWork carries them).
#include <filesystem>
#include <map>
#include <thread>

#include <benchmark/benchmark.h>
#include <grpcpp/grpcpp.h>

#include "bench/daemon_fixtures.h"
#include "server/daemon.h"
#include "server/job_manager.h"
#include "server/service.h"
#include "storage/database.h"
#include "storage/stores.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace {

namespace v1 = wheelwear::v1;
using Clock = std::chrono::steady_clock;

using wheelwear::bench::LoopbackDaemon;
using wheelwear::bench::QuickSpec;
using wheelwear::bench::TempData;

void BM_SweepOf20(benchmark::State& state, const std::string& executor) {
  if (executor == "slurm" && std::getenv("SLURM_CONF") == nullptr) {
    state.SkipWithError("no Slurm: SLURM_CONF is not set (deploy/slurm/local-cluster.sh)");
    return;
  }
  for (auto _ : state) {
    const auto dir = TempData(executor);
    wheelwear::server::DaemonConfig config = LoopbackDaemon(dir, 2);
    config.executor = executor;
    config.slurm.worker_binary = WHEELWEARD_BINARY;
    wheelwear::server::Daemon daemon;
    auto stub = wheelwear::bench::StartDaemon(state, config, &daemon);
    if (stub == nullptr) return;
    v1::SubmitSweepRequest request;
    *request.mutable_base() = QuickSpec(0.5);
    auto* p = request.add_parameters();
    p->set_path("track.seed");
    p->mutable_range()->set_start(1);
    p->mutable_range()->set_stop(20);
    p->mutable_range()->set_step(1);
    v1::Sweep sweep;
    const auto start = Clock::now();
    {
      grpc::ClientContext context;
      if (grpc::Status s = stub->SubmitSweep(&context, request, &sweep); !s.ok()) {
        state.SkipWithError(s.error_message().c_str());
        return;
      }
    }
    std::map<std::string, double> first_running_s;
    double total_s = 0;
    while (true) {
      grpc::ClientContext context;
      v1::GetSweepRequest get;
      get.set_sweep_id(sweep.sweep_id());
      v1::Sweep now;
      stub->GetSweep(&context, get, &now);
      const double t = std::chrono::duration<double>(Clock::now() - start).count();
      int ended = 0;
      for (const auto& j : now.jobs()) {
        if (j.state() != v1::JOB_STATE_QUEUED) first_running_s.emplace(j.job_id(), t);
        if (j.state() != v1::JOB_STATE_QUEUED && j.state() != v1::JOB_STATE_RUNNING) ++ended;
      }
      if (ended == now.jobs_size() || t > 600) {
        total_s = t;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    double sum = 0, max = 0;
    for (const auto& [id, t] : first_running_s) {
      sum += t;
      max = std::max(max, t);
    }
    state.counters["first_running_mean_s"] =
        sum / static_cast<double>(std::max<size_t>(1, first_running_s.size()));
    state.counters["first_running_max_s"] = max;
    state.counters["total_s"] = total_s;
    daemon.Shutdown();
    std::filesystem::remove_all(dir);
  }
}
BENCHMARK_CAPTURE(BM_SweepOf20, local, std::string("local"))->Iterations(1)->UseRealTime();
BENCHMARK_CAPTURE(BM_SweepOf20, slurm, std::string("slurm"))->Iterations(1)->UseRealTime();

// The daemon's own stack (database, job manager, service) with the Slurm executor's protocol but
// no dispatcher: the jobs' worker records are written here, and 20 threads play the workers.
void BM_IngestFromWorkers(benchmark::State& state) {
  constexpr int kWorkers = 20;
  constexpr int kBatches = 50;
  constexpr int kPerBatch = 10;
  const auto dir = TempData("ingest");
  std::unique_ptr<wheelwear::storage::Database> db;
  if (!wheelwear::storage::Database::Open(dir / "wheelwear.db", &db).ok()) {
    state.SkipWithError("cannot open the database");
    return;
  }
  std::unique_ptr<wheelwear::storage::Database> reader;
  if (!wheelwear::storage::Database::Open(dir / "wheelwear.db", &reader).ok()) {
    state.SkipWithError("cannot open the database twice");
    return;
  }
  wheelwear::server::JobManagerOptions options;
  options.executor = wheelwear::server::ExecutorKind::kSlurm;
  wheelwear::server::JobManager jobs(db.get(), options, reader.get());
  wheelwear::server::WheelwearService service(db->schema_version(),
                                              std::chrono::system_clock::now(), &jobs);
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  auto server = builder.BuildAndStart();
  auto stub = wheelwear::bench::LoopbackStub(port);

  for (auto _ : state) {
    std::vector<std::string> ids;
    for (int w = 0; w < kWorkers; ++w) {
      v1::SubmitJobRequest request;
      *request.mutable_spec() = QuickSpec(1);
      grpc::ClientContext context;
      v1::Job job;
      stub->SubmitJob(&context, request, &job);
      ids.push_back(job.job_id());
      // No other thread uses the database while no call is in flight.
      wheelwear::storage::ExecutorStore(db.get()).Put(job.job_id(), "slurm", "t-" + job.job_id(),
                                                      0);
    }
    const auto start = Clock::now();
    std::vector<std::thread> workers;
    std::atomic<int> failures{0};
    for (int w = 0; w < kWorkers; ++w) {
      workers.emplace_back([&, w] {
        const std::string id = ids[static_cast<size_t>(w)];
        auto call = [&](auto method, const auto& request, auto* response) {
          grpc::ClientContext context;
          context.AddMetadata("authorization", "Bearer t-" + id);
          return ((*stub).*method)(&context, request, response);
        };
        v1::StartWorkRequest start_request;
        start_request.set_job_id(id);
        v1::StartWorkResponse started;
        if (!call(&v1::Wheelwear::Stub::StartWork, start_request, &started).ok()) ++failures;
        std::uint64_t seq = 1;
        for (int b = 0; b < kBatches; ++b) {
          v1::ReportWorkRequest report;
          report.set_job_id(id);
          report.set_first_worker_seq(seq);
          for (int e = 0; e < kPerBatch; ++e) {
            auto* p = report.add_events()->mutable_progress();
            p->set_fraction(static_cast<double>(seq) / (kBatches * kPerBatch));
            p->set_simulated_time_s(0.5 * static_cast<double>(seq));
            ++seq;
          }
          v1::ReportWorkResponse answer;
          if (!call(&v1::Wheelwear::Stub::ReportWork, report, &answer).ok()) ++failures;
        }
      });
    }
    for (auto& t : workers) t.join();
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    state.counters["events_per_s"] = kWorkers * kBatches * kPerBatch / s;
    if (failures > 0) state.SkipWithError("some reports failed");
  }
  server->Shutdown();
  jobs.Shutdown();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_IngestFromWorkers)->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
