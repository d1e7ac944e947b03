// version.hpp: the version string recorded in every output.
#pragma once

namespace rockdem {
const char* version();  // "0.1.0 (git <describe>)"
}
