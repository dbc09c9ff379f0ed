#pragma once

#include "http/router.hpp"
#include "jobs/experiment_manager.hpp"

namespace tauex::server {

/// Adds the experiments resource under /api/v1: POST /experiments (202 + Location), GET
/// /experiments (newest first, paged like /runs), GET /experiments/{id}, DELETE
/// /experiments/{id} (204; one that has ended, with its directory), POST
/// /experiments/{id}/cancel, GET /experiments/{id}/results (results.json as JSON, or curves.csv
/// with `Accept: text/csv` or ?format=csv) and GET /experiments/{id}/results/figures/{name}.svg.
/// Token checks and the error mapping are the Api's, as for every route.
void addExperimentRoutes(Router& router, ExperimentManager& experiments);

}  // namespace tauex::server
