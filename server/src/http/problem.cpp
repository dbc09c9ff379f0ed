#include "http/problem.hpp"

#include <utility>

#include <boost/beast/http/status.hpp>

namespace tauex::server {

namespace http = boost::beast::http;

namespace {

/// The standard reason phrase of a status ("Not Found"), RFC 9110's where it renamed Beast's.
std::string statusTitle(int status) {
  if (status == 413) return "Content Too Large";
  if (status == 422) return "Unprocessable Content";
  const http::status known = http::int_to_status(static_cast<unsigned>(status));
  return known == http::status::unknown ? "Error" : std::string(http::obsolete_reason(known));
}

Problem makeProblem(int status, std::string code, std::string detail,
                    std::vector<FieldError> errors = {}) {
  return {status, std::move(code), statusTitle(status), std::move(detail), std::move(errors), {}};
}

}  // namespace

HttpError::HttpError(int status, std::string code, const std::string& detail,
                     std::vector<FieldError> errors)
    : std::runtime_error(detail),
      problem_(makeProblem(status, std::move(code), detail, std::move(errors))) {}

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
  const int status = statusForErrorCode(error.code());
  if (error.where().empty()) return makeProblem(status, error.codeName(), error.detail());
  return makeProblem(status, error.codeName(), error.where() + ": " + error.detail(),
                     {{error.where(), error.detail()}});
}

Problem internalProblem() {
  return makeProblem(500, "internal_error",
                     "the server failed to handle the request; the log has the details");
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
