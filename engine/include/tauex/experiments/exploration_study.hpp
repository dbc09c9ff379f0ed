#pragma once

// The chapter-5 study, in four headers: study_definition.hpp (what a study is), study_files.hpp
// (its run and explorable-volume files), study_runner.hpp (running it), study_results.hpp
// (aggregating and writing its tables). Include the one you need; this header includes all.

#include "tauex/experiments/study_definition.hpp"
#include "tauex/experiments/study_files.hpp"
#include "tauex/experiments/study_results.hpp"
#include "tauex/experiments/study_runner.hpp"
