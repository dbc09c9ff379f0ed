#pragma once

#include <cstdint>
#include <string>

#include "http/router.hpp"

namespace tauex::server {

/// The paging query of a list (GET /runs, GET /experiments): `limit` (1–100, default 20),
/// `cursor` (a next_cursor the server gave out; 0: the first page) and `status` (one of the
/// record statuses, "" for any).
struct PageQuery {
  std::size_t limit = 20;
  std::int64_t before = 0;
  std::string status;
};

/// \throws HttpError 400 invalid_request naming `limit`, `cursor` or `status`.
PageQuery pageQuery(const RequestContext& ctx);

}  // namespace tauex::server
