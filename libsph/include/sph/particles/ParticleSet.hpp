#pragma once
// A named set of particles (fluid, wall, ...) stored as a structure of arrays: one contiguous
// array per field, so loops over one field stream through memory. Built-in fields are members;
// models add named extra fields (colour, curvature, fallback level) that the writers pick up.
#include "sph/core/Error.hpp"
#include "sph/core/Types.hpp"

#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sph {

template <int Dim>
class ParticleSet {
public:
    using VecD = Vec<Dim>;
    static constexpr int dim = Dim;

    explicit ParticleSet(std::string name = "fluid") : name_(std::move(name)) {}

    const std::string& name() const { return name_; }
    std::size_t size() const { return position.size(); }

    // Built-in fields.
    std::vector<VecD> position;
    std::vector<VecD> velocity;
    std::vector<Real> mass;
    std::vector<Real> density;
    std::vector<Real> pressure;
    std::vector<Real> volume;
    std::vector<Real> h;
    std::vector<Index> id; // original particle number, kept through re-sorting

    // Extra named fields (created on demand, sized with the set).
    std::vector<Real>& scalar(const std::string& field) { return sized(scalars_[field], 0.0); }
    std::vector<VecD>& vector(const std::string& field) { return sized(vectors_[field], VecD(VecD::Zero())); }
    std::vector<int>& integer(const std::string& field) { return sized(integers_[field], 0); }
    bool hasScalar(const std::string& f) const { return scalars_.count(f) != 0; }
    bool hasVector(const std::string& f) const { return vectors_.count(f) != 0; }
    bool hasInteger(const std::string& f) const { return integers_.count(f) != 0; }
    const std::vector<Real>& scalar(const std::string& f) const { return at(scalars_, f); }
    const std::vector<VecD>& vector(const std::string& f) const { return at(vectors_, f); }
    const std::vector<int>& integer(const std::string& f) const { return at(integers_, f); }

    // Every field with its name, built-ins first (what the writers and readers iterate over).
    std::vector<std::pair<std::string, std::vector<Real>*>> scalarFields()
    {
        std::vector<std::pair<std::string, std::vector<Real>*>> out{
            {"mass", &mass}, {"density", &density}, {"pressure", &pressure},
            {"volume", &volume}, {"h", &h}};
        for (auto& kv : scalars_) out.emplace_back(kv.first, &kv.second);
        return out;
    }
    std::vector<std::pair<std::string, std::vector<VecD>*>> vectorFields()
    {
        std::vector<std::pair<std::string, std::vector<VecD>*>> out{{"velocity", &velocity}};
        for (auto& kv : vectors_) out.emplace_back(kv.first, &kv.second);
        return out;
    }
    std::vector<std::pair<std::string, std::vector<int>*>> integerFields()
    {
        std::vector<std::pair<std::string, std::vector<int>*>> out;
        for (auto& kv : integers_) out.emplace_back(kv.first, &kv.second);
        return out;
    }

    // Resizes every field; new particles get zero values and consecutive ids.
    void resize(std::size_t n)
    {
        const std::size_t old = id.size();
        position.resize(n, VecD::Zero());
        velocity.resize(n, VecD::Zero());
        mass.resize(n, 0.0);
        density.resize(n, 0.0);
        pressure.resize(n, 0.0);
        volume.resize(n, 0.0);
        h.resize(n, 0.0);
        id.resize(n);
        for (std::size_t i = old; i < n; ++i) id[i] = Index(i);
        for (auto& kv : scalars_) kv.second.resize(n, 0.0);
        for (auto& kv : vectors_) kv.second.resize(n, VecD::Zero());
        for (auto& kv : integers_) kv.second.resize(n, 0);
    }

