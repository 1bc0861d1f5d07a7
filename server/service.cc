#include "server/service.h"

#include <algorithm>

#include <google/protobuf/util/time_util.h>

#include "api/contact.h"
#include "api/wheelset_contact.h"
#include "server/auth.h"
#include "server/grpc_status.h"
#include "server/watch_reactor.h"
#include "wheelwear/version.h"

namespace wheelwear::server {

grpc::Status WheelwearService::Authorize(const grpc::ServerContextBase& context) const {
  if (api_tokens_.empty()) return grpc::Status::OK;
  const std::string token = BearerToken(context);
  bool ok = false;
  for (const auto& t : api_tokens_) ok = SameToken(token, t) || ok;
  if (ok) return grpc::Status::OK;
  return {grpc::StatusCode::UNAUTHENTICATED,
          token.empty() ? "this daemon wants a bearer token (authorization: Bearer <token>; "
                          "wheelwear --token-file)"
                        : "the bearer token is not one this daemon accepts"};
}

grpc::Status WheelwearService::GetServerInfo(grpc::ServerContext* context,
                                             const wheelwear::v1::GetServerInfoRequest* /*request*/,
                                             wheelwear::v1::ServerInfo* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  response->set_version(kVersion);
  response->set_api_version(kApiVersion);
  response->set_database_schema_version(database_schema_version_);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(started_at_.time_since_epoch()).count();
  *response->mutable_started_at() = google::protobuf::util::TimeUtil::MillisecondsToTimestamp(ms);
  return grpc::Status::OK;
}

grpc::Status WheelwearService::GetStatus(grpc::ServerContext* context,
                                         const v1::GetStatusRequest* /*request*/,
                                         v1::ServerStatus* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return jobs_->Status(response);
}

grpc::Status WheelwearService::ComputeContactGeometry(
    grpc::ServerContext* context, const v1::ComputeContactGeometryRequest* request,
    v1::ComputeContactGeometryResponse* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return ToGrpcStatus(api::ComputeContactGeometry(*request, jobs_->Profiles(), response));
}

grpc::Status WheelwearService::EvaluateContact(grpc::ServerContext* context,
                                               const wheelwear::v1::EvaluateContactRequest* request,
                                               wheelwear::v1::EvaluateContactResponse* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return ToGrpcStatus(api::EvaluateContact(*request, response));
}

grpc::Status WheelwearService::EvaluateWheelsetContact(
    grpc::ServerContext* context, const v1::EvaluateWheelsetContactRequest* request,
    v1::EvaluateWheelsetContactResponse* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return ToGrpcStatus(api::EvaluateWheelsetContact(*request, jobs_->Profiles(), response));
}

namespace {

grpc::Status RequireJobId(const std::string& job_id) {
  if (job_id.empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "job_id: must not be empty"};
  return grpc::Status::OK;
}

// A stored stream's messages in order, CANCELLED when the reader goes away.
template <typename Message>
grpc::Status WriteAll(const std::vector<Message>& messages, grpc::ServerWriter<Message>* writer) {
  for (const Message& m : messages) {
    if (!writer->Write(m)) return {grpc::StatusCode::CANCELLED, "the reader went away"};
  }
  return grpc::Status::OK;
}

}  // namespace

grpc::Status WheelwearService::SubmitJob(grpc::ServerContext* context,
                                         const v1::SubmitJobRequest* request, v1::Job* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return jobs_->Submit(*request, response);
}

grpc::Status WheelwearService::GetJob(grpc::ServerContext* context,
                                      const v1::GetJobRequest* request, v1::Job* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->Get(request->job_id(), response);
}

grpc::Status WheelwearService::ListJobs(grpc::ServerContext* context,
                                        const v1::ListJobsRequest* request,
                                        v1::ListJobsResponse* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (request->page_size() < 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "page_size: must not be negative"};
  }
  return jobs_->List(*request, response);
}

grpc::Status WheelwearService::CancelJob(grpc::ServerContext* context,
                                         const v1::CancelJobRequest* request, v1::Job* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->Cancel(request->job_id(), response);
}

// Streams every stored event after `after_seq`, then live ones as they are persisted, and ends
// once the job has ended and its last event was sent. A client that reconnects with the last seq
// it saw misses nothing and sees nothing twice.
grpc::ServerWriteReactor<v1::JobEvent>* WheelwearService::WatchJob(
    grpc::CallbackServerContext* context, const v1::WatchJobRequest* request) {
  grpc::Status refused = Authorize(*context);
  if (refused.ok()) refused = RequireJobId(request->job_id());
  return new WatchReactor(jobs_, *request, refused);  // deletes itself when done
}

grpc::Status WheelwearService::GetResult(grpc::ServerContext* context,
                                         const v1::GetResultRequest* request,
                                         v1::Result* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->Result(request->job_id(), response);
}

grpc::Status WheelwearService::GetWearHistory(grpc::ServerContext* context,
                                              const v1::GetWearHistoryRequest* request,
                                              v1::WearHistory* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  if (grpc::Status s = jobs_->History(*request, response); !s.ok()) return s;
  // Said here, in words, rather than by gRPC's "larger than max" after the work is done.
  if (const size_t bytes = response->ByteSizeLong(); bytes > jobs_->max_message_bytes()) {
    response->Clear();
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "the wear history is " + std::to_string(bytes) +
                " bytes, more than one message may carry (--max-message-bytes " +
                std::to_string(jobs_->max_message_bytes()) +
                "); read it with StreamWearHistory, as the CLI does"};
  }
  return grpc::Status::OK;
}

