#include "tauex/cost/cost.hpp"
