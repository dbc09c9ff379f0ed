#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/error.hpp"

namespace tauex::server {

/// One offending field of a request: a JSON-pointer-like path ("obstacles[2].radius") and what
/// is wrong with it.
struct FieldError {
  std::string path;
  std::string message;
};

/// An RFC 9457 problem: what the client gets, as application/problem+json, for every error.
struct Problem {
  int status = 500;
  std::string code;  ///< stable machine-readable code, e.g. "unknown_scene"
  std::string title;
  std::string detail;
  std::vector<FieldError> errors;
  std::vector<std::pair<std::string, std::string>> headers;  ///< extra headers (Allow, ...)
};

/// A request the server refuses for a reason of its own (not found, method not allowed,
/// conflict, limits, auth). Handlers throw it; the error mapping turns it into a Problem.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, std::string code, const std::string& detail,
            std::vector<FieldError> errors = {});
  const Problem& problem() const { return problem_; }
  HttpError& withHeader(std::string name, std::string value);

 private:
  Problem problem_;
};

/// The HTTP status of an engine error code: invalid_argument/parse_error/unknown_algorithm →
/// 400, other invalid_* → 422, unknown_robot/unknown_scene → 404, io_error → 500.
int statusForErrorCode(ErrorCode code);

/// The problem for an engine error; the field path goes into `errors`.
Problem problemFromError(const Error& error);

/// A 500 problem that says nothing about the internals.
Problem internalProblem();

/// The problem as its JSON document {type, title, status, detail, code, errors}.
nlohmann::json problemToJson(const Problem& problem);

}  // namespace tauex::server
