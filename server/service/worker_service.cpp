#include "service/worker_service.h"

#include "service/status.h"

namespace kerf::server {

namespace {

void require_lease_id(const std::string& lease_id) {
  if (lease_id.empty()) throw ServiceError(ErrorKind::kInvalidArgument, "lease_id is empty: name the lease Lease gave");
}

}  // namespace

grpc::ServerUnaryReactor* WorkerService::Lease(grpc::CallbackServerContext* context,
                                               const kerf::v1::LeaseRequest* request,
                                               kerf::v1::LeaseResponse* response) {
  return answer(context, [&] {
    if (request->worker().empty()) {
      throw ServiceError(ErrorKind::kInvalidArgument, "worker is empty: a worker names itself (host/pid)");
    }
    if (std::optional<JobManager::WorkerLease> lease = manager_.lease(request->worker())) {
      response->set_lease_id(lease->lease_id);
      *response->mutable_job() = std::move(lease->job);
    } else {
      response->set_retry_after_s(kIdleRetryS);
    }
    response->set_lease_timeout_s(manager_.lease_timeout_s());
  });
}

grpc::ServerUnaryReactor* WorkerService::Report(grpc::CallbackServerContext* context,
                                                const kerf::v1::ReportRequest* request,
                                                kerf::v1::ReportResponse* response) {
  return answer(context, [&] {
    require_lease_id(request->lease_id());
    response->set_stop(manager_.report(request->lease_id(), request->has_progress() ? &request->progress() : nullptr,
                                       request->has_snapshot() ? &request->snapshot() : nullptr));
  });
}

grpc::ServerUnaryReactor* WorkerService::UploadRecord(grpc::CallbackServerContext* context,
                                                      const kerf::v1::RecordChunk* request,
                                                      kerf::v1::UploadResponse* response) {
  return answer(context, [&] {
    require_lease_id(request->lease_id());
    response->set_received_bytes(manager_.upload(request->lease_id(), request->offset(), request->data()));
  });
}

grpc::ServerUnaryReactor* WorkerService::Complete(grpc::CallbackServerContext* context,
                                                  const kerf::v1::CompleteRequest* request,
                                                  kerf::v1::CompleteResponse* response) {
  return answer(context, [&] {
    require_lease_id(request->lease_id());
    *response->mutable_job() = manager_.complete(*request);
  });
}

}  // namespace kerf::server
