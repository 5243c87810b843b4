#pragma once
// Every field of a particle set with its name, for code that moves or copies whole particles
// between processes (Migration.cpp, DistributedSystem.cpp): position and id, then the writers'
// lists (built-ins, then named).
#include "sph/particles/ParticleSet.hpp"

#include <string>

namespace sph::parallel {

template <int Dim, class F>
void forEachField(ParticleSet<Dim>& set, F&& f)
{
    f(std::string("position"), set.position);
    f(std::string("id"), set.id);
    for (auto& [name, field] : set.scalarFields()) f(name, *field);
    for (auto& [name, field] : set.vectorFields()) f(name, *field);
    for (auto& [name, field] : set.integerFields()) f(name, *field);
}

} // namespace sph::parallel
