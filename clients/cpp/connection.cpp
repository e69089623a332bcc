#include "connection.h"

#include "kerf/channel/channel.h"

namespace kerf::client {

grpc::Status connect(const Command& command, Connection& connection) {
  const std::string& server = command.server;
  kerf::channel::ChannelSecurity security;
  try {
    security = kerf::channel::channel_security(command.token_file, command.ca_file);
  } catch (const std::exception& e) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, e.what());
  }
  grpc::ChannelArguments arguments;
  // A query of many rows, each with its scene and result JSON, can pass gRPC's 4 MB default.
  arguments.SetMaxReceiveMessageSize(256 * 1024 * 1024);
  connection.channel = kerf::channel::open_channel(server, security, arguments);
  if (!connection.channel->WaitForConnected(std::chrono::system_clock::now() + kConnectTimeout)) {
    std::string message = "no kerf-server answers at ";
    message.append(server)
        .append(" (waited ")
        .append(std::to_string(kConnectTimeout.count()))
        .append(" s; --server HOST:PORT or KERF_SERVER)");
    return grpc::Status(grpc::StatusCode::UNAVAILABLE, message);
  }
  connection.stub = kerf::v1::JobService::NewStub(connection.channel);
  return grpc::Status::OK;
}

void set_unary_deadline(grpc::ClientContext& context) {
  context.set_deadline(std::chrono::system_clock::now() + kUnaryDeadline);
}

}  // namespace kerf::client
