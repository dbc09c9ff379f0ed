#include "http/problem.hpp"

#include <utility>

namespace tauex::server {

HttpError::HttpError(int status, std::string code, const std::string& detail,
                     std::vector<FieldError> errors)
    : std::runtime_error(detail) {
  problem_.status = status;
  problem_.code = std::move(code);
  problem_.title = statusTitle(status);
  problem_.detail = detail;
  problem_.errors = std::move(errors);
}

HttpError& HttpError::withHeader(std::string name, std::string value) {
  problem_.headers.emplace_back(std::move(name), std::move(value));
  return *this;
}

int statusForErrorCode(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kParseError:
    case ErrorCode::kUnknownAlgorithm: return 400;
    case ErrorCode::kInvalidParameter:
    case ErrorCode::kInvalidRobot:
    case ErrorCode::kInvalidScene:
    case ErrorCode::kInvalidScenario:
    case ErrorCode::kInvalidPath: return 422;
    case ErrorCode::kUnknownRobot:
    case ErrorCode::kUnknownScene: return 404;
    case ErrorCode::kIoError: return 500;
  }
  return 500;
}

Problem problemFromError(const Error& error) {
  if (error.code() == ErrorCode::kIoError) return internalProblem();
  Problem p;
  p.status = statusForErrorCode(error.code());
  p.code = error.codeName();
  p.title = statusTitle(p.status);
  p.detail = error.where().empty() ? error.detail() : error.where() + ": " + error.detail();
  if (!error.where().empty()) p.errors.push_back({error.where(), error.detail()});
  return p;
}

Problem internalProblem() {
  Problem p;
  p.status = 500;
  p.code = "internal_error";
  p.title = statusTitle(500);
  p.detail = "the server failed to handle the request; the log has the details";
  return p;
}

std::string statusTitle(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 409: return "Conflict";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 426: return "Upgrade Required";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 503: return "Service Unavailable";
    case 507: return "Insufficient Storage";
    default: return "Error";
  }
}

nlohmann::json problemToJson(const Problem& problem) {
  nlohmann::json errors = nlohmann::json::array();
  for (const auto& e : problem.errors) errors.push_back({{"path", e.path}, {"message", e.message}});
  return {{"type", "urn:tauex:problem:" + problem.code},
          {"title", problem.title},
          {"status", problem.status},
          {"detail", problem.detail},
          {"code", problem.code},
          {"errors", errors}};
}

}  // namespace tauex::server
