// The participant profiles a Fast DDS XML profile file defines, read the way `helix security
// check` reads them (<dds><profiles><participant profile_name=...>), so that the tools and the
// check agree on what a file holds.
#pragma once

#include <string>
#include <vector>

namespace helix::security {

// Their profile_name attributes, in file order; empty when the file cannot be read as XML (Fast
// DDS, loading it, says why).
std::vector<std::string> participant_profile_names(const std::string& profile_file);

}  // namespace helix::security
