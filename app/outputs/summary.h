// A run's summary.json and a benchmark's figures are JSON documents: this is
// the one header that names the JSON library. app/ code builds them, tests
// and the sweep tools read them; no layer below app/ sees JSON.
#pragma once

#include <nlohmann/json.hpp>

namespace quadsim::app {

using Summary = nlohmann::json;

}  // namespace quadsim::app
