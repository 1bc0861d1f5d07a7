// The wheelwear.v1.Wheelwear gRPC service: a thin layer over the JobManager that checks the
// bearer token of each call (when the daemon has tokens) and the request's ids.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "server/job_manager.h"
#include "wheelwear/v1/service.grpc.pb.h"

namespace wheelwear::server {

// WatchJob runs on the callback API (a reactor per watcher, no thread: watch_reactor.h); the
// rest are synchronous.
class WheelwearService final : public wheelwear::v1::Wheelwear::WithCallbackMethod_WatchJob<
                                   wheelwear::v1::Wheelwear::Service> {
 public:
  // With `api_tokens`, every call but those of the worker protocol (which carry their job's own
  // token) must bear one of them; none: calls are not authenticated.
  WheelwearService(int database_schema_version, std::chrono::system_clock::time_point started_at,
                   JobManager* jobs, std::vector<std::string> api_tokens = {})
      : database_schema_version_(database_schema_version),
        started_at_(started_at),
        jobs_(jobs),
        api_tokens_(std::move(api_tokens)) {}

  grpc::Status GetServerInfo(grpc::ServerContext* context,
                             const wheelwear::v1::GetServerInfoRequest* request,
                             wheelwear::v1::ServerInfo* response) override;

  grpc::Status GetStatus(grpc::ServerContext* context, const v1::GetStatusRequest* request,
                         v1::ServerStatus* response) override;
  grpc::Status ComputeContactGeometry(grpc::ServerContext* context,
                                      const v1::ComputeContactGeometryRequest* request,
                                      v1::ComputeContactGeometryResponse* response) override;
  grpc::Status EvaluateContact(grpc::ServerContext* context,
                               const wheelwear::v1::EvaluateContactRequest* request,
                               wheelwear::v1::EvaluateContactResponse* response) override;
  grpc::Status EvaluateWheelsetContact(
      grpc::ServerContext* context, const wheelwear::v1::EvaluateWheelsetContactRequest* request,
      wheelwear::v1::EvaluateWheelsetContactResponse* response) override;

  grpc::Status SubmitJob(grpc::ServerContext* context, const v1::SubmitJobRequest* request,
                         v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request,
                      v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::ServerWriteReactor<v1::JobEvent>* WatchJob(grpc::CallbackServerContext* context,
                                                   const v1::WatchJobRequest* request) override;
  grpc::Status GetResult(grpc::ServerContext* context, const v1::GetResultRequest* request,
                         v1::Result* response) override;
  grpc::Status GetWearHistory(grpc::ServerContext* context,
                              const v1::GetWearHistoryRequest* request,
                              v1::WearHistory* response) override;
  grpc::Status StreamWearHistory(grpc::ServerContext* context,
                                 const v1::GetWearHistoryRequest* request,
                                 grpc::ServerWriter<v1::WearHistory>* writer) override;
  grpc::Status GetTimeHistory(grpc::ServerContext* context,
                              const v1::GetTimeHistoryRequest* request,
                              grpc::ServerWriter<v1::HistoryChunk>* writer) override;
  grpc::Status GetWearDepth(grpc::ServerContext* context, const v1::GetWearDepthRequest* request,
                            grpc::ServerWriter<v1::WearDepth>* writer) override;
  grpc::Status DeleteJob(grpc::ServerContext* context, const v1::DeleteJobRequest* request,
                         v1::DeleteJobResponse* response) override;
  grpc::Status UploadProfile(grpc::ServerContext* context, const v1::UploadProfileRequest* request,
                             v1::Profile* response) override;
  grpc::Status GetProfile(grpc::ServerContext* context, const v1::GetProfileRequest* request,
                          v1::Profile* response) override;
  grpc::Status ListProfiles(grpc::ServerContext* context, const v1::ListProfilesRequest* request,
                            v1::ListProfilesResponse* response) override;
  grpc::Status DeleteProfile(grpc::ServerContext* context, const v1::DeleteProfileRequest* request,
                             v1::DeleteProfileResponse* response) override;
  grpc::Status SubmitSweep(grpc::ServerContext* context, const v1::SubmitSweepRequest* request,
                           v1::Sweep* response) override;
  grpc::Status GetSweep(grpc::ServerContext* context, const v1::GetSweepRequest* request,
                        v1::Sweep* response) override;
  grpc::Status StartWork(grpc::ServerContext* context, const v1::StartWorkRequest* request,
                         v1::StartWorkResponse* response) override;
  grpc::Status ReportWork(grpc::ServerContext* context, const v1::ReportWorkRequest* request,
                          v1::ReportWorkResponse* response) override;

 private:
  grpc::Status Authorize(const grpc::ServerContextBase& context) const;

  int database_schema_version_;
  std::chrono::system_clock::time_point started_at_;
  JobManager* jobs_;
  std::vector<std::string> api_tokens_;
};

}  // namespace wheelwear::server
