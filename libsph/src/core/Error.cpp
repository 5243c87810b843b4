// Error helpers: source locations and nearest-match hints for misspelt names.
#include "sph/core/Error.hpp"

#include <algorithm>
#include <cctype>

namespace sph {

std::string SourceLocation::str() const
{
    if (file.empty()) return "<unknown>";
    if (line <= 0) return file;
    return file + " line " + std::to_string(line);
}

std::size_t editDistance(const std::string& a, const std::string& b)
{
    // Case-insensitive Levenshtein distance with two rows.
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1]))
                           == std::tolower(static_cast<unsigned char>(b[j - 1]));
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearestMatch(const std::string& word, const std::vector<std::string>& candidates)
{
    std::string best;
    std::size_t bestDistance = std::string::npos;
    for (const auto& c : candidates) {
        const std::size_t d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    // Accept up to a third of the word's length (at least 2 edits): "fmp" -> "fpm", not "x" -> "kgf".
    const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
    return bestDistance <= limit ? best : std::string();
}

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates)
{
    const std::string best = nearestMatch(word, candidates);
    return best.empty() ? std::string() : "; did you mean '" + best + "'?";
}

} // namespace sph
