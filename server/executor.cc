#include "server/executor.h"

#include "server/auth.h"

namespace wheelwear::server {
namespace {

grpc::Status NoWorkerToken(const std::string& job_id) {
  return {grpc::StatusCode::UNAUTHENTICATED,
          "no valid worker token for job " + job_id + " (authorization: Bearer <token>)"};
}

}  // namespace

std::optional<ExecutorKind> ExecutorKindFromName(std::string_view name) {
  if (name == "local") return ExecutorKind::kLocal;
  if (name == "slurm") return ExecutorKind::kSlurm;
  return std::nullopt;
}

const char* ExecutorKindName(ExecutorKind kind) {
  return kind == ExecutorKind::kSlurm ? "slurm" : "local";
}

grpc::Status AuthorizeWorker(storage::Database* db, const std::string& job_id,
                             const std::string& token, storage::ExecutorJob* record) {
  if (token.empty() || !storage::ExecutorStore(db).Get(job_id, record).ok() ||
      !SameToken(token, record->token)) {
    return NoWorkerToken(job_id);
  }
  return grpc::Status::OK;
}

// An executor without workers of its own has handed out no token: every call is refused as a
// wrong token would be.
grpc::Status Executor::StartWork(const std::string& /*token*/, const v1::StartWorkRequest& request,
                                 v1::StartWorkResponse* /*response*/) {
  return NoWorkerToken(request.job_id());
}

grpc::Status Executor::ReportWork(const std::string& /*token*/,
                                  const v1::ReportWorkRequest& request,
                                  v1::ReportWorkResponse* /*response*/) {
  return NoWorkerToken(request.job_id());
}

}  // namespace wheelwear::server
