// The JSON report of `gs-analyze rheology --json`, written and read back (`laws` fits saved
// reports without reading the runs again).
#pragma once

#include <string>

#include "rheology.hpp"

namespace gs::analyze {

std::string rheology_json(const Rheology& r);

/// A Rheology read back from the JSON that rheology_json wrote (`gs-analyze rheology --json`),
/// so that `laws` can fit saved reports without reading the runs again. Throws InputError
/// naming the file and the missing or malformed item.
Rheology rheology_from_report(const std::string& path);

}  // namespace gs::analyze
