#include "service/worker_service.h"

#include "service/caller_check.h"
#include "service/download_reactor.h"
#include "service/status.h"
#include "service/watch_reactor.h"
#include "kerf/util/format.h"

namespace kerf::server {

namespace {

void require_lease_id(const std::string& lease_id) {
  if (lease_id.empty()) throw ServiceError(ErrorKind::kInvalidArgument, "lease_id is empty: name the lease Lease gave");
}

}  // namespace

// A long poll: the reactor is finished by whoever gives the answer (this thread, a submit's,
// or the manager's watch loop), so that no gRPC thread waits for work.
grpc::ServerUnaryReactor* WorkerService::Lease(grpc::CallbackServerContext* context,
                                               const kerf::v1::LeaseRequest* request,
                                               kerf::v1::LeaseResponse* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  std::string worker = request->worker();
  const grpc::Status refused = guarded([&] {
    const Caller caller = authorize(*context, access_, Permission::kLease, "Lease");
    if (request->worker().empty()) {
      throw ServiceError(ErrorKind::kInvalidArgument, "worker is empty: a worker names itself (host/pid)");
    }
    if (!(request->wait_s() >= 0.0 && request->wait_s() <= kMostWaitS)) {
      throw ServiceError(ErrorKind::kInvalidArgument, "wait_s = " + format_number(request->wait_s()) +
                                                          " is out of range: 0 to 60 s");
    }
    // The name a worker gives itself is its own word; the token's name is the server's.
    if (!caller.name.empty()) worker = caller.name + " (" + echoed(request->worker()) + ")";
    if (manager_.barred(worker)) {
      throw ServiceError(ErrorKind::kPermissionDenied,
                         "worker " + worker + " reported a result this server's own run did not repeat: it is given "
                         "no more jobs until the server restarts");
    }
  });
  if (!refused.ok()) {
    reactor->Finish(refused);
    return reactor;
  }
  const double timeout_s = manager_.lease_timeout_s();
  const bool waits = request->wait_s() > 0.0;
  manager_.lease_when_ready(
      worker, request->wait_s(), [context] { return context->IsCancelled(); },
      [this, reactor, response, timeout_s, waits](std::optional<JobManager::WorkerLease> lease) {
        if (lease) {
          // An earlier attempt's checkpoint, if one can be read, for the worker to go on from.
          if (const auto resume = manager_.resume_point(lease->job)) response->set_resume_from_s(resume->checkpoint.t);
          response->set_lease_id(lease->lease_id);
          *response->mutable_job() = std::move(lease->job);
        } else if (!waits) {
          response->set_retry_after_s(kIdleRetryS);
        }
        response->set_lease_timeout_s(timeout_s);
        response->set_max_steps(manager_.max_job_steps());
        reactor->Finish(grpc::Status::OK);
      });
  return reactor;
}

grpc::ServerUnaryReactor* WorkerService::Report(grpc::CallbackServerContext* context,
                                                const kerf::v1::ReportRequest* request,
                                                kerf::v1::ReportResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kLease, "Report");
    require_lease_id(request->lease_id());
    response->set_stop(manager_.report(request->lease_id(), request->has_progress() ? &request->progress() : nullptr,
                                       request->has_snapshot() ? &request->snapshot() : nullptr));
  });
}

grpc::ServerUnaryReactor* WorkerService::UploadRecord(grpc::CallbackServerContext* context,
                                                      const kerf::v1::RecordChunk* request,
                                                      kerf::v1::UploadResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kLease, "UploadRecord");
    require_lease_id(request->lease_id());
    response->set_received_bytes(manager_.upload(request->lease_id(), request->offset(), request->data()));
  });
}

grpc::ServerUnaryReactor* WorkerService::Complete(grpc::CallbackServerContext* context,
                                                  const kerf::v1::CompleteRequest* request,
                                                  kerf::v1::CompleteResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kLease, "Complete");
    require_lease_id(request->lease_id());
    *response->mutable_job() = manager_.complete(*request);
  });
}

}  // namespace kerf::server

namespace kerf::server {

grpc::ServerWriteReactor<kerf::v1::ArtifactChunk>* WorkerService::DownloadResumeRecord(
    grpc::CallbackServerContext* context, const kerf::v1::ResumeRecordRequest* request) {
  std::string path;
  const grpc::Status status = guarded([&] {
    authorize(*context, access_, Permission::kLease, "DownloadResumeRecord");
    require_lease_id(request->lease_id());
    path = manager_.resume_record(request->lease_id());
  });
  if (!status.ok()) return new RefusedStream<kerf::v1::ArtifactChunk>(status);
  return new DownloadReactor(path);
}

}  // namespace kerf::server
