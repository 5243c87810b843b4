#pragma once
// One exception type for user-facing errors. Its message is complete and printable as is:
// where (file, line, entry), what was wrong, and what would have been valid.
#include "sph/core/Export.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

// Where a dictionary entry came from: the file as shown to the user (relative to the case, e.g.
// "system/sphSchemes") and its line; line 0 means "not from a file" (command line, defaults).
struct SourceLocation {
    std::string file;
    int line = 0;
    std::string str() const; // "system/sphSchemes line 12" or "command line -set"
};

class SPH_EXPORT Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Levenshtein distance and the nearest candidate (empty if nothing is reasonably close).
SPH_EXPORT std::size_t editDistance(const std::string& a, const std::string& b);
SPH_EXPORT std::string nearestMatch(const std::string& word, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" or "" when nothing is close.
SPH_EXPORT std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

} // namespace sph
