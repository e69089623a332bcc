#include "service/job_service.h"

#include "service/caller_check.h"
#include "service/download_reactor.h"
#include "service/status.h"
#include "service/watch_reactor.h"

namespace kerf::server {

grpc::ServerUnaryReactor* JobService::Submit(grpc::CallbackServerContext* context,
                                             const kerf::v1::SubmitRequest* request, kerf::v1::Job* response) {
  return answer(context, [&] {
    const Caller caller = authorize(*context, access_, Permission::kSubmit, "Submit");
    *response = manager_.submit(*request, caller.name);
  });
}

grpc::ServerWriteReactor<kerf::v1::WatchEvent>* JobService::Watch(grpc::CallbackServerContext* context,
                                                                  const kerf::v1::WatchRequest* request) {
  std::shared_ptr<JobFeed> feed;
  const grpc::Status status = guarded([&] {
    authorize(*context, access_, Permission::kRead, "Watch");
    require_job_id(request->job_id());
    feed = manager_.feed(request->job_id());
  });
  if (!status.ok()) return new RefusedStream<kerf::v1::WatchEvent>(status);
  return new WatchReactor(std::move(feed), request->skip_snapshots());
}

grpc::ServerUnaryReactor* JobService::Get(grpc::CallbackServerContext* context, const kerf::v1::GetRequest* request,
                                          kerf::v1::Job* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kRead, "Get");
    require_job_id(request->job_id());
    *response = manager_.get(request->job_id());
  });
}

grpc::ServerUnaryReactor* JobService::List(grpc::CallbackServerContext* context, const kerf::v1::ListRequest* request,
                                           kerf::v1::ListResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kRead, "List");
    *response = manager_.list(*request);
  });
}

// A running job is answered by its worker once the run has stopped: this thread, one of gRPC's,
// does not wait for the engine.
grpc::ServerUnaryReactor* JobService::Cancel(grpc::CallbackServerContext* context,
                                             const kerf::v1::CancelRequest* request, kerf::v1::Job* response) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  bool answered_now = true;
  const grpc::Status status = guarded([&] {
    const Caller caller = authorize(*context, access_, Permission::kSubmit, "Cancel");
    require_job_id(request->job_id());
    std::optional<kerf::v1::Job> now = manager_.cancel(request->job_id(), caller, [reactor, response](const kerf::v1::Job& job) {
      *response = job;
      reactor->Finish(grpc::Status::OK);
    });
    if (now) {
      *response = std::move(*now);
    } else {
      answered_now = false;
    }
  });
  if (answered_now) reactor->Finish(status);
  return reactor;
}

grpc::ServerUnaryReactor* JobService::GetResult(grpc::CallbackServerContext* context,
                                                const kerf::v1::GetResultRequest* request,
                                                kerf::v1::ResultResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kRead, "GetResult");
    require_job_id(request->job_id());
    *response = manager_.result(request->job_id());
  });
}

grpc::ServerUnaryReactor* JobService::QueryResults(grpc::CallbackServerContext* context,
                                                   const kerf::v1::QueryResultsRequest* request,
                                                   kerf::v1::QueryResultsResponse* response) {
  return answer(context, [&] {
    authorize(*context, access_, Permission::kRead, "QueryResults");
    *response = manager_.query(*request);
  });
}

grpc::ServerWriteReactor<kerf::v1::ArtifactChunk>* JobService::DownloadArtifact(
    grpc::CallbackServerContext* context, const kerf::v1::DownloadArtifactRequest* request) {
  std::string path;
  const grpc::Status status = guarded([&] {
    authorize(*context, access_, Permission::kRead, "DownloadArtifact");
    require_job_id(request->job_id());
    path = manager_.artifact_path(request->job_id());
  });
  if (!status.ok()) return new RefusedStream<kerf::v1::ArtifactChunk>(status);
  return new DownloadReactor(path);
}

}  // namespace kerf::server
