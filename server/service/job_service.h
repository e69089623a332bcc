// kerf.v1.JobService on gRPC's callback API, over a JobManager. Handlers only translate:
// requests to the manager's calls, ServiceError to a grpc::Status with its code; no handler
// blocks on a simulation (those run on the manager's workers). Every call first passes the
// access check (caller_check.h): reads need a read or submit token, Submit and Cancel a
// submit token.
#pragma once

#include "kerf/v1/service.grpc.pb.h"
#include "access/access.h"
#include "service/job_manager.h"

namespace kerf::server {

class JobService final : public kerf::v1::JobService::CallbackService {
 public:
  JobService(JobManager& manager, const Access& access) : manager_(manager), access_(access) {}

  grpc::ServerUnaryReactor* Submit(grpc::CallbackServerContext* context, const kerf::v1::SubmitRequest* request,
                                   kerf::v1::Job* response) override;
  grpc::ServerWriteReactor<kerf::v1::WatchEvent>* Watch(grpc::CallbackServerContext* context,
                                                        const kerf::v1::WatchRequest* request) override;
  grpc::ServerUnaryReactor* Get(grpc::CallbackServerContext* context, const kerf::v1::GetRequest* request,
                                kerf::v1::Job* response) override;
  grpc::ServerUnaryReactor* List(grpc::CallbackServerContext* context, const kerf::v1::ListRequest* request,
                                 kerf::v1::ListResponse* response) override;
  grpc::ServerUnaryReactor* Cancel(grpc::CallbackServerContext* context, const kerf::v1::CancelRequest* request,
                                   kerf::v1::Job* response) override;
  grpc::ServerUnaryReactor* GetResult(grpc::CallbackServerContext* context,
                                      const kerf::v1::GetResultRequest* request,
                                      kerf::v1::ResultResponse* response) override;
  grpc::ServerUnaryReactor* QueryResults(grpc::CallbackServerContext* context,
                                         const kerf::v1::QueryResultsRequest* request,
                                         kerf::v1::QueryResultsResponse* response) override;
  grpc::ServerWriteReactor<kerf::v1::ArtifactChunk>* DownloadArtifact(
      grpc::CallbackServerContext* context, const kerf::v1::DownloadArtifactRequest* request) override;

 private:
  JobManager& manager_;
  const Access& access_;
};

}  // namespace kerf::server
