// Particle migration (see sph/parallel/Migration.hpp): one exchange plan, from the new owners,
// applied to every field of the set. The checks come first and end on every process alike, so
// that a mistake on one stops them all with an error rather than leaving the others waiting.
#include "sph/parallel/Migration.hpp"

#include "sph/core/Error.hpp"
#include "sph/parallel/ExchangePlan.hpp"
#include "SetFields.hpp"

#include <set>
#include <string>

namespace sph {

namespace {

// Throws, on every process, if any has a problem (this one's own, if it has one).
void agree(const std::string& problem, const Communicator& comm)
{
    if (comm.sum((long long)!problem.empty()) == 0) return;
    throw Error("migrate: " + (problem.empty() ? std::string("the particles of another process are wrong") : problem)
                + " (process " + std::to_string(comm.rank()) + ")");
}

using parallel::forEachField;

// The named fields (those has*() knows) of every process, each sent as its kind (s, v or i) and
// name: those this process lacks are created if it has no particles, else they are a problem.
template <int Dim>
void adoptNamedFields(ParticleSet<Dim>& set, const Communicator& comm, std::string& problem)
{
    std::vector<char> mine;
    auto add = [&](char kind, const std::string& name) {
        mine.push_back(kind);
        mine.insert(mine.end(), name.begin(), name.end());
        mine.push_back('\0');
    };
    for (auto& kv : set.scalarFields()) {
        if (set.hasScalar(kv.first)) add('s', kv.first);
    }
    for (auto& kv : set.vectorFields()) {
        if (set.hasVector(kv.first)) add('v', kv.first);
    }
    for (auto& kv : set.integerFields()) {
        if (set.hasInteger(kv.first)) add('i', kv.first);
    }
    const std::vector<char> all = comm.exchange(std::vector<std::vector<char>>(std::size_t(comm.size()), mine));
    std::set<std::string> names;
    for (std::size_t at = 0; at < all.size();) {
        const std::string entry(all.data() + at);
        names.insert(entry);
        at += entry.size() + 1;
    }
    for (const std::string& entry : names) {
        const char kind = entry[0];
        const std::string name = entry.substr(1);
        const bool has = kind == 's' ? set.hasScalar(name) : kind == 'v' ? set.hasVector(name) : set.hasInteger(name);
        if (has) continue;
        if (set.size() > 0) {
            if (problem.empty()) {
                problem = "set '" + set.name() + "' has no field '" + name + "', which another process has";
            }
            continue;
        }
        if (kind == 's') set.scalar(name);
        else if (kind == 'v') set.vector(name);
        else set.integer(name);
    }
}

} // namespace

template <int Dim>
void migrate(ParticleSet<Dim>& set, const std::vector<int>& newOwner, const Communicator& comm)
{
    std::string problem;
    if (newOwner.size() != set.size()) {
        problem = std::to_string(newOwner.size()) + " new owners for the " + std::to_string(set.size())
                  + " particles of set '" + set.name() + "'";
    }
    std::vector<std::vector<std::size_t>> lists(std::size_t(comm.size()));
    for (std::size_t i = 0; i < newOwner.size() && problem.empty(); ++i) {
        if (newOwner[i] < 0 || newOwner[i] >= comm.size()) {
            problem = "particle " + std::to_string(i) + " of set '" + set.name() + "' goes to process "
                      + std::to_string(newOwner[i]) + ", outside [0, " + std::to_string(comm.size()) + ")";
        } else {
            lists[std::size_t(newOwner[i])].push_back(i);
        }
    }
    adoptNamedFields(set, comm, problem);
    agree(problem, comm);

    // A field moves if it is full on every process, stays put if empty on every one.
    std::vector<long long> sizes;
    forEachField(set, [&](const std::string& name, auto& field) {
        sizes.push_back((long long)field.size());
        if (problem.empty() && !field.empty() && field.size() != set.size()) {
            problem = "field '" + name + "' of set '" + set.name() + "' has " + std::to_string(field.size())
                      + " entries for " + std::to_string(set.size()) + " particles";
        }
    });
    sizes.push_back((long long)set.size());
    comm.sum(sizes);
    const long long particles = sizes.back();
    std::size_t k = 0;
    forEachField(set, [&](const std::string& name, auto&) {
        if (problem.empty() && sizes[k] != 0 && sizes[k] != particles) {
            problem = "field '" + name + "' of set '" + set.name() + "' is empty on some process with particles";
        }
        ++k;
    });
    agree(problem, comm);

    const ExchangePlan plan(lists, set.size(), comm);
    k = 0;
    forEachField(set, [&](const std::string&, auto& field) {
        if (sizes[k++] != 0) field = plan.exchange(field);
    });
}

template SPH_EXPORT void migrate<1>(ParticleSet<1>&, const std::vector<int>&, const Communicator&);
template SPH_EXPORT void migrate<2>(ParticleSet<2>&, const std::vector<int>&, const Communicator&);
template SPH_EXPORT void migrate<3>(ParticleSet<3>&, const std::vector<int>&, const Communicator&);

} // namespace sph