    // Reorders every field: new[i] = old[order[i]] (used to sort particles by cell).
    void permute(const std::vector<std::size_t>& order)
    {
        permuteField(position, order);
        permuteField(velocity, order);
        permuteField(mass, order);
        permuteField(density, order);
        permuteField(pressure, order);
        permuteField(volume, order);
        permuteField(h, order);
        permuteField(id, order);
        for (auto& kv : scalars_) permuteField(kv.second, order);
        for (auto& kv : vectors_) permuteField(kv.second, order);
        for (auto& kv : integers_) permuteField(kv.second, order);
    }

    // The same name, size and fields (names and sizes) as `other`: copyRange can copy from it.
    bool sameLayout(const ParticleSet& other) const
    {
        return name_ == other.name_ && position.size() == other.position.size()
               && velocity.size() == other.velocity.size() && mass.size() == other.mass.size()
               && density.size() == other.density.size() && pressure.size() == other.pressure.size()
               && volume.size() == other.volume.size() && h.size() == other.h.size()
               && id.size() == other.id.size() && sameFields(scalars_, other.scalars_)
               && sameFields(vectors_, other.vectors_) && sameFields(integers_, other.integers_);
    }

    // Copies the values of particles [begin, end) of `other`, whose layout this set has
    // (sameLayout), so that a caller can copy a whole set in slices, one per thread.
    void copyRange(const ParticleSet& other, std::size_t begin, std::size_t end)
    {
        copySlice(other.position, position, begin, end);
        copySlice(other.velocity, velocity, begin, end);
        copySlice(other.mass, mass, begin, end);
        copySlice(other.density, density, begin, end);
        copySlice(other.pressure, pressure, begin, end);
        copySlice(other.volume, volume, begin, end);
        copySlice(other.h, h, begin, end);
        copySlice(other.id, id, begin, end);
        copyFieldSlices(other.scalars_, scalars_, begin, end);
        copyFieldSlices(other.vectors_, vectors_, begin, end);
        copyFieldSlices(other.integers_, integers_, begin, end);
    }

private:
    template <class T>
    static bool sameFields(const std::map<std::string, std::vector<T>>& a,
                           const std::map<std::string, std::vector<T>>& b)
    {
        if (a.size() != b.size()) return false;
        for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
            if (i->first != j->first || i->second.size() != j->second.size()) return false;
        }
        return true;
    }
    // Fields may be shorter than the set (an empty built-in): copy what they hold of the slice.
    template <class T>
    static void copySlice(const std::vector<T>& from, std::vector<T>& to, std::size_t begin, std::size_t end)
    {
        end = std::min(end, from.size());
        if (begin >= end) return;
        std::copy(from.begin() + std::ptrdiff_t(begin), from.begin() + std::ptrdiff_t(end),
                  to.begin() + std::ptrdiff_t(begin));
    }
    template <class T>
    static void copyFieldSlices(const std::map<std::string, std::vector<T>>& from,
                                std::map<std::string, std::vector<T>>& to, std::size_t begin, std::size_t end)
    {
        auto j = to.begin();
        for (auto i = from.begin(); i != from.end(); ++i, ++j) copySlice(i->second, j->second, begin, end);
    }
    template <class T>
    std::vector<T>& sized(std::vector<T>& f, const T& fill)
    {
        if (f.size() != size()) f.resize(size(), fill);
        return f;
    }
    template <class T>
    const T& at(const std::map<std::string, T>& m, const std::string& f) const
    {
        const auto it = m.find(f);
        if (it == m.end()) throw Error("Particle set '" + name_ + "' has no field '" + f + "'");
        return it->second;
    }
    template <class T>
    static void permuteField(std::vector<T>& f, const std::vector<std::size_t>& order)
    {
        if (f.empty()) return;
        std::vector<T> tmp(order.size());
        for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = f[order[i]];
        f.swap(tmp);
    }

    std::string name_;
    std::map<std::string, std::vector<Real>> scalars_;
    std::map<std::string, std::vector<VecD>> vectors_;
    std::map<std::string, std::vector<int>> integers_;
};

} // namespace sph