grpc::Status WheelwearService::StreamWearHistory(grpc::ServerContext* context,
                                                 const v1::GetWearHistoryRequest* request,
                                                 grpc::ServerWriter<v1::WearHistory>* writer) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  v1::WearHistory all;
  if (grpc::Status s = jobs_->History(*request, &all); !s.ok()) return s;
  // Within any limit the daemon may be given (at least 64 KiB), with room for the framing.
  const size_t chunk_bytes = std::min<size_t>(1 << 20, jobs_->max_message_bytes() / 2);
  v1::WearHistory chunk;
  size_t bytes = 0;
  const auto flush = [&] {
    chunk.set_job_id(all.job_id());
    chunk.set_wheel(all.wheel());
    const bool written = writer->Write(chunk);
    chunk.Clear();
    bytes = 0;
    return written;
  };
  for (auto& snapshot : *all.mutable_snapshots()) {
    const size_t size = snapshot.ByteSizeLong();
    if (bytes > 0 && bytes + size > chunk_bytes && !flush()) {
      return {grpc::StatusCode::CANCELLED, "the reader went away"};
    }
    bytes += size;
    *chunk.add_snapshots() = std::move(snapshot);
  }
  // The last chunk, and one (empty) for a history without snapshots: the reader always learns
  // the job and wheel.
  if ((chunk.snapshots_size() > 0 || all.snapshots_size() == 0) && !flush()) {
    return {grpc::StatusCode::CANCELLED, "the reader went away"};
  }
  return grpc::Status::OK;
}

grpc::Status WheelwearService::GetTimeHistory(grpc::ServerContext* context,
                                              const v1::GetTimeHistoryRequest* request,
                                              grpc::ServerWriter<v1::HistoryChunk>* writer) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  std::vector<v1::HistoryChunk> chunks;
  if (grpc::Status s = jobs_->TimeHistory(request->job_id(), &chunks); !s.ok()) return s;
  return WriteAll(chunks, writer);
}

grpc::Status WheelwearService::GetWearDepth(grpc::ServerContext* context,
                                            const v1::GetWearDepthRequest* request,
                                            grpc::ServerWriter<v1::WearDepth>* writer) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  std::vector<v1::WearDepth> depths;
  if (grpc::Status s = jobs_->WearDepth(request->job_id(), &depths); !s.ok()) return s;
  return WriteAll(depths, writer);
}

grpc::Status WheelwearService::DeleteJob(grpc::ServerContext* context,
                                         const v1::DeleteJobRequest* request,
                                         v1::DeleteJobResponse* /*response*/) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->Delete(request->job_id());
}

grpc::Status WheelwearService::UploadProfile(grpc::ServerContext* context,
                                             const v1::UploadProfileRequest* request,
                                             v1::Profile* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return jobs_->UploadProfile(*request, response);
}

grpc::Status WheelwearService::GetProfile(grpc::ServerContext* context,
                                          const v1::GetProfileRequest* request,
                                          v1::Profile* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (request->name().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "name: is empty"};
  return jobs_->GetProfile(request->name(), response);
}

grpc::Status WheelwearService::ListProfiles(grpc::ServerContext* context,
                                            const v1::ListProfilesRequest* request,
                                            v1::ListProfilesResponse* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (request->page_size() < 0) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "page_size: must not be negative"};
  }
  return jobs_->ListProfiles(*request, response);
}

grpc::Status WheelwearService::DeleteProfile(grpc::ServerContext* context,
                                             const v1::DeleteProfileRequest* request,
                                             v1::DeleteProfileResponse* /*response*/) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (request->name().empty()) return {grpc::StatusCode::INVALID_ARGUMENT, "name: is empty"};
  return jobs_->DeleteProfile(request->name());
}

grpc::Status WheelwearService::SubmitSweep(grpc::ServerContext* context,
                                           const v1::SubmitSweepRequest* request,
                                           v1::Sweep* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  return jobs_->SubmitSweep(*request, response);
}

grpc::Status WheelwearService::GetSweep(grpc::ServerContext* context,
                                        const v1::GetSweepRequest* request, v1::Sweep* response) {
  if (grpc::Status a = Authorize(*context); !a.ok()) return a;
  if (request->sweep_id().empty()) {
    return {grpc::StatusCode::INVALID_ARGUMENT, "sweep_id: must not be empty"};
  }
  return jobs_->GetSweep(request->sweep_id(), response);
}

grpc::Status WheelwearService::StartWork(grpc::ServerContext* context,
                                         const v1::StartWorkRequest* request,
                                         v1::StartWorkResponse* response) {
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->StartWork(BearerToken(*context), *request, response);
}

grpc::Status WheelwearService::ReportWork(grpc::ServerContext* context,
                                          const v1::ReportWorkRequest* request,
                                          v1::ReportWorkResponse* response) {
  if (grpc::Status s = RequireJobId(request->job_id()); !s.ok()) return s;
  return jobs_->ReportWork(BearerToken(*context), *request, response);
}

}  // namespace wheelwear::server
