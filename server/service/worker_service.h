// kerf.v1.WorkerService (worker.proto) on gRPC's callback API, over a JobManager's leases:
// what a kerf-worker calls. Handlers only translate, as JobService's do; none waits (a Lease
// that waits for work is answered later, from another thread). Every call needs a worker
// token when the server has tokens (caller_check.h); a client's token cannot lease.
#pragma once

#include "kerf/v1/worker.grpc.pb.h"
#include "access/access.h"
#include "service/job_manager.h"

namespace kerf::server {

class WorkerService final : public kerf::v1::WorkerService::CallbackService {
 public:
  WorkerService(JobManager& manager, const Access& access) : manager_(manager), access_(access) {}

  // How long an idle worker that asked not to wait should wait before it asks again, and the
  // longest a Lease may wait for work.
  static constexpr double kIdleRetryS = 0.5;
  static constexpr double kMostWaitS = 60.0;

  grpc::ServerUnaryReactor* Lease(grpc::CallbackServerContext* context, const kerf::v1::LeaseRequest* request,
                                  kerf::v1::LeaseResponse* response) override;
  grpc::ServerUnaryReactor* Report(grpc::CallbackServerContext* context, const kerf::v1::ReportRequest* request,
                                   kerf::v1::ReportResponse* response) override;
  grpc::ServerUnaryReactor* UploadRecord(grpc::CallbackServerContext* context, const kerf::v1::RecordChunk* request,
                                         kerf::v1::UploadResponse* response) override;
  grpc::ServerUnaryReactor* Complete(grpc::CallbackServerContext* context, const kerf::v1::CompleteRequest* request,
                                     kerf::v1::CompleteResponse* response) override;
  grpc::ServerWriteReactor<kerf::v1::ArtifactChunk>* DownloadResumeRecord(
      grpc::CallbackServerContext* context, const kerf::v1::ResumeRecordRequest* request) override;

 private:
  JobManager& manager_;
  const Access& access_;
};

}  // namespace kerf::server
