// The gateway's routes that change something: signing in and out, submitting, and the scene
// list the dashboard submits from. Cancel is a one-liner in gateway.cpp.
#include <google/protobuf/util/json_util.h>

#include <nlohmann/json.hpp>

#include "access/refusal_log.h"
#include "http/gateway.h"
#include "http/gateway_access.h"
#include "http/gateway_answers.h"
#include "kerf/json/json_text.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"

namespace kerf::server::http {

namespace {

constexpr std::string_view kScenePrefix = "/scenes/";
constexpr std::string_view kSceneSuffix = ".json";

nlohmann::json json_body(const Request& request) {
  nlohmann::json body = nlohmann::json::parse(request.body, nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    throw ServiceError(ErrorKind::kInvalidArgument, "the request's body is not a JSON object");
  }
  return body;
}

std::string caller_json(const Caller& caller, bool open) {
  return json_text({{"name", caller.name}, {"role", std::string(role_name(caller.role))}, {"open", open}});
}

}  // namespace

void Gateway::session(const Request& request, Connection& connection) {
  if (request.method == "POST") {
    guarded(connection, request, [&] {
      const nlohmann::json body = json_body(request);
      const auto token = body.find("token");
      if (token == body.end() || !token->is_string()) {
        throw ServiceError(ErrorKind::kInvalidArgument, "sign in with {\"token\": \"...\"}");
      }
      if (access_.open()) {
        send_json(connection, request, 200, caller_json(Caller{}, true));
        return;
      }
      const std::optional<Caller> caller = access_.caller_of_token(token->get<std::string>());
      if (!caller || caller->role == Role::kWorker) {  // a worker's token opens no dashboard
        log_refusal("POST /api/session", request.peer, "a sign-in with a token this server does not know");
        send_error(connection, request, 401, "the token is not one this server knows");
        return;
      }
      const std::string id = sessions_.open(*caller);
      send_response(connection, request, 200, "application/json", caller_json(*caller, false) + "\n",
                    {{"Set-Cookie", session_cookie(id, tls_, -1)}});
    });
    return;
  }
  if (request.method == "DELETE") {
    if (const std::string id = cookie_value(request, kSessionCookie); !id.empty()) sessions_.close(id);
    send_response(connection, request, 200, "application/json", "{}\n",
                  {{"Set-Cookie", session_cookie("", tls_, 0)}});
    return;
  }
  if (request.method != "GET" && request.method != "HEAD") {
    send_error(connection, request, 405, request.method + " is not served at /api/session (GET, POST, DELETE)",
               {{"Allow", "GET, HEAD, POST, DELETE"}});
    return;
  }
  if (const std::optional<Caller> caller = admit(request, connection, Permission::kRead)) {
    send_json(connection, request, 200, caller_json(*caller, access_.open()));
  }
}

void Gateway::submit(const Request& request, Connection& connection, const Caller& caller) {
  guarded(connection, request, [&] {
    nlohmann::json body = json_body(request);
    const auto scene = body.find("scene");
    if (scene == body.end()) {
      throw ServiceError(ErrorKind::kInvalidArgument, "the body names no scene: {\"scene\": \"reference\"} or a scene object");
    }
    std::string scene_json;
    std::string source = "scene";
    if (scene->is_string()) {
      const std::string wanted = std::string(kScenePrefix) + scene->get<std::string>() + std::string(kSceneSuffix);
      for (const Asset& asset : assets_) {
        if (asset.path == wanted) scene_json = std::string(asset.body);
      }
      if (scene_json.empty()) {
        throw ServiceError(ErrorKind::kNotFound,
                           "scene '" + echoed(scene->get<std::string>()) + "' is not one of this server's (GET /api/scenes)");
      }
      source = "scene " + scene->get<std::string>();
    } else if (scene->is_object()) {
      scene_json = scene->dump();
    } else {
      throw ServiceError(ErrorKind::kInvalidArgument, "scene must be a name or a scene object");
    }
    kerf::v1::SubmitRequest submit;
    try {
      *submit.mutable_scene() = parse_scene_json(scene_json, source);
    } catch (const SceneError& e) {
      throw ServiceError(ErrorKind::kInvalidArgument, e.what());
    }
    body.erase("scene");
    kerf::v1::SubmitRequest rest;
    if (const auto parsed = google::protobuf::util::JsonStringToMessage(body.dump(), &rest); !parsed.ok()) {
      throw ServiceError(ErrorKind::kInvalidArgument,
                         "the body is not a submit request: " + std::string(parsed.message()) +
                             " (fields: scene, overrides, priority, labels, snapshot_interval_s, skip_cache)");
    }
    rest.MergeFrom(submit);
    send_json(connection, request, 200, to_json(manager_.submit(rest, caller.name)));
  });
}

void Gateway::scene_names(const Request& request, Connection& connection) {
  nlohmann::json names = nlohmann::json::array();
  for (const Asset& asset : assets_) {
    const std::string_view path = asset.path;
    if (path.substr(0, kScenePrefix.size()) == kScenePrefix && path.size() > kScenePrefix.size() + kSceneSuffix.size()) {
      names.push_back(std::string(path.substr(kScenePrefix.size(), path.size() - kScenePrefix.size() - kSceneSuffix.size())));
    }
  }
  send_json(connection, request, 200, nlohmann::json{{"scenes", names}}.dump());
}

}  // namespace kerf::server::http
